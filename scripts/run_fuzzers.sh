#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang++, ASan + UBSan) in build-fuzz/
# and runs each for a bounded time, one after another.
#
#   scripts/run_fuzzers.sh [seconds_per_target] [target...]
#
# Default: 60 s per target, every target. Each run starts from the seeds in
# fuzz/corpus/<target>/ plus what earlier runs found (build-fuzz/corpus/<target>/,
# outside the repository). A crash, leak, timeout (10 s per input) or memory
# blow-up (2 GB) leaves its input in build-fuzz/artifacts/<target>/; keep it as
# a regression test in test/data/fuzz_regressions/<target>/ once fixed.
# Exits non-zero when any target found something.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds="${1:-60}"
shift || true
all_targets=(fuzz_rig_yaml fuzz_scenario_yaml fuzz_frames_csv fuzz_pcd fuzz_kitti_velodyne_bin
             fuzz_nclt_velodyne_sync fuzz_tum_trajectory fuzz_kitti_trajectory fuzz_odometry_config)
targets=("${@:-${all_targets[@]}}")

cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
  -DPDLVO_FUZZ=ON -DBUILD_TESTING=OFF > /dev/null
flock /tmp/pdlvo_build.lock cmake --build build-fuzz --target "${targets[@]}" -j2

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
found=0
summary=()
for target in "${targets[@]}"; do
  corpus="build-fuzz/corpus/${target}"
  artifacts="build-fuzz/artifacts/${target}"
  mkdir -p "${corpus}" "${artifacts}"
  log="build-fuzz/${target}.log"
  status=0
  "build-fuzz/fuzz/${target}" -max_total_time="${seconds}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="${artifacts}/" "${corpus}" "fuzz/corpus/${target}" > "${log}" 2>&1 || status=$?
  execs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "${log}" | grep -o '[0-9]*$' || echo '?')"
  findings="$(find "${artifacts}" -type f | wc -l)"
  summary+=("$(printf '%-26s %10s execs in %ss, corpus %5s files, findings %s (exit %s)' "${target}" "${execs}" \
    "${seconds}" "$(find "${corpus}" -type f | wc -l)" "${findings}" "${status}")")
  if [[ "${status}" -ne 0 || "${findings}" -ne 0 ]]; then
    found=1
    echo "${target}: see ${log} and ${artifacts}/" >&2
  fi
done
printf '%s\n' "${summary[@]}"
exit "${found}"
