#!/usr/bin/env python3
"""Makes one C++ program of README.md's ```cpp blocks, as written, so that CI compiles and runs
them (the ctest `readme_code`): the blocks' #include lines first, in order, then every other line
of every block, in order, as the body of main() (a `using` at block scope is valid C++), inside a
try that reports an exception and fails.

    readme_code.py README.md OUTPUT.cpp
"""
import re
import sys


def main() -> int:
    readme, output = sys.argv[1], sys.argv[2]
    text = open(readme, encoding="utf-8").read()
    blocks = re.findall(r"^```cpp\n(.*?)^```", text, flags=re.S | re.M)
    if not blocks:
        print(f"{readme}: no ```cpp block", file=sys.stderr)
        return 1
    includes, body = [], []
    for number, block in enumerate(blocks, 1):
        body.append(f"  // README.md, C++ block {number}")
        for line in block.splitlines():
            if line.startswith("#include"):
                includes.append(line)
            else:
                body.append("  " + line if line else "")
    program = [
        "// Generated from README.md by scripts/readme_code.py: its C++ blocks, as written. Do not edit.",
        "#ifdef TASKMATRIX_DEMO_INSTANCES",
        "#include <taskmatrix_demo/instances.hpp>  // the compiled instances (a build-time saving only)",
        "#endif",
        *includes,
        "#include <cstdio>",
        "#include <exception>",
        "",
        "int main() try {",
        *body,
        "  return 0;",
        "} catch (const std::exception& error) {",
        '  std::fprintf(stderr, "readme_code: %s\\n", error.what());',
        "  return 1;",
        "}",
        "",
    ]
    new = "\n".join(program)
    try:
        if open(output, encoding="utf-8").read() == new:
            return 0
    except OSError:
        pass
    open(output, "w", encoding="utf-8").write(new)
    return 0


if __name__ == "__main__":
    sys.exit(main())
