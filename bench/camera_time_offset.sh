#!/usr/bin/env bash
# Whether one camera's time offset (rig.yaml time_offset_s) agrees with its
# images: that camera alone is tracked from a reference motion, its offset
# moved by each of SHIFTS (ms), and the length of its motion compared with the
# reference's (bench/tracking_length.sh). While the rig accelerates, an offset
# later than the truth makes the camera's motion short and an earlier one long
# (docs/measurements.md, "PandaSet's right camera"). Prints the median length
# ratio per shift and the shift where it crosses 1.
#   bench/camera_time_offset.sh SEQUENCE CAMERA REFERENCE.tum "SHIFTS_MS" [first last step gap] [-- pdlvo_track flags]
# e.g. bench/camera_time_offset.sh /tmp/pandaset 4 /tmp/run/trajectory.tum "-45 -30 -15 0 15" 6 32 2 2
# REFERENCE holds one pose per frame of SEQUENCE, in order: its ground truth, or
# without one the odometry's own trajectory.tum (all cameras), which makes the
# check free of ground truth. Each track uses the finest level alone, its
# blocks chosen again after every solve (no coarse level's bias in the length).
set -euo pipefail
[ $# -ge 4 ] || { sed -n 2,14p "$0"; exit 1; }
seq="$1"; camera="$2"; reference="$3"; shifts="$4"; shift 4
range=(10 66 4 2)
if [ $# -ge 4 ] && [ "$1" != "--" ]; then range=("$1" "$2" "$3" "$4"); shift 4; fi
[ "${1:-}" = "--" ] && shift
[ -f "$seq/rig.yaml" ] || { echo "$seq: no rig.yaml (a pdlvo sequence is needed)" >&2; exit 1; }
[ -f "$reference" ] || { echo "$reference: no such file" >&2; exit 1; }
seq=$(realpath "$seq"); reference=$(realpath "$reference")
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/finest.yaml" <<'YAML'
tracking: {max_levels: 1, function_tolerance: 1e-8, parameter_tolerance: 1e-12, iterations_per_solve: 50,
           single_selection_below: 0, reselections: 8}
YAML
results="$work/results.txt"
for s in $shifts; do
  copy="$work/seq_$s"
  [ -e "$copy" ] && continue  # a shift given twice
  mkdir "$copy"
  for f in "$seq"/*; do ln -s "$(realpath "$f")" "$copy/"; done
  rm -f "$copy/rig.yaml" "$copy/groundtruth.tum"
  ln -s "$(realpath "$reference")" "$copy/groundtruth.tum"
  python3 - "$seq/rig.yaml" "$copy/rig.yaml" "$camera" "$s" <<'PY'
# Written for rig.yaml as pdlvo and its converters write it (each camera a
# block that starts with "- name:"); mask paths made absolute, since the copy
# lives elsewhere.
import os, re, sys
source, target, camera, shift_ms = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
folder = os.path.dirname(source)
lines = open(source).read().split('\n')
for i, l in enumerate(lines):
    m = re.match(r'(\s*mask:\s*)"?([^"#]+?)"?\s*(#.*)?$', l)
    if m and not os.path.isabs(m.group(2)):
        lines[i] = '%s"%s"' % (m.group(1), os.path.normpath(os.path.join(folder, m.group(2))))
starts = [i for i, l in enumerate(lines) if re.match(r'\s*- name:', l)]
if not 0 <= camera < len(starts):
    sys.exit('%s: no camera %d (it has %d)' % (source, camera, len(starts)))
end = starts[camera + 1] if camera + 1 < len(starts) else len(lines)
block = range(starts[camera], end)
found = [i for i in block if re.match(r'\s*time_offset_s:', lines[i])]
offset = float(lines[found[0]].split(':', 1)[1].split('#')[0]) if found else 0.0
text = 'time_offset_s: %.9f' % (offset + shift_ms / 1000.0)
if found:
    lines[found[0]] = re.sub(r'time_offset_s:.*', text, lines[found[0]])
else:  # no offset given: 0; written after the camera's name
    indent = re.match(r'(\s*)-', lines[starts[camera]]).group(1) + '  '
    lines.insert(starts[camera] + 1, indent + text)
open(target, 'w').write('\n'.join(lines))
PY
  ratio=$(bench/tracking_length.sh "$copy" "${range[@]}" -- --twist=gt --config="$work/finest.yaml" \
          --cameras="$camera" "$@" | awk '/length ratio/ {sub(",", "", $7); print $7}') || ratio=""
  echo "shift $s ms: median length ratio ${ratio:-none}"
  echo "$s ${ratio:-nan}" >> "$results"
done
python3 - "$results" <<'PY'
import math, sys
rows = [tuple(map(float, l.split())) for l in open(sys.argv[1]) if l.strip()]
rows = sorted(r for r in rows if not math.isnan(r[1]))
for (s0, r0), (s1, r1) in zip(rows, rows[1:]):
    if (r0 - 1.0) * (r1 - 1.0) <= 0.0 and r0 != r1:
        print('the ratio crosses 1 at a shift of %.1f ms' % (s0 + (1.0 - r0) * (s1 - s0) / (r1 - r0)))
        break
else:
    print('the ratio does not cross 1 within the shifts given')
PY
