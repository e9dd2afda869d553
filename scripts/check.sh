#!/usr/bin/env bash
# The static checks CI runs before the build (docs/testing.md): every C++ file as .clang-format
# lays it out (Debian's clang-format 14), every header and function within the size limits
# (scripts/check_sizes.py), and the committed robot files as scripts/gen_robots.py writes them.
# Seconds, not minutes. `bash scripts/check.sh --fix` formats the tree instead of checking it.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v clang-format >/dev/null || ! command -v python3 >/dev/null; then
  bash scripts/install-deps.sh
fi
# Debian 12's clang-format is version 14; the format depends on the version, so prefer it by name.
cf=$(command -v clang-format-14 || command -v clang-format)
mapfile -t sources < <(git ls-files '*.hpp' '*.cpp' '*.h' '*.cc')
if [[ "${1:-}" == "--fix" ]]; then
  "$cf" -i "${sources[@]}"
  echo "check.sh: formatted ${#sources[@]} files"
  exit 0
fi
if ! "$cf" --dry-run -Werror "${sources[@]}"; then
  echo "check.sh: the files above are not formatted; run \`bash scripts/check.sh --fix\` (clang-format $("$cf" --version | grep -o '[0-9][0-9.]*' | head -1))" >&2
  exit 1
fi
echo "check.sh: ${#sources[@]} files formatted as .clang-format says"
python3 scripts/check_sizes.py
python3 scripts/gen_robots.py --check
