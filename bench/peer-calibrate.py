#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The peer's side of the multi-view calibration benchmark: instructions per
call of cv::calibrateCamera on calib_planar_10views.csv (10 views of a 9 x 6
board, 0.5 px noise) with the file's flags 232 (k1 k2 k3 fixed, tangential
zero: fx fy cx cy and the poses free) and OpenCV's default stopping rule,
counted by callgrind as the inclusive cost of cv::calibrateCamera itself
(the Python call around it is not counted), with 1 and 3 calls, the
difference / 2. The result is printed to compare with ccal-bench's
calib10 case (the same minimum).

Usage: python3 bench/peer-calibrate.py     (needs valgrind and Debian's python3-opencv)
"""
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
CHILD = r"""
import sys, numpy as np, cv2
n, path = int(sys.argv[1]), sys.argv[2]
rows = [l for l in open(path) if not l.startswith("#")][1:]
d = np.array([[float(v) for v in l.split(",")] for l in rows])
obj = [d[d[:, 0] == v, 1:4].astype(np.float32) for v in range(10)]
img = [d[d[:, 0] == v, 4:6].astype(np.float32).reshape(-1, 1, 2) for v in range(10)]
for _ in range(n):
    rms, K, dist, rv, tv = cv2.calibrateCamera(obj, img, (640, 480), None, None, flags=232)
print("RESULT fx %.6f fy %.6f cx %.6f cy %.6f rms %.9f" % (K[0, 0], K[1, 1], K[0, 2], K[1, 2], rms))
"""


def inclusive(n, tmp):
    script = os.path.join(tmp, "child.py")
    with open(script, "w") as fh:
        fh.write(CHILD)
    out = os.path.join(tmp, "cg.%d" % n)
    r = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out, "/usr/bin/python3", script,
                        str(n), os.path.join(HERE, "data", "calib_planar_10views.csv")], check=True,
                       capture_output=True, text=True)
    result = [l for l in r.stdout.splitlines() if l.startswith("RESULT")][-1][7:]
    ann = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", out], check=True,
                         capture_output=True, text=True).stdout
    for line in ann.splitlines():
        if "cv::calibrateCamera(" in line:
            return int(re.match(r"\s*([\d,]+)", line).group(1).replace(",", "")), result
    sys.exit("peer-calibrate: cv::calibrateCamera not found in the profile")


with tempfile.TemporaryDirectory() as tmp:
    (a, res), (b, _) = inclusive(1, tmp), inclusive(3, tmp)
print("peer cv::calibrateCamera, 10 views, flags 232: %d instructions per call (%s)" % ((b - a) // 2, res))
