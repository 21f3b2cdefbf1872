#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# ccal-triangulate on the bundled Kaneko example and the synthetic scene:
# both cameras and the two unknown points with error bars, the exact root of
# the 6-digit data, tracks and lines, --csv/--svg, and malformed input.
set -euo pipefail
wrapper=${CCAL_TOOL_WRAPPER:-}
tool() { $wrapper "$tool_path" "$@"; }
tool_path=$1
data=$2
real=${CCAL_REAL:-double}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
tool --json "$data/example.tri" > "$tmp/ex.json"
tool --json --csv "$tmp/syn.csv" --svg "$tmp/syn.svg" "$data/synthetic.tri" > "$tmp/syn.json"
python3 - "$tmp" "$real" <<'PY'
import csv, json, sys, xml.etree.ElementTree as ET
t, real = sys.argv[1], sys.argv[2]
e = json.load(open(t + "/ex.json"))
assert [c["name"] for c in e["cameras"]] == ["A", "B"]
assert [p["id"] for p in e["points"]] == [4, 5]
if real == "double":
    assert e["status"] == "ok" and e["cost"] < 1e-18, e["cost"]
    assert e["ill_conditioned"] is True
    truth = {"A": (1.46, 9.72, 1.84, 790), "B": (5.64, 9.44, 1.78, 735)}
    for c in e["cameras"]:
        tr = truth[c["name"]]
        for k in range(3):  # the truth within 3 sigma of the root
            assert abs(c["O"][k] - tr[k]) <= 3 * c["sigma"]["O"][k], (c["name"], k)
        assert abs(c["B"] - tr[3]) <= 3 * c["sigma"]["B"]
        assert all(s > 0 for s in c["sigma"]["O"])
    for p in e["points"]:
        assert all(s > 0 for s in p["sigma"])
s = json.load(open(t + "/syn.json"))
assert s["status"] == "ok" and s["ill_conditioned"] is False
assert len(s["points"]) == 6 and all(max(p["sigma"]) < 0.02 for p in s["points"])
assert len(s["tracks"]) == 3
for tr in s["tracks"]:
    assert len(tr["points"]) == 20 and all(p["status"] == "ok" for p in tr["points"])
    assert tr["line"]["status"] == "ok" and tr["line"]["rms"] < 0.02
d = s["tracks"][0]["line"]["dir"]  # L1 runs along (2, 4, 0.2)
n = (2 * 2 + 4 * 4 + 0.2 * 0.2) ** 0.5
assert abs(d[0] * 2 / n + d[1] * 4 / n + d[2] * 0.2 / n) > 0.9999
rows = list(csv.DictReader(open(t + "/syn.csv")))
assert len(rows) == 6 + 60 and rows[0]["kind"] == "unknown"
svg = ET.parse(t + "/syn.svg").getroot()
# the 6 unknown points' ellipses in 3 panels (the legend's sample is not a mark)
assert sum(1 for x in svg.iter() if x.tag.endswith("ellipse") and x.get("class") == "mark") == 18
print("ccal-triangulate json/csv/svg ok")
PY
tool "$data/example.tri" | grep -q "ILL-CONDITIONED"
# the same data in camera coordinates (X = XGB - 255.5, Z = 255.5 - ZGB) give the same root
awk '/^board_centre/ {print "coords camera"; next}
     /^obs / {printf "obs %s %s %.7f %.7f\n", $2, $3, $4 - 255.5, 255.5 - $5; next} {print}' \
  "$data/example.tri" > "$tmp/cam.tri"
tool --json "$tmp/cam.tri" > "$tmp/cam.json"
python3 - "$tmp" <<'PY'
import json, sys
a = json.load(open(sys.argv[1] + "/ex.json")); b = json.load(open(sys.argv[1] + "/cam.json"))
for ca, cb in zip(a["cameras"], b["cameras"]):
    assert abs(ca["B"] - cb["B"]) < 1e-3 * ca["B"], (ca["B"], cb["B"])
print("camera coordinates ok")
PY
bad() {
  local name=$1 expect=$2
  set +e
  tool "$tmp/$name" > "$tmp/out" 2> "$tmp/err"
  local rc=$?
  set -e
  if [ "$rc" -ne 2 ] || [ -s "$tmp/out" ] || ! grep -qF -- "$expect" "$tmp/err"; then
    echo "FAIL $name: rc $rc"; cat "$tmp/err"; exit 1
  fi
}
sed 's/^obs A 1 395.631/obs A 1 39x5.631/' "$data/example.tri" > "$tmp/num.tri"; bad num.tri "not a finite number: 39x5.631"
sed 's/^obs A 1 /obs C 1 /' "$data/example.tri" > "$tmp/cam.tri"; bad cam.tri "unknown camera"
sed 's/^unknown 5 /unknown 4 /' "$data/example.tri" > "$tmp/dup.tri"; bad dup.tri "duplicate point id: 4"
grep -v '^end$' "$data/example.tri" > "$tmp/trunc.tri"; bad trunc.tri "truncated"
sed 's/^ccal-triangulate 1$/ccal-triangulate 7/' "$data/example.tri" > "$tmp/ver.tri"; bad ver.tri "unsupported version"
sed 's/^obs B 5 /obs B 9 /' "$data/example.tri" > "$tmp/pt.tri"; bad pt.tri "observation of a point that is not listed"
# too few equations: drop a known point's two views -> exit 1 with advice
grep -v '^obs . 3 ' "$data/example.tri" > "$tmp/few.tri"
set +e
tool "$tmp/few.tri" > "$tmp/out" 2> "$tmp/err"; rc=$?
set -e
[ "$rc" -eq 1 ] && [ ! -s "$tmp/out" ] || { echo "infeasible: rc $rc"; cat "$tmp/err"; exit 1; }
tool --help | grep -q "usage: ccal-triangulate"
echo "ccal-triangulate tests ok"
