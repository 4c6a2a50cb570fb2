#!/usr/bin/env bash
# Depth accuracy of the selected keyframe points on every scenario: renders a
# few frames with ground-truth depth and runs pdlvo_associate on them.
# Usage: scripts/measure_association.sh [frames=4] [scale=0.5] [workdir=/tmp/pdlvo_association]
set -euo pipefail
cd "$(dirname "$0")/.."
frames=${1:-4}
scale=${2:-0.5}
work=${3:-/tmp/pdlvo_association}
mkdir -p "$work"
printf "%-20s %8s %10s %12s %12s\n" scenario deskew selected median_rel outliers
for scenario in data/scenarios/*.yaml; do
  name=$(basename "$scenario" .yaml)
  ./build/bin/pdlvo_synth --scenario="$scenario" --out="$work/$name" --frames="$frames" --scale="$scale" \
    --write_depth > /dev/null 2>&1
  for deskew in none groundtruth; do
    rm -f "$work/$name"/assoc_*.json
    for ((i = 1; i < frames; i++)); do
      ./build/bin/pdlvo_associate --sequence="$work/$name" --frame="$i" --deskew="$deskew" \
        --json="$work/$name/assoc_$i.json" > /dev/null
    done
    python3 - "$work/$name" "$name" "$deskew" <<'PY'
import glob, json, sys
selected, med, out = 0, [], []
for f in sorted(glob.glob(sys.argv[1] + "/assoc_*.json")):
    for c in json.load(open(f))["cameras"]:
        if c["selected"] == 0 or c.get("median_rel_err") is None:
            continue
        selected += c["selected"]
        med.append((c["median_rel_err"], c["selected"]))
        out.append(c["outlier_frac"] * c["selected"])
med.sort()
acc, median = 0, float("nan")
for m, n in med:  # selection-weighted median of the per-camera medians
    acc += n
    if acc >= selected / 2:
        median = m
        break
print("%-20s %8s %10d %12.4f %12.4f" % (sys.argv[2], sys.argv[3], selected, median, sum(out) / max(selected, 1)))
PY
  done
done
