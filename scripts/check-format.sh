#!/usr/bin/env bash
# Fails if clang-format (.clang-format at the top) would change any C++ file of
# the project. To fix: scripts/check-format.sh --fix (rewrites the files).
# Needs clang-format (Debian's clang-format 14, scripts/install-deps.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
if [[ ${1:-} == --fix ]]; then
  clang-format -i "${files[@]}"
  echo "check-format: formatted ${#files[@]} files"
  exit 0
fi
if ! clang-format --dry-run --Werror "${files[@]}" 2> >(head -40 >&2); then
  echo "check-format: FAILED; run scripts/check-format.sh --fix" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files formatted as .clang-format says"
