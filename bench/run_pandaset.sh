#!/usr/bin/env bash
# The real 360-degree rig: converts a PandaSet sequence (full size and half
# size, cached) and runs the odometry on it in every mode of the evaluation:
# all cameras with cross-view pairs ("ours"), without them ("w/o CFDV"), the
# front camera alone ("mono"), without the capture-time compensation,
# without the ego-vehicle mask, with the brightness fixed, and the LiDAR-only
# reference on the same scans. Prints a markdown table. Usage:
#   bench/run_pandaset.sh [pandaset sequence=../shared/data/pandaset_002] [workdir=/tmp/pdlvo_pandaset]
set -euo pipefail
cd "$(dirname "$0")/.."
pandaset=${1:-../shared/data/pandaset_002}
work=${2:-/tmp/pdlvo_pandaset}
mkdir -p "$work"
metric() { python3 -c "import json,sys; m=json.load(open(sys.argv[1])); print(sys.argv[2] % tuple(m[k] for k in sys.argv[3:]))" "$@"; }
cell() {  # ATE m (%) and the frames tracked of one run, or "failed"
  if [[ -f "$1/metrics.json" ]]; then
    python3 -c "import json,sys; m=json.load(open(sys.argv[1])); t='%d/%d' % (m['tracked_frames'], m['frames']);
print('%.4f (%.2f%%), %s' % (m['ate_rmse_m'], m['ate_percent'], t) if 'ate_rmse_m' in m else 'no ATE, ' + t)" "$1/metrics.json"
  else
    echo failed
  fi
}
printf 'compensate_time_offsets: false\n' > "$work/no_compensation.yaml"
printf 'tracking:\n  brightness: fixed\nba:\n  brightness: fixed\n' > "$work/fixed_brightness.yaml"
echo "| size | ours ATE m (%), tracked | RPE 1 s m | ms/frame | w/o CFDV | mono (front) | no time compensation | no mask | fixed brightness | LiDAR only ATE m (%) |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for downscale in 1 2; do
  seq="$work/seq_ds$downscale"
  if [[ ! -d "$seq" ]]; then
    ./scripts/pandaset_to_pdlvo.py --sequence="$pandaset" --out="$seq" --downscale="$downscale" > /dev/null
  fi
  # The same sequence without its mask: the rig file without the mask lines, the rest linked.
  unmasked="$work/seq_ds${downscale}_unmasked"
  rm -rf "$unmasked" && mkdir -p "$unmasked"
  for entry in "$seq"/*; do [[ "$(basename "$entry")" == rig.yaml ]] || ln -s "$(realpath "$entry")" "$unmasked/"; done
  grep -v '^ *mask:' "$seq/rig.yaml" > "$unmasked/rig.yaml"
  out="$work/ds$downscale"
  rm -rf "$out"
  ./build/bin/pdlvo_run --sequence="$seq" --out="$out/ours" > /dev/null 2>&1 || true
  ./build/bin/pdlvo_run --sequence="$seq" --out="$out/nocfdv" --cross_view=false > /dev/null 2>&1 || true
  ./build/bin/pdlvo_run --sequence="$seq" --out="$out/mono" --cameras=0 > /dev/null 2>&1 || true
  ./build/bin/pdlvo_run --sequence="$seq" --out="$out/nocomp" --config="$work/no_compensation.yaml" > /dev/null 2>&1 || true
  ./build/bin/pdlvo_run --sequence="$unmasked" --out="$out/nomask" > /dev/null 2>&1 || true
  ./build/bin/pdlvo_run --sequence="$seq" --out="$out/fixed" --config="$work/fixed_brightness.yaml" > /dev/null 2>&1 || true
  mkdir -p "$out/lidar"
  ./build/bin/pdlvo_lidar_odometry --sequence="$seq" --out="$out/lidar/trajectory.tum" --json="$out/lidar/metrics.json" \
    > /dev/null 2>&1 || true
  row="| $(python3 -c "import sys; print({'1': '1920x1080', '2': '960x540'}[sys.argv[1]])" "$downscale") | $(cell "$out/ours")"
  if [[ -f "$out/ours/metrics.json" ]]; then
    row="$row | $(metric "$out/ours/metrics.json" "%.4f" rpe_trans_rmse_m) | $(metric "$out/ours/metrics.json" "%.0f" frame_ms_mean)"
  else
    row="$row | | "
  fi
  for mode in nocfdv mono nocomp nomask fixed; do row="$row | $(cell "$out/$mode")"; done
  if [[ -f "$out/lidar/metrics.json" ]]; then
    row="$row | $(metric "$out/lidar/metrics.json" "%.4f (%.2f%%)" ate_rmse_m ate_percent) |"
  else
    row="$row | failed |"
  fi
  echo "$row"
done
