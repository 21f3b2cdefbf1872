#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Instructions per call of ccal-bench's two cases under valgrind's callgrind:
# the program is run with 1 and with 11 calls, and the difference / 10 is
# reported, so start-up and file reading cancel. Usage (after a build):
#   bash bench/run-callgrind.sh [BUILD_DIR]    (default build/bench-release)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
build=${1:-build/bench-release}
if [ ! -f "$build/build.ninja" ]; then
  meson setup "$build" -Dbuildtype=release -Dtests=disabled > /dev/null
fi
ninja -C "$build" bench/ccal-bench > /dev/null
command -v valgrind > /dev/null || { echo "valgrind is not installed (apt-get install valgrind)"; exit 1; }
count() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$build/bench/ccal-bench" \
    --data bench/data --case "$1" --calls "$2" 2>&1 >/dev/null | awk '/Collected :/ {print $NF}'
}
for c in pose calib calib10 project project-1 epnp ransac tri-linear tri-refined tri-linear-1 tri-refined-1; do
  a=$(count "$c" 1)
  b=$(count "$c" 11)
  echo "$c: $(( (b - a) / 10 )) instructions per call"
done
if /usr/bin/python3 -c "import cv2" 2> /dev/null; then
  /usr/bin/python3 bench/peer-projectpoints.py
  /usr/bin/python3 bench/peer-pnp.py
  /usr/bin/python3 bench/peer-triangulate.py
  /usr/bin/python3 bench/peer-calibrate.py
else
  echo "peer: python3-opencv is not installed; the projection case's peer is not measured"
fi
"$build/bench/ccal-bench" --data bench/data --time
