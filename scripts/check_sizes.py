#!/usr/bin/env python3
"""Checks the size rules of docs/architecture.md on the headers under include/: no header over
700 lines, no function body over 120 lines (80 in io/matrix_*). Prints each offender and exits 1
if there is one. A function is a brace block opened after a parameter list (lambdas included);
comments and string literals are skipped. Sizes are those of the file as the project's
.clang-format lays it out (clang-format is run on a copy when it is installed), so a file that
passes here still passes once formatted."""
import pathlib
import re
import shutil
import subprocess
import sys

HEADER_LIMIT = 700
FUNCTION_LIMIT = 120
STRICT = {"io/matrix": 80, "io/detail/matrix": 80}  # prefix under include/taskmatrix/ -> limit
CONTROL = re.compile(r"\b(if|for|while|switch|catch|do|else)\s*(\(.*\))?\s*$", re.S)
FUNCTION_HEAD = re.compile(
    r"\)\s*((const|noexcept|override|final|mutable|volatile|&|&&)\s*(\([^()]*\))?\s*)*"
    r"(->\s*[\w:<>,\s&*\[\]]+)?\s*$", re.S)


def strip(text):
    """Blanks comments, strings and character literals, keeping line breaks."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * text.count("\n", i, j))
            i = j
        elif c == "R" and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if not m:
                out.append(c); i += 1; continue
            end = text.find(")" + m.group(1) + '"', i)
            end = n if end < 0 else end + len(m.group(1)) + 2
            out.append('""' + "\n" * text.count("\n", i, end))
            i = end
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum() and i + 1 < n and text[i + 1].isalnum():
                out.append(" "); i += 1; continue  # digit separator 1'000
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(c + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(text):
    """Yields (first line, line count, head) of every function-like brace block."""
    stack = []  # (is_function, start line)
    line = 1
    last_stop = 0
    for i, c in enumerate(text):
        if c == "\n":
            line += 1
        elif c == "{":
            head = text[last_stop:i]
            is_function = bool(FUNCTION_HEAD.search(head)) and not CONTROL.search(head.strip())
            stack.append((is_function, line, head.strip().splitlines()[-1] if head.strip() else ""))
            last_stop = i + 1
        elif c == "}":
            if stack:
                is_function, start, head = stack.pop()
                if is_function:
                    yield start, line - start + 1, head
            last_stop = i + 1
        elif c == ";":
            last_stop = i + 1


def formatted(path):
    """The file's text as clang-format would write it (as it is, without clang-format)."""
    raw = path.read_text(encoding="utf-8")
    tool = shutil.which("clang-format-14") or shutil.which("clang-format")
    if not tool:
        return raw
    done = subprocess.run([tool, "--style=file", f"--assume-filename={path}"], input=raw, capture_output=True,
                          text=True, check=False, cwd=path.parent)
    return done.stdout if done.returncode == 0 else raw


def main():
    root = pathlib.Path(__file__).resolve().parent.parent / "include" / "taskmatrix"
    bad = 0
    for path in sorted(root.rglob("*.hpp")):
        rel = path.relative_to(root).as_posix()
        raw = formatted(path)
        lines = raw.count("\n")
        if lines > HEADER_LIMIT:
            print(f"include/taskmatrix/{rel}: {lines} lines (at most {HEADER_LIMIT}): split it by idea")
            bad += 1
        limit = next((v for k, v in STRICT.items() if rel.startswith(k)), FUNCTION_LIMIT)
        for start, count, head in functions(strip(raw)):
            if count > limit:
                print(f"include/taskmatrix/{rel}:{start}: a function of {count} lines (at most {limit}): {head[:80]}")
                bad += 1
    if bad:
        print(f"check_sizes: {bad} over the limits")
        return 1
    print("check_sizes: every header and function within the limits")
    return 0


if __name__ == "__main__":
    sys.exit(main())
