#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The peer benchmark: both sides under valgrind's callgrind on the same data
# and counted by the same rule, cornercal's bench/ccal-bench and OpenCV's
# bench/ccal-peer (bench/peer-opencv.cpp against Debian's libopencv-dev,
# OpenCV's thread pool off), both release builds: each program is run with
# one call and with n calls of a case, and (difference) / (n - 1) is the
# instructions per call (start-up and file reading cancel). Writes
# bench-results.json, {"case": {"cornercal_instr": N, "opencv_instr": M,
# "same_minimum": true|false|null}}, and prints the table for
# docs/benchmarks.md. same_minimum compares the two results: the refined
# parameters to 1e-5 relative (the intrinsics each, the rotation and the
# translation vectors against their lengths: refinement, calibration), the chessboard's
# corners' mean to 0.1 px; null where the case has no minimum to compare
# (projection, triangulation, pose from nothing: ccal-peer exits 1 when
# OpenCV's answer is off the data's truth, ccal-bench when ours is). The
# "-1" cases are ours one call per point, against the same OpenCV call.
# With the arm-none-eabi toolchain and qemu-system-arm it also runs
# bench/m4f (a float build for the Cortex-M4F, instructions counted under
# QEMU's -icount) and adds its m4f_<case>_instr figures (corner_pairs,
# pose6, pose22, pose100, calib, calib10, project, epnp, ransac, tri_linear,
# tri_refined; docs/embedded.md).
# Usage: bash scripts/bench.sh [BUILD_DIR]   (default build/bench-release;
#        needs valgrind, g++, libopencv-dev, opencv-doc: scripts/deps.sh
#        bench; about 5 minutes)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
build=${1:-build/bench-release}
if [ ! -f "$build/build.ninja" ]; then
  meson setup "$build" -Dbuildtype=release -Dtests=disabled > /dev/null
fi
ninja -C "$build" bench/ccal-bench > /dev/null
for t in valgrind callgrind_annotate; do
  command -v $t > /dev/null || { echo "bench: $t is not installed (scripts/deps.sh bench)"; exit 1; }
done
if ! ninja -C "$build" bench/ccal-peer > /dev/null 2>&1; then
  echo "bench: bench/ccal-peer is not built: meson found no C++ compiler or no opencv4" \
       "(scripts/deps.sh bench, then meson setup --reconfigure $build)"
  exit 1
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
count() { # program case calls -> instructions of the whole run
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$build/bench/$1" \
    --data bench/data --case "$2" --calls "$3" 2>&1 >/dev/null | awk '/Collected :/ {print $NF}'
}
: > "$tmp/ours"
: > "$tmp/peer"
for c in pose6 pose pose100 calib calib10 cb project project-1 epnp ransac tri-linear tri-refined \
         tri-linear-1 tri-refined-1; do
  n=11
  case $c in calib10|cb) n=3 ;; esac
  a=$(count ccal-bench "$c" 1)
  b=$(count ccal-bench "$c" "$n")
  echo "$c $(( (b - a) / (n - 1) ))" >> "$tmp/ours"
  case $c in *-1) continue ;; esac
  a=$(count ccal-peer "$c" 1)
  b=$(count ccal-peer "$c" "$n")
  echo "$c $(( (b - a) / (n - 1) ))" >> "$tmp/peer"
done
"$build/bench/ccal-bench" --data bench/data | grep '^RESULT' > "$tmp/ours-results"
# the Cortex-M4F's figures (bench/m4f: instructions under QEMU's -icount)
m4f=build/bench-m4f
: > "$tmp/m4f"
if command -v arm-none-eabi-gcc > /dev/null && command -v qemu-system-arm > /dev/null; then
  if [ ! -f "$m4f/build.ninja" ]; then
    meson setup "$m4f" --cross-file ports/cross/cortex-m4f.ini -Dreal=float -Dbuildtype=release \
      -Dtests=disabled > /dev/null
  fi
  ninja -C "$m4f" bench/m4f/ccal-m4f-bench bench/m4f/ccal-m4f-corner-photo > /dev/null
  for prog in ccal-m4f-bench ccal-m4f-corner-photo; do
    qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \
      -semihosting-config enable=on,target=native -icount shift=6 -kernel "$m4f/bench/m4f/$prog" 2>&1 |
      tee "$tmp/m4f-out" | grep '^RESULT' >> "$tmp/m4f" || { cat "$tmp/m4f-out"; echo "bench: $prog failed"; exit 1; }
  done
else
  echo "bench: no arm-none-eabi-gcc or qemu-system-arm: the Cortex-M4F figures are left out"
fi
for c in pose6 pose pose100 calib calib10 cb project epnp ransac tri-linear tri-refined; do
  "$build/bench/ccal-peer" --data bench/data --case "$c" >> "$tmp/peer-results" ||
    { echo "bench: OpenCV's answer is wrong in case $c"; exit 1; }
done
/usr/bin/python3 - "$tmp" <<'PY'
import json, math, re, sys, os
tmp = sys.argv[1]
ours = dict(l.split() for l in open(os.path.join(tmp, "ours")))
mine = {l.split()[1]: [float(v) for v in l.split()[2:]] for l in open(os.path.join(tmp, "ours-results"))}
theirs = {l.split()[1]: [float(v) for v in l.split()[2:]] for l in open(os.path.join(tmp, "peer-results"))
          if l.startswith("RESULT")}
peer = dict((l.split()[0], int(l.split()[1])) for l in open(os.path.join(tmp, "peer")))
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
    res[case] = {"cornercal_instr": int(n), "opencv_instr": peer.get(case.removesuffix("-1")),
                 "same_minimum": same(case)}
for l in open(os.path.join(tmp, "m4f")):
    res[l.split()[1]] = int(l.split()[2])  # m4f_<case>_instr (and _bytes)
json.dump(res, open("bench-results.json", "w"), indent=1, sort_keys=True)
print("| case | cornercal | OpenCV 4.6 | ratio | same minimum |")
print("|---|---:|---:|---:|---|")
for case, r in res.items():
    if not isinstance(r, dict):
        continue
    o, c = r["opencv_instr"], r["cornercal_instr"]
    print("| %s | %s | %s | %s | %s |" % (case, format(c, ","), format(o, ",") if o else "—",
                                         "%.1f×" % (o / c) if o else "—",
                                         {True: "yes", False: "NO", None: "—"}[r["same_minimum"]]))
for case, r in res.items():
    if not isinstance(r, dict):
        print("%s: %s %s on the Cortex-M4F (QEMU -icount)" % (case, format(r, ","),
                                                               "bytes" if case.endswith("_bytes") else "instructions"))
bad = [c for c, r in res.items() if isinstance(r, dict) and r["same_minimum"] is False]
if bad:
    sys.exit("bench: not the same minimum: %s" % ", ".join(bad))
PY
echo "bench: bench-results.json written"
