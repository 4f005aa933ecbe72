#!/usr/bin/env bash
# Formats the project's C++ sources (the files git tracks: *.cpp, *.hpp, *.h) with
# clang-format-14 and the style in .clang-format.
#
#   bash tools/format.sh           # rewrite the files in place
#   bash tools/format.sh --check   # change nothing; list the files that would change and
#                                  # exit 1 if there are any
set -euo pipefail
cd "$(dirname "$0")/.."
usage="usage: bash tools/format.sh [--check]"
check=0
for arg in "$@"; do
  case "$arg" in
    --check) check=1 ;;
    -h|--help) echo "$usage"; exit 0 ;;
    *) echo "format: unknown option '$arg'; $usage" >&2; exit 1 ;;
  esac
done
clang_format=${CLANG_FORMAT:-clang-format-14}
if ! command -v "$clang_format" > /dev/null; then
  echo "format: $clang_format not found (bash tools/install-deps.sh --tests installs it)" >&2
  exit 1
fi
mapfile -t files < <(git ls-files -- '*.cpp' '*.hpp' '*.h')
if [ "$check" -eq 0 ]; then
  printf '%s\0' "${files[@]}" | xargs -0 -n 50 "$clang_format" -i --style=file
  echo "format: ${#files[@]} files formatted"
  exit 0
fi
changed=()
for f in "${files[@]}"; do
  "$clang_format" --style=file "$f" | cmp -s - "$f" || changed+=("$f")
done
if [ ${#changed[@]} -ne 0 ]; then
  echo "format: ${#changed[@]} of ${#files[@]} files are not formatted (bash tools/format.sh fixes them):" >&2
  printf '  %s\n' "${changed[@]}" >&2
  exit 1
fi
echo "format: ${#files[@]} files formatted as .clang-format says"
