#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# ccal-corner on the bundled experiments: the JSON report carries the
# paper's numbers (Tables 2-4, 8-10, 14), --svg writes a drawing, and
# malformed files exit 2 naming file:line with nothing on stdout.
set -euo pipefail
wrapper=${CCAL_TOOL_WRAPPER:-}
tool() { $wrapper "$tool_path" "$@"; }
tool_path=$1
data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

tool --json --svg "$tmp/exp1.svg" "$data/exp1.corner" > "$tmp/exp1.json"
tool --json "$data/exp2.corner" > "$tmp/exp2.json"
# tolerances per precision of the build (CCAL_REAL from Meson)
real=${CCAL_REAL:-double}
python3 - "$tmp" "$real" <<'PY'
import json, sys, xml.etree.ElementTree as ET
t = sys.argv[1]
flt = sys.argv[2] == "float"
REL = 5e-4 if flt else 1e-5      # relative, T and f
ANG = 2e-3 if flt else 1e-5      # degrees
PX = 2e-3 if flt else 1e-5       # residual means, px
def close(a, b, rel):
    rel = max(rel, REL)
    assert abs(a - b) <= rel * max(1.0, abs(b)), (a, b)
e1 = json.load(open(t + "/exp1.json"))
r = e1["rotation4_deg"]
for k, v in (("alpha", 10.141976), ("beta", 39.845717), ("gamma", 1.293135)):
    assert abs(r[k] - v) < ANG, (k, r[k])
r3 = e1["rotation3_deg"]
for k, v in (("alpha", 11.938960), ("beta", 41.335626), ("gamma", 1.601175)):
    assert abs(r3[k] - v) < ANG, (k, r3[k])
assert len(e1["candidates"]) == 8 and [c["chosen"] for c in e1["candidates"]].count(True) == 1
assert e1["candidates"][0]["chosen"]
b = e1["best"]
assert (b["i"], b["j"]) == (14, 17), (b["i"], b["j"])
close(b["f4"], 4150.030025, 1e-5)
for a, v in zip(b["T4"], (-1613.473515, 448.988004, -1931.999921)):
    close(a, v, 1e-5)
close(b["f3"], 3441.012690, 1e-5)
m = e1["residual_mean_px"]
for a, v in zip(m["image4"] + m["image3"], (1.349814, 2.899297, 0.968543, 2.484175)):
    assert abs(a - v) < PX, (a, v)
acc = sorted((p["i"], p["j"]) for p in e1["pairs"] if p["accepted"])
assert acc == [(3, 4), (4, 8), (4, 11), (4, 12), (8, 12), (8, 14), (8, 17), (11, 17), (14, 17)], acc
assert len(e1["pairs"]) == 36
assert len(e1["residuals"]) == 22
ref = e1["refined"]["image4"]
assert ref["status"] == "ok", ref
assert sum(ref["mean_abs_px"]) <= sum(m["image4"]), (ref["mean_abs_px"], m["image4"])
assert ref["sigma_f"] > 0 and all(v > 0 for v in ref["sigma_T"])
assert e1["refined"]["image3"]["status"] == "ok"
s = e1["accepted_summary"]
assert (s["most_near"]["i"], s["most_near"]["j"]) == (11, 17)
e2 = json.load(open(t + "/exp2.json"))
assert abs(e2["rotation4_deg"]["beta"] - 39.309080) < ANG
assert (e2["best"]["i"], e2["best"]["j"]) == (4, 14)
close(e2["best"]["f4"], 3608.869, 1e-5)
acc2 = sorted((p["i"], p["j"]) for p in e2["pairs"] if p["accepted"])
assert acc2 == [(2, 4), (3, 4), (3, 8), (3, 12), (4, 8), (4, 11), (4, 12), (4, 14)], acc2
svg = ET.parse(t + "/exp1.svg").getroot()
circles = [e for e in svg.iter() if e.tag.endswith("circle") and e.get("class") == "mark"]
assert len(circles) == 44, len(circles)
print("ccal-corner json/svg ok")
PY

# the text report names the solution and the residual means
tool "$data/exp1.corner" > "$tmp/exp1.txt"
grep -q "chosen A1: frame 4 alpha' 10.14" "$tmp/exp1.txt"
grep -q "Solution from pair (14,17) (named in the file)" "$tmp/exp1.txt"
if [ "$real" = double ]; then
  # the text report against Table 4's printed means (not against this
  # program's own output): ours are 1.3498140, 2.8992968, 0.9685417,
  # 2.4841749; the paper prints 0.968543 for the third, 1.3e-6 px from ours,
  # which is the size of the rounding of the 6-decimal input coordinates
  # (+-5e-7 px each), so the band is 2e-6 px
  python3 - "$tmp/exp1.txt" <<'PY'
import re, sys
line = next(l for l in open(sys.argv[1]) if l.strip().startswith("mean |diff|: image 4"))
got = [float(x) for x in re.findall(r"-?\d+\.\d+", line)]
for a, v in zip(got, (1.349814, 2.899297, 0.968543, 2.484175)):
    assert abs(a - v) <= 2e-6, (a, v)
PY
fi

# malformed input: exit 2, file:line message, nothing on stdout
bad() {
  local name=$1 expect=$2
  set +e
  tool "$tmp/$name" > "$tmp/out" 2> "$tmp/err"
  local rc=$?
  set -e
  if [ "$rc" -ne 2 ] || [ -s "$tmp/out" ] || ! grep -qF -- "$expect" "$tmp/err"; then
    echo "FAIL $name: rc $rc, stderr:"; cat "$tmp/err"; echo "stdout:"; head -3 "$tmp/out"; exit 1
  fi
}
sed 's/^rat 0.94$/rat 0.9x4/' "$data/exp1.corner" > "$tmp/num.corner"; bad num.corner "num.corner:5: not a finite number: 0.9x4"
sed 's/^rat 0.94$/ratio 0.94/' "$data/exp1.corner" > "$tmp/key.corner"; bad key.corner "key.corner:5: unknown key: ratio"
head -n 30 "$data/exp1.corner" > "$tmp/trunc.corner"; bad trunc.corner "truncated"
sed 's/^3 0 -150 0 /2 0 -150 0 /' "$data/exp1.corner" > "$tmp/dup.corner"; bad dup.corner "duplicate point id: 2"
sed 's/^ccal-corner 1$/ccal-corner 9/' "$data/exp1.corner" > "$tmp/ver.corner"; bad ver.corner "ver.corner:4: unsupported version"
grep -v '^psi_deg' "$data/exp1.corner" > "$tmp/miss.corner"; bad miss.corner "missing key"
sed 's/^5 0 -50 150 .*/5 0 -50 150 1 2/' "$data/exp1.corner" > "$tmp/cols.corner"; bad cols.corner "expected 8 fields"
sed 's/^7 0 -150 150  -151.385193/7 0 -150 150  nan/' "$data/exp1.corner" > "$tmp/nan.corner"; bad nan.corner "not a finite number: nan"
sed 's/^pair 14 17$/pair 14 99/' "$data/exp1.corner" > "$tmp/pair.corner"; bad pair.corner "'pair' must name"
# parallel axis images: the rotation has no solution -> exit 1, nothing on stdout
sed 's/^axes 1 2 3 1 1 4$/axes 1 2 1 2 1 4/' "$data/exp1.corner" > "$tmp/par.corner"
set +e
tool "$tmp/par.corner" > "$tmp/out" 2> "$tmp/err"; rc=$?
set -e
[ "$rc" -eq 1 ] && [ ! -s "$tmp/out" ] && grep -q "degenerate geometry" "$tmp/err" || { echo "parallel axes: rc $rc"; cat "$tmp/err"; exit 1; }
tool --help | grep -q "usage: ccal-corner"
echo "ccal-corner tests ok"
