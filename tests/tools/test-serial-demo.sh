#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The bundled serial demo (data/serial-demo/README.md), as its README runs it:
# ccal-capture on the three frames, ccal-serial on the bytes with the scene
# and with the camera file; every pose within 1e-3 rad and 1 mm of truth.csv.
# Usage: test-serial-demo.sh CCAL_CAPTURE CCAL_SERIAL DATA_DIR
set -euo pipefail
capture=$1 serial=$2 data=$3/serial-demo
wrap=${CCAL_TOOL_WRAPPER:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
$wrap "$capture" "$data"/frame*.pgm -o "$tmp/demo.wire" 2> "$tmp/capture.log"
grep -c "12 marks" "$tmp/capture.log" | grep -qx 3 || { cat "$tmp/capture.log"; echo "FAIL: 12 marks in each frame"; exit 1; }
for extra in "" "--camera $data/camera.yaml"; do
  if [ -n "$extra" ] && [ "${CCAL_HAVE_YAML:-1}" = 0 ]; then
    echo "serial demo: the --camera run is not made: this build has no libyaml (cross build)"
    continue
  fi
  # shellcheck disable=SC2086 # $extra is two words or none
  $wrap "$serial" --scene "$data/scene.txt" $extra --json "$tmp/demo.wire" > "$tmp/poses.json"
  python3 - "$tmp/poses.json" "$data/truth.csv" "${extra:-scene only}" <<'PY'
import csv, json, sys
poses = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
truth = {int(r["seq"]): r for r in csv.DictReader(open(sys.argv[2]))}
assert len(poses) == 3, "%d poses" % len(poses)
worst_r = worst_t = 0.0
for p in poses:
    t = truth[p["seq"]]
    assert p["status"] == "ok" and p["matched"] == 12, p
    worst_r = max([worst_r] + [abs(a - float(t["r%d" % k])) for k, a in enumerate(p["r"])])
    worst_t = max([worst_t] + [abs(a - float(t["t%d" % k])) for k, a in enumerate(p["t"])])
print("serial demo (%s): 3 poses, worst |dr| %.2e rad, |dt| %.2f mm" % (sys.argv[3], worst_r, 1e3 * worst_t))
assert worst_r < 1e-3 and worst_t < 1e-3, "poses off the truth"
PY
done
