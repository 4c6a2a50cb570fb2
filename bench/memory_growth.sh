#!/usr/bin/env bash
# Peak memory and time per frame of pdlvo_run against the length of the run:
# renders campus_day (cached) and runs the odometry on its first N frames for
# each N given, reporting peak RSS (GNU time) and wall ms per frame.
#   bench/memory_growth.sh [scale] [N ...]     default: 0.5 500 2000
set -euo pipefail
cd "$(dirname "$0")/.."
scale="${1:-0.5}"
shift || true
lengths=("$@")
[ ${#lengths[@]} -eq 0 ] && lengths=(500 2000)
longest=$(printf '%s\n' "${lengths[@]}" | sort -n | tail -1)
work="${PDLVO_BENCH_DIR:-/tmp/pdlvo_memory}"
seq="$work/seq_campus_day_${longest}_${scale}"
mkdir -p "$work"
if [ ! -d "$seq" ]; then
  # Rendered aside and moved in whole: an interrupted render is never taken for the cache.
  echo "rendering $longest frames of campus_day at scale $scale into $seq" >&2
  rm -rf "$seq.partial"
  ./build/bin/pdlvo_synth --scenario=data/scenarios/campus_day.yaml --out="$seq.partial" --frames="$longest" --scale="$scale" >&2
  mv "$seq.partial" "$seq"
fi
printf '| frames | peak RSS (MB) | wall ms/frame | frame_ms_mean | tracked | keyframes | ATE %% |\n|---|---|---|---|---|---|---|\n'
for n in "${lengths[@]}"; do
  out="$work/run_$n"
  start=$(date +%s.%N)
  /usr/bin/time -f '%M' -o "$work/rss_$n" ./build/bin/pdlvo_run --sequence="$seq" --max_frames="$n" --out="$out" \
    > "$work/log_$n" 2>&1
  end=$(date +%s.%N)
  python3 - "$n" "$(cat "$work/rss_$n")" "$start" "$end" "$out/metrics.json" <<'PY'
import json, sys
n, rss_kb, start, end, metrics = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
m = json.load(open(metrics))
print('| %d | %.0f | %.1f | %.1f | %d | %d | %.3f |' % (n, rss_kb / 1024, 1000 * (end - start) / n, m['frame_ms_mean'],
      m['tracked_frames'], m['keyframes'], m.get('ate_percent', float('nan'))))
PY
done
