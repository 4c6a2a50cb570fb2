#!/usr/bin/env bash
# How long tracking makes the motion: frame k+gap tracked from the ground truth
# against keyframe k, k = first, first+step, ..., last, and the ratio of the
# estimated translation, projected on the true one, to the true one's length
# (below 1: too short). Prints each pair's ratio, then the median and mean.
#   bench/tracking_length.sh SEQUENCE [first last step gap] [-- pdlvo_track flags]
# e.g. bench/tracking_length.sh /tmp/ce100 10 66 4 2 -- --config=my.yaml
# SEQUENCE is a pdlvo sequence with groundtruth.tum, one pose per frame in order.
set -euo pipefail
cd "$(dirname "$0")/.."
seq="$1"; shift
first=10; last=66; step=4; gap=2
if [ $# -ge 4 ] && [ "$1" != "--" ]; then first=$1; last=$2; step=$3; gap=$4; shift 4; fi
[ "${1:-}" = "--" ] && shift
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for k in $(seq "$first" "$step" "$last"); do
  ./build/bin/pdlvo_track --sequence="$seq" --keyframe="$k" --frame=$((k + gap)) --init=gt \
    --json="$work/$k.json" "$@" > /dev/null 2>&1 || true  # a failed track still writes its estimate
done
python3 - "$seq/groundtruth.tum" "$work" "$first" "$last" "$step" "$gap" <<'PY'
import json, os, statistics, sys

def pose(v):  # TUM: x y z qx qy qz qw -> (R, t)
    x, y, z, w = v[3:7]
    R = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    return R, v[0:3]

def dot(a, b):
    return sum(p * q for p, q in zip(a, b))

gt = [pose([float(x) for x in l.split()[1:8]]) for l in open(sys.argv[1]) if l.strip() and not l.startswith('#')]
work, first, last, step, gap = sys.argv[2], *map(int, sys.argv[3:7])
ratios = []
for k in range(first, last + 1, step):
    path = os.path.join(work, '%d.json' % k)
    if not os.path.exists(path):
        continue
    (R_c, t_c), (_, t_k) = gt[k + gap], gt[k]
    # T_cur_kf = T_w_cur^-1 T_w_kf: its translation is R_c^T (t_k - t_c).
    d = [a - b for a, b in zip(t_k, t_c)]
    t_true = [dot([R_c[r][c] for r in range(3)], d) for c in range(3)]
    t_est = json.load(open(path))['t_cur_kf_m']
    ratios.append(dot(t_est, t_true) / dot(t_true, t_true))
if not ratios:
    sys.exit('no track gave an estimate')
print('per pair: ' + ' '.join('%.4f' % r for r in ratios))
print('length ratio over %d pairs: median %.4f, mean %.4f' % (len(ratios), statistics.median(ratios),
                                                               statistics.mean(ratios)))
PY
