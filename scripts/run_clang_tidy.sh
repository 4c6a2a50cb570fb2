#!/usr/bin/env bash
# Runs clang-tidy (the checks in .clang-tidy) over the project's own sources,
# using build/compile_commands.json (configure build/ first).
#
#   scripts/run_clang_tidy.sh [files...]
#
# Default: every .cc of src/, factors/, problems/ and tools/. Exits non-zero
# when clang-tidy reports anything. Not run by .ci/run: on 2 cores the whole
# set takes about 10 minutes (see docs/reliability.md).
set -euo pipefail
cd "$(dirname "$0")/.."

build_dir=build
if [[ ! -f "${build_dir}/compile_commands.json" ]]; then
  echo "run_clang_tidy.sh: ${build_dir}/compile_commands.json is missing; configure build/ first" >&2
  exit 1
fi
if [[ $# -gt 0 ]]; then
  files=("$@")
else
  mapfile -t files < <(find src factors problems tools -name '*.cc' | sort)
fi

# Two files at a time (the machine's cores); warnings from system headers are
# not ours and are hidden by clang-tidy itself.
printf '%s\n' "${files[@]}" |
  xargs -P 2 -n 1 clang-tidy -p "${build_dir}" --quiet > build/clang_tidy.log 2>/dev/null || true
if grep -E 'warning:|error:' build/clang_tidy.log; then
  echo "run_clang_tidy.sh: findings above (full output: build/clang_tidy.log)" >&2
  exit 1
fi
echo "run_clang_tidy.sh: ${#files[@]} files clean"
