#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The peer benchmark: both sides under valgrind's callgrind on the same data,
# cornercal's bench/ccal-bench (a release build) and OpenCV 4.6 through
# Debian's python3-opencv (bench/peer-*.py: the inclusive cost of the
# OpenCV function itself, the Python around it not counted). Writes
# bench-results.json, {"case": {"cornercal_instr": N, "opencv_instr": M,
# "same_minimum": true|false|null}}, and prints the table for
# docs/benchmarks.md. same_minimum compares the two results: the refined
# parameters to 1e-5 relative (the intrinsics each, the rotation and the
# translation vectors against their lengths: refinement, calibration), the chessboard's
# corners' mean to 0.1 px; null where the case has no minimum to compare
# (projection, triangulation, pose from nothing: their checks are in the
# peer scripts' output).
# Usage: bash scripts/bench.sh [BUILD_DIR]   (default build/bench-release;
#        needs valgrind, python3-opencv, opencv-doc; about 5 minutes)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
build=${1:-build/bench-release}
if [ ! -f "$build/build.ninja" ]; then
  meson setup "$build" -Dbuildtype=release -Dtests=disabled > /dev/null
fi
ninja -C "$build" bench/ccal-bench > /dev/null
for t in valgrind callgrind_annotate; do
  command -v $t > /dev/null || { echo "bench: $t is not installed (apt-get install valgrind)"; exit 1; }
done
/usr/bin/python3 -c "import cv2" 2> /dev/null || { echo "bench: python3-opencv is not installed"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
count() { # case calls -> instructions of the whole run
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$build/bench/ccal-bench" \
    --data bench/data --case "$1" --calls "$2" 2>&1 >/dev/null | awk '/Collected :/ {print $NF}'
}
: > "$tmp/ours"
for c in pose6 pose pose100 calib calib10 cb project epnp ransac tri-linear tri-refined; do
  n=11
  case $c in calib10|cb) n=3 ;; esac
  a=$(count "$c" 1)
  b=$(count "$c" "$n")
  echo "$c $(( (b - a) / (n - 1) ))" >> "$tmp/ours"
done
"$build/bench/ccal-bench" --data bench/data | grep '^RESULT' > "$tmp/ours-results"
for p in refine calibrate chessboard projectpoints pnp triangulate; do
  /usr/bin/python3 "bench/peer-$p.py" > "$tmp/peer-$p.txt"
done
/usr/bin/python3 - "$tmp" <<'PY'
import json, math, re, sys, os
tmp = sys.argv[1]
ours = dict(l.split() for l in open(os.path.join(tmp, "ours")))
mine = {l.split()[1]: [float(v) for v in l.split()[2:]] for l in open(os.path.join(tmp, "ours-results"))}
peer_txt = {p: open(os.path.join(tmp, "peer-%s.txt" % p)).read() for p in
            ("refine", "calibrate", "chessboard", "projectpoints", "pnp", "triangulate")}
theirs = {l.split()[1]: [float(v) for v in l.split()[2:]] for t in peer_txt.values() for l in t.splitlines()
          if l.startswith("RESULT")}
m = re.search(r"fx ([\d.]+) fy ([\d.]+) cx ([\d.]+) cy ([\d.]+)", peer_txt["calibrate"])
theirs["calib10"] = [float(v) for v in m.groups()]
def instr(text, key):
    m = re.search(key + r"[^\n]*?: (\d+) instructions per call", text)
    return int(m.group(1)) if m else None
peer = {"pose6": instr(peer_txt["refine"], "peer pose6"), "pose": instr(peer_txt["refine"], "peer pose22"),
        "pose100": instr(peer_txt["refine"], "peer pose100"), "calib": instr(peer_txt["refine"], "peer calib"),
        "calib10": instr(peer_txt["calibrate"], "peer cv::calibrateCamera"),
        "cb": instr(peer_txt["chessboard"], "peer cb"), "project": instr(peer_txt["projectpoints"], "peer cv::projectPoints"),
        "epnp": instr(peer_txt["pnp"], "peer cv::solvePnP"), "ransac": instr(peer_txt["pnp"], "peer cv::solvePnPRansac"),
        "tri-linear": instr(peer_txt["triangulate"], "peer cv::triangulatePoints"),
        "tri-refined": instr(peer_txt["triangulate"], "peer cv::correctMatches")}
keymap = {"pose": "pose22"}
def same(case):
    k = keymap.get(case, case)
    if k not in mine or k not in theirs:
        return None
    a, b = mine[k], theirs[k]
    if case == "cb":
        return max(abs(x - y) for x, y in zip(a, b)) <= 0.1
    if len(a) == 10:  # f p cu cv, then r and t: each vector against its length
        rel = [abs(x - y) / max(abs(y), 1e-12) for x, y in zip(a[:4], b[:4])]
        for s0 in (4, 7):
            rel.append(math.dist(a[s0:s0 + 3], b[s0:s0 + 3]) / max(math.hypot(*b[s0:s0 + 3]), 1e-12))
        return max(rel) <= 1e-5
    return max(abs(x - y) / max(abs(y), 1e-12) for x, y in zip(a, b)) <= 1e-5
res = {}
for case, n in ours.items():
    res[case] = {"cornercal_instr": int(n), "opencv_instr": peer.get(case), "same_minimum": same(case)}
json.dump(res, open("bench-results.json", "w"), indent=1, sort_keys=True)
print("| case | cornercal | OpenCV 4.6 | ratio | same minimum |")
print("|---|---:|---:|---:|---|")
for case, r in res.items():
    o, c = r["opencv_instr"], r["cornercal_instr"]
    print("| %s | %s | %s | %s | %s |" % (case, format(c, ","), format(o, ",") if o else "—",
                                         "%.1f×" % (o / c) if o else "—",
                                         {True: "yes", False: "NO", None: "—"}[r["same_minimum"]]))
bad = [c for c, r in res.items() if r["same_minimum"] is False]
if bad:
    sys.exit("bench: not the same minimum: %s" % ", ".join(bad))
PY
echo "bench: bench-results.json written"
