#!/usr/bin/env python3
"""Compile-time benchmark (docs/benchmarks.md, "Compile time").

For each set of headers a user includes (benchmarks/compile/: core only; core + io; the execution
manager with the matrix XML, FCL, OMPL and Simbody), times the compilation of one translation
unit that instantiates them for Humanoid26 and RuntimeRobot, beside one that includes only the
dependencies' own headers that those headers include (Eigen, pugixml, urdfdom, FCL, OMPL,
Simbody, muParser, and the standard library) and instantiates nothing of ours. Both are compiled
with the same command (the build's, at -O2, without ccache), each several times; the figure is
the least CPU time (user + system) of the compiler, which a busy machine disturbs far less than
wall time, and its peak memory.

    python3 scripts/compile_time.py            # configure build-compile/, 3 runs each, print a table
    python3 scripts/compile_time.py --runs 5 --build-dir /tmp/bc
    python3 scripts/compile_time.py --sets full --keep   # keep the generated baseline files
    python3 scripts/compile_time.py --breakdown          # also each piece of the full set alone

Each set is also timed with the opt-in compiled instances declared (include/taskmatrix/instances/:
the same translation unit with -DTASKMATRIX_COMPILE_WITH_INSTANCES=1), with its ratio against the
dependencies alone; the one translation unit that defines those instances
(benchmarks/compile/instances.cpp), a one-off cost of a program that opts in, has its own row.

Prints a Markdown table; exits 1 if a translation unit fails to compile.
"""
import argparse
import json
import os
import pathlib
import re
import shlex
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
SETS = {
    "core": ("benchmarks/compile/core.cpp", "core only (Eigen)"),
    "io": ("benchmarks/compile/io.cpp", "core + io (pugixml, urdfdom)"),
    "full": ("benchmarks/compile/full.cpp", "exec + matrix XML + FCL + OMPL + Simbody"),
}
PIECES = {1: "conditions (postural, chains free, composite)", 2: "forward kinematics and IK",
          3: "a canned task in the kinematic simulator", 4: "URDF, chain map, posture and trajectory files",
          5: "the matrix XML loader and the built-in procedures", 6: "the execution manager and a macro task",
          7: "FCL self-collision", 8: "the OMPL planning and FCL grasping skills",
          9: "the Simbody dynamic simulator"}
INSTANCES = ("benchmarks/compile/instances.cpp", "the opt-in instances' one definition TU (one-off)")
WITH_INSTANCES = ["-DTASKMATRIX_COMPILE_WITH_INSTANCES=1"]
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)


def configure(build):
    subprocess.run(["cmake", "-S", str(ROOT), "-B", str(build), "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                    "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -DNDEBUG", "-DCMAKE_EXPORT_COMPILE_COMMANDS=ON",
                    "-DCMAKE_CXX_COMPILER_LAUNCHER=", "-DTASKMATRIX_BUILD_TESTS=OFF",
                    "-DTASKMATRIX_BUILD_EXAMPLES=OFF", "-DTASKMATRIX_BUILD_TOOLS=OFF",
                    "-DTASKMATRIX_BUILD_COMPILE_BENCHMARKS=ON"], check=True, stdout=subprocess.DEVNULL)
    return json.loads((build / "compile_commands.json").read_text())


def ours(path):
    """True for the project's own files (its headers, its robots' headers, the benchmark's own)."""
    path = pathlib.Path(path).resolve()
    return any(path.is_relative_to(ROOT / d) for d in ("include", "robots", "benchmarks/compile"))


def headers_reached(args, source):
    """Every header the translation unit reaches, from the compiler's dependency list."""
    deps = subprocess.run(args + ["-M", "-MF", "/dev/stdout", "-E", "-o", "/dev/null", source], check=True,
                          capture_output=True, text=True).stdout
    return [p for p in deps.replace("\\\n", " ").split()[1:] if p.endswith((".hpp", ".h", ".hxx")) or "/c++/" in p]


def dependency_includes(args, source):
    """The #include lines of the project's files that name a header that is not the project's:
    the dependencies' (and the standard library's) headers the project's headers bring in."""
    found = []
    for header in [source] + [h for h in headers_reached(args, source) if ours(h)]:
        text = pathlib.Path(header).read_text()
        for quote, name in INCLUDE.findall(text):
            if quote == '"':
                continue  # the project's own (relative) headers
            if name.startswith(("taskmatrix/", "humanoid26/", "dualarm/")):
                continue
            line = f"#include <{name}>"
            if line not in found:
                found.append(line)
    return found


def compile_args(entry):
    args = shlex.split(entry["command"]) if "command" in entry else list(entry["arguments"])
    # Drop the output and the source: the script supplies both.
    out, skip = [], False
    for a in args:
        if skip:
            skip = False
            continue
        if a == "-o":
            skip = True
            continue
        if a in ("-c",) or a == entry["file"] or a.endswith(entry["file"]):
            continue
        out.append(a)
    return out


def measure(args, source, runs):
    """Least user+system CPU seconds and the peak RSS (MiB) of compiling `source`, over `runs`."""
    best, rss = None, 0.0
    for _ in range(runs):
        proc = subprocess.Popen(args + ["-c", source, "-o", "/dev/null"], cwd=ROOT)
        _pid, status, usage = os.wait4(proc.pid, 0)
        if os.waitstatus_to_exitcode(status) != 0:
            raise RuntimeError(f"compiling {source} failed")
        cpu = usage.ru_utime + usage.ru_stime
        best = cpu if best is None else min(best, cpu)
        rss = max(rss, usage.ru_maxrss / 1024.0)
    return best, rss


def write_section(path, table, options):
    """Replaces (or appends) the '## Compile time' section of `path` with `table` and how it was made."""
    import platform
    command = "python3 scripts/compile_time.py " + " ".join(
        (["--breakdown"] if options.breakdown else []) + [f"--runs {options.runs}"])
    compiler = subprocess.run(["c++", "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    section = ["## Compile time", "",
               "What one translation unit costs a user who includes TaskMatrix and instantiates it for "
               "Humanoid26 and RuntimeRobot (benchmarks/compile/), against one that includes only the dependencies' "
               "own headers that ours include and instantiates nothing of ours. CPU seconds (user + system; "
               f"{'least of ' + str(options.runs) + ' runs' if options.runs > 1 else 'one run'}) and peak memory of `{compiler}` at `-O2`, on {platform.node()} "
               f"({os.cpu_count()} cores). \"Instances declared\" is the opt-in of include/taskmatrix/instances/ "
               "(docs/adding-a-robot.md, \"Compile time\"): the same translation unit with the heavy templates "
               "declared `extern template`, their definitions compiled once in the last row's translation unit.",
               "", f"Command: `{command}`.", ""] + table + [""]
    text = path.read_text() if path.exists() else ""
    start = text.find("\n## Compile time")
    if start < 0:
        text = text.rstrip("\n") + "\n\n" + "\n".join(section)
    else:
        end = text.find("\n## ", start + 1)
        text = text[:start + 1] + "\n".join(section) + (text[end:] if end >= 0 else "")
    path.write_text(text.rstrip("\n") + "\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build-dir", default=str(ROOT / "build-compile"))
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--sets", nargs="*", default=list(SETS))
    parser.add_argument("--keep", action="store_true", help="keep the generated baseline translation units")
    parser.add_argument("--breakdown", action="store_true",
                        help="also time the full set with one piece instantiated at a time (what each costs)")
    parser.add_argument("--write", metavar="FILE",
                        help="also put the tables in FILE's '## Compile time' section (docs/benchmarks.md)")
    options = parser.parse_args()
    out = []
    commands = {pathlib.Path(e["file"]).resolve(): e for e in configure(pathlib.Path(options.build_dir))}
    rows = []
    scratch = pathlib.Path(tempfile.mkdtemp(prefix="taskmatrix-compile-"))
    for name in options.sets:
        relative, label = SETS[name]
        source = str(ROOT / relative)
        args = compile_args(commands[pathlib.Path(source).resolve()])
        baseline = scratch / f"{name}_dependencies_only.cpp"
        includes = dependency_includes(args, source)
        baseline.write_text(f"// The dependencies' headers that {relative} reaches through TaskMatrix, alone.\n"
                            + "\n".join(includes) + "\nint main() { return 0; }\n")
        ours_cpu, ours_rss = measure(args, source, options.runs)
        deps_cpu, deps_rss = measure(args, str(baseline), options.runs)
        with_cpu, with_rss = measure(args + WITH_INSTANCES, source, options.runs)
        rows.append((name, label, len(includes), ours_cpu, ours_rss, deps_cpu, deps_rss, with_cpu, with_rss))
        print(f"{name}: ours {ours_cpu:.2f} s, dependencies alone {deps_cpu:.2f} s, ratio {ours_cpu / deps_cpu:.2f}; "
              f"with the instances declared {with_cpu:.2f} s, ratio {with_cpu / deps_cpu:.2f}", file=sys.stderr)
    instances_source = str(ROOT / INSTANCES[0])
    instances_cpu, instances_rss = measure(compile_args(commands[pathlib.Path(instances_source).resolve()]),
                                           instances_source, options.runs)
    print(f"instances: {instances_cpu:.2f} s", file=sys.stderr)
    out.append("| set | what it includes | dependency headers | ours: CPU s | ours: peak MiB | dependencies alone: CPU s "
          "| dependencies alone: peak MiB | ratio | ours, instances declared: CPU s "
          "| ours, instances declared: peak MiB | ratio, instances declared |")
    out.append("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for name, label, count, oc, orss, dc, drss, wc, wrss in rows:
        out.append(f"| {name} | {label} | {count} | {oc:.2f} | {orss:.0f} | {dc:.2f} | {drss:.0f} | {oc / dc:.2f} "
              f"| {wc:.2f} | {wrss:.0f} | {wc / dc:.2f} |")
    out.append(f"| instances | {INSTANCES[1]} | | | | | | | {instances_cpu:.2f} | {instances_rss:.0f} | |")
    if options.breakdown:
        source = str(ROOT / SETS["full"][0])
        args = compile_args(commands[pathlib.Path(source).resolve()])
        baseline = scratch / "full_dependencies_only.cpp"
        if not baseline.exists():
            baseline.write_text("\n".join(dependency_includes(args, source)) + "\nint main() { return 0; }\n")
        deps_cpu, _ = measure(args, str(baseline), options.runs)
        none_cpu, _ = measure(args + ["-DTASKMATRIX_COMPILE_PIECE=-1"], source, options.runs)
        out.append("")
        out.append(f"Each piece of the full set alone, for both robots (CPU s over the dependencies' headers alone, "
              f"{deps_cpu:.2f} s; our headers included but nothing instantiated: +{none_cpu - deps_cpu:.2f} s):")
        out.append("")
        out.append("| piece | what it instantiates | CPU s | over the dependencies alone |")
        out.append("|---|---|---:|---:|")
        for number, what in PIECES.items():
            cpu, _ = measure(args + [f"-DTASKMATRIX_COMPILE_PIECE={number}"], source, options.runs)
            out.append(f"| {number} | {what} | {cpu:.2f} | +{cpu - deps_cpu:.2f} |")
            print(f"piece {number}: {cpu:.2f} s", file=sys.stderr)
    print("\n".join(out))
    if options.write:
        write_section(pathlib.Path(options.write), out, options)
    if options.keep:
        print(f"baseline translation units kept in {scratch}", file=sys.stderr)
    else:
        for f in scratch.iterdir():
            f.unlink()
        scratch.rmdir()
    return 0


if __name__ == "__main__":
    sys.exit(main())
