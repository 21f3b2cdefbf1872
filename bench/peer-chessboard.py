#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The peer's side of the chessboard benchmark: instructions per 640 x 480
frame of cv::findChessboardCorners (9 x 6, default flags) and
cv::cornerSubPix (11 x 11 window, OpenCV's usual criteria) on opencv-doc's
left01.jpg, read as grey, counted by callgrind as the inclusive costs of the
two functions, with 1 and 3 calls, the difference / 2. The corners' mean is
printed as a RESULT line (ccal-bench prints its own for the same frame).

Usage: python3 bench/peer-chessboard.py     (needs valgrind, python3-opencv and opencv-doc)
"""
import re
import subprocess
import sys
import tempfile
import os

PHOTO = "/usr/share/doc/opencv-doc/examples/data/left01.jpg"
CHILD = r"""
import sys, numpy as np, cv2
n = int(sys.argv[1])
g = cv2.imread(sys.argv[2], cv2.IMREAD_GRAYSCALE)
for _ in range(n):
    ok, c = cv2.findChessboardCorners(g, (9, 6))
    c = cv2.cornerSubPix(g, c, (5, 5), (-1, -1), (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 0.001))
m = c.reshape(-1, 2).mean(axis=0)
print("RESULT cb %.6f %.6f" % (m[0], m[1]))
"""


def inclusive(n, tmp):
    script = os.path.join(tmp, "child.py")
    with open(script, "w") as fh:
        fh.write(CHILD)
    out = os.path.join(tmp, "cg.%d" % n)
    r = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out, "/usr/bin/python3", script,
                        str(n), PHOTO], check=True, capture_output=True, text=True)
    result = [l for l in r.stdout.splitlines() if l.startswith("RESULT")][-1]
    ann = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", out], check=True,
                         capture_output=True, text=True).stdout
    total = 0
    for fn in ("cv::findChessboardCorners(", "cv::cornerSubPix("):
        hits = [l for l in ann.splitlines() if fn in l]
        if not hits:
            sys.exit("peer-chessboard: %s not found in the profile" % fn)
        total += int(re.match(r"\s*([\d,]+)", hits[0]).group(1).replace(",", ""))
    return total, result


if not os.path.exists(PHOTO):
    sys.exit("peer-chessboard: %s missing (Debian's opencv-doc)" % PHOTO)
with tempfile.TemporaryDirectory() as tmp:
    (a, res), (b, _) = inclusive(1, tmp), inclusive(3, tmp)
print("peer cb cv::findChessboardCorners + cv::cornerSubPix, 640 x 480: %d instructions per call" % ((b - a) // 2))
print(res)
