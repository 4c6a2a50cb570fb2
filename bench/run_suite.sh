#!/usr/bin/env bash
# The paper-style evaluation: renders every scenario (cached) and runs the
# odometry in three modes: all cameras with cross-view pairs ("ours"), all
# cameras without them ("w/o CFDV"), the forward camera alone ("mono").
# Prints a markdown table. Usage:
#   bench/run_suite.sh [frames=300] [scale=1.0] [workdir=/tmp/pdlvo_suite] [pdlvo_run flags, e.g. --sequential]
set -euo pipefail
cd "$(dirname "$0")/.."
frames=${1:-300}
scale=${2:-1.0}
work=${3:-/tmp/pdlvo_suite}
flags=${4:-}
front=4  # rig camera looking along body +x (Ladybug camera 5)
mkdir -p "$work"
metric() { python3 -c "import json,sys; m=json.load(open(sys.argv[1])); print(sys.argv[2] % tuple(m[k] for k in sys.argv[3:]))" "$@"; }
echo "| scenario | length (m) | frames | ours ATE m (%) | w/o CFDV ATE m (%) | mono ATE m (%) | ours tracked % | ours ms/frame | ours wall ms/frame |"
echo "|---|---|---|---|---|---|---|---|---|"
for scenario in data/scenarios/*.yaml; do
  name=$(basename "$scenario" .yaml)
  seq="$work/seq_${name}_${frames}_${scale}"
  if [[ ! -d "$seq" ]]; then
    # Rendered aside and moved in whole: an interrupted render is never taken for the cache.
    rm -rf "$seq.partial"
    ./build/bin/pdlvo_synth --scenario="$scenario" --out="$seq.partial" --frames="$frames" --scale="$scale" > /dev/null 2>&1
    mv "$seq.partial" "$seq"
  fi
  # A run that fails shows as "failed", never as the figures of an earlier run.
  rm -rf "$work/$name/ours" "$work/$name/nocfdv" "$work/$name/mono"
  # $flags unquoted on purpose: empty, or several flags.
  ./build/bin/pdlvo_run --sequence="$seq" --out="$work/$name/ours" $flags > /dev/null 2>&1 || true
  ./build/bin/pdlvo_run --sequence="$seq" --out="$work/$name/nocfdv" --cross_view=false $flags > /dev/null 2>&1 || true
  ./build/bin/pdlvo_run --sequence="$seq" --out="$work/$name/mono" --cameras=$front $flags > /dev/null 2>&1 || true
  row="| $name | $(metric "$work/$name/ours/metrics.json" "%.1f" gt_path_length_m) | $frames"
  for mode in ours nocfdv mono; do
    if [[ -f "$work/$name/$mode/metrics.json" ]]; then
      row="$row | $(metric "$work/$name/$mode/metrics.json" "%.3f (%.2f%%)" ate_rmse_m ate_percent)"
    else
      row="$row | failed"
    fi
  done
  row="$row | $(metric "$work/$name/ours/metrics.json" "%.0f" tracked_frames) / $frames"
  row="$row | $(metric "$work/$name/ours/metrics.json" "%.0f" frame_ms_mean)"
  row="$row | $(metric "$work/$name/ours/metrics.json" "%.0f" wall_ms_per_frame) |"
  echo "$row"
done
