#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The peer's side of the triangulation benchmarks: instructions per call of
cv::triangulatePoints (linear, all 100 points of triangulate_100.csv at once)
and of cv::correctMatches followed by cv::triangulatePoints (the optimal
two-view correction, the refined case), counted by callgrind as the
inclusive cost of those calls, with 1 and 11 calls, the difference / 10.
The points are checked against ccal-bench's: the linear ones within the
noise of each other, the corrected ones against our refined ones (both the
reprojection-error minimum of two views).

Usage: python3 bench/peer-triangulate.py [BUILD_DIR]   (valgrind, python3-opencv)
"""
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
CHILD = r"""
import sys, numpy as np, cv2
case, n, path = sys.argv[1], int(sys.argv[2]), sys.argv[3]
lines = open(path).read().split("\n")
head = lines[0]
r2 = np.array([float(v) for v in head.split("rvec=")[1].split()[0].split(",")])
t2 = np.array([float(v) for v in head.split("tvec=")[1].split()[0].split(",")])
d = np.array([[float(v) for v in l.split(",")] for l in lines[2:] if l.strip()])
K = np.array([[800.0, 0, 320], [0, 800, 240], [0, 0, 1]])
R2, _ = cv2.Rodrigues(r2)
P1 = K @ np.hstack([np.eye(3), np.zeros((3, 1))])
P2 = K @ np.hstack([R2, t2.reshape(3, 1)])
tx = np.array([[0, -t2[2], t2[1]], [t2[2], 0, -t2[0]], [-t2[1], t2[0], 0]])
Ki = np.linalg.inv(K)
F = Ki.T @ tx @ R2 @ Ki
x1 = d[:, 3:5].T.reshape(1, -1, 2).copy()
x2 = d[:, 5:7].T.copy()
x1 = d[:, 3:5].reshape(1, -1, 2).copy()
x2 = d[:, 5:7].reshape(1, -1, 2).copy()
for _ in range(n):
    if case == "linear":
        Xh = cv2.triangulatePoints(P1, P2, x1.reshape(-1, 2).T, x2.reshape(-1, 2).T)
    else:
        c1, c2 = cv2.correctMatches(F, x1, x2)
        Xh = cv2.triangulatePoints(P1, P2, c1.reshape(-1, 2).T, c2.reshape(-1, 2).T)
X = (Xh[:3] / Xh[3]).T
print("CHECK", float(np.abs(X - d[:, 0:3]).max()), float(X.sum()))
"""


def inclusive(case, n, tmp):
    script = os.path.join(tmp, "child.py")
    with open(script, "w") as fh:
        fh.write(CHILD)
    out = os.path.join(tmp, "cg.%s.%d" % (case, n))
    r = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out, "/usr/bin/python3", script,
                        case, str(n), os.path.join(HERE, "data", "triangulate_100.csv")], check=True,
                       capture_output=True, text=True)
    check = [l for l in r.stdout.splitlines() if l.startswith("CHECK")][-1].split()
    ann = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", out], check=True,
                         capture_output=True, text=True).stdout
    total = 0
    for fn in ("cv::triangulatePoints(", "cv::correctMatches("):
        for line in ann.splitlines():
            if fn in line:
                total += int(re.match(r"\s*([\d,]+)", line).group(1).replace(",", ""))
                break
    if total == 0:
        sys.exit("peer-triangulate: the OpenCV calls were not found in the profile")
    return total, float(check[1]), float(check[2])


ver = subprocess.run(["/usr/bin/python3", "-c", "import cv2; print(cv2.__version__)"], capture_output=True,
                     text=True).stdout.strip()
with tempfile.TemporaryDirectory() as tmp:
    for case, what in (("linear", "cv::triangulatePoints"), ("refined", "cv::correctMatches + cv::triangulatePoints")):
        (a, _, _), (b, worst, chk) = inclusive(case, 1, tmp), inclusive(case, 11, tmp)
        print("peer %s (OpenCV %s), 100 points, two views: %d instructions per call; checksum %.9f, "
              "largest |X - truth| %.4f" % (what, ver, (b - a) // 10, chk, worst))
