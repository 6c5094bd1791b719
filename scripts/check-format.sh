#!/usr/bin/env bash
# Fails when a C++ file of the repository is not formatted as .clang-format
# says: clang-format --dry-run -Werror over every tracked .cpp/.hpp/.h file
# (and untracked ones git does not ignore). Prints the first offending lines.
#
#   scripts/check-format.sh          # check
#   scripts/check-format.sh --fix    # reformat in place
#
# Exit 0: all formatted; 1: some are not; 2: clang-format is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null ||
  { echo "error: clang-format not found (scripts/install-deps.sh installs it)" >&2; exit 2; }
mapfile -t files < <(git ls-files --cached --others --exclude-standard -- '*.cpp' '*.hpp' '*.h' | sort -u)
((${#files[@]})) || { echo "error: no C++ files found (not a git checkout?)" >&2; exit 2; }
if [[ ${1:-} == --fix ]]; then
  printf '%s\0' "${files[@]}" | xargs -0 -r clang-format -i
  exit 0
fi
out=$(printf '%s\0' "${files[@]}" | xargs -0 -r clang-format --dry-run -Werror 2>&1) && status=0 || status=$?
if ((status)); then
  printf '%s\n' "$out" | grep -E '^[^ ].*: error:' | head -n 20
  echo "$(printf '%s\n' "$out" | grep -cE ': error:') place(s) not formatted; scripts/check-format.sh --fix reformats" >&2
  exit 1
fi
echo "${#files[@]} files formatted as .clang-format says"
