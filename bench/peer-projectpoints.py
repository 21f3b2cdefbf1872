#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The peer's side of the projection benchmark: instructions per call of
OpenCV's cv::projectPoints (with its Jacobian, which cv2.projectPoints always
returns) on ccal-bench's projection case (100 points of a 10 x 10 grid, the
same camera and radtan lens), counted by callgrind as the inclusive cost of
cv::projectPoints itself (the Python call around it is not counted), with 1
and 11 calls, the difference / 10.

Usage: python3 bench/peer-projectpoints.py     (needs valgrind and Debian's python3-opencv)
"""
import os
import re
import subprocess
import sys
import tempfile

CHILD = r"""
import sys, numpy as np, cv2
n = int(sys.argv[1])
X = np.array([[-0.45 + 0.1 * (k % 10), -0.45 + 0.1 * (k // 10), 0.05 * (k % 3)] for k in range(100)])
K = np.array([[800.0, 0, 320], [0, 800, 240], [0, 0, 1]])
d = np.array([-0.25, 0.08, 0.001, -0.0005, 0.0])
r = np.array([0.1, -0.2, 0.05]); t = np.array([0.0, 0.0, 2.0])
for _ in range(n):
    p, J = cv2.projectPoints(X, r, t, K, d)
print(float(p.sum()), J.shape)
"""


def inclusive(n, tmp):
    script = os.path.join(tmp, "child.py")
    with open(script, "w") as fh:
        fh.write(CHILD)
    out = os.path.join(tmp, "cg.%d" % n)
    subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out, "/usr/bin/python3", script,
                    str(n)], check=True, capture_output=True)
    ann = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", out], check=True,
                         capture_output=True, text=True).stdout
    for line in ann.splitlines():
        if "cv::projectPoints(" in line:
            return int(re.match(r"\s*([\d,]+)", line).group(1).replace(",", ""))
    sys.exit("peer-projectpoints: cv::projectPoints not found in the profile")


with tempfile.TemporaryDirectory() as tmp:
    a, b = inclusive(1, tmp), inclusive(11, tmp)
print("peer cv::projectPoints (OpenCV %s), 100 points, radtan, with its Jacobian: %d instructions per call"
      % (subprocess.run(["/usr/bin/python3", "-c", "import cv2; print(cv2.__version__)"], capture_output=True,
                        text=True).stdout.strip(), (b - a) // 10))
