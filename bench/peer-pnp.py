#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The peer's side of the pose-from-nothing benchmarks: instructions per call
of cv::solvePnP (SOLVEPNP_EPNP) on pnp_100.csv's noisy pixels, and of
cv::solvePnPRansac on the same pixels with 30 % of the points moved exactly
as ccal-bench moves them (point k with k % 10 < 3 by 40 + k px in the
direction 2.4 k rad), the pixel bound sqrt(-2 ln 1e-3) 0.5 px (ccal's
default outlier bound at sigma 0.5), confidence 0.999, at most 1000
iterations. Counted by callgrind as the inclusive cost of the OpenCV call
itself, with 1 and 11 calls, the difference / 10. Both results are checked
(the pose within 1e-2 of the truth), and RANSAC's misclassified points are
reported.

Usage: python3 bench/peer-pnp.py     (needs valgrind and Debian's python3-opencv)
"""
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
CHILD = r"""
import sys, math, numpy as np, cv2
cv2.setRNGSeed(1)
case, n, path = sys.argv[1], int(sys.argv[2]), sys.argv[3]
rows = [l for l in open(path) if not l.startswith("#")][1:]
d = np.array([[float(v) for v in l.split(",")] for l in rows])
X, uv = d[:, 0:3].copy(), d[:, 5:7].copy()
K = np.array([[800.0, 0, 320], [0, 800, 240], [0, 0, 1]])
if case == "ransac":
    for k in range(len(X)):
        if k % 10 < 3:
            uv[k] += (40.0 + k) * np.array([math.cos(2.4 * k), math.sin(2.4 * k)])
for _ in range(n):
    if case == "epnp":
        ok, r, t = cv2.solvePnP(X, uv, K, None, flags=cv2.SOLVEPNP_EPNP)
        inl = None
    else:
        ok, r, t, inl = cv2.solvePnPRansac(X, uv, K, None, iterationsCount=1000,
                                           reprojectionError=math.sqrt(-2 * math.log(1e-3)) * 0.5,
                                           confidence=0.999, flags=cv2.SOLVEPNP_ITERATIVE)
truth = np.array([0.15, -0.25, 0.1, 0.1, -0.2, 5.0])
est = np.concatenate([r.ravel(), t.ravel()])
err = float(np.max(np.abs(est - truth) / np.array([1, 1, 1, 5, 5, 5])))
wrong = -1 if inl is None else sum((k in set(inl.ravel())) != (k % 10 >= 3) for k in range(len(X)))
print("CHECK", ok, err, wrong)
"""


def inclusive(case, n, tmp, fn):
    script = os.path.join(tmp, "child.py")
    with open(script, "w") as fh:
        fh.write(CHILD)
    out = os.path.join(tmp, "cg.%s.%d" % (case, n))
    r = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out, "/usr/bin/python3", script,
                        case, str(n), os.path.join(HERE, "data", "pnp_100.csv")], check=True, capture_output=True,
                       text=True)
    check = [l for l in r.stdout.splitlines() if l.startswith("CHECK")][-1].split()
    ann = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", out], check=True,
                         capture_output=True, text=True).stdout
    for line in ann.splitlines():
        if fn in line:
            return int(re.match(r"\s*([\d,]+)", line).group(1).replace(",", "")), check
    sys.exit("peer-pnp: %s not found in the profile" % fn)


ver = subprocess.run(["/usr/bin/python3", "-c", "import cv2; print(cv2.__version__)"], capture_output=True,
                     text=True).stdout.strip()
bad = 0
with tempfile.TemporaryDirectory() as tmp:
    for case, fn, what in (("epnp", "cv::solvePnP(", "cv::solvePnP (SOLVEPNP_EPNP), pnp_100"),
                           ("ransac", "cv::solvePnPRansac(", "cv::solvePnPRansac, pnp_100 with 30 % moved")):
        (a, _), (b, check) = inclusive(case, 1, tmp, fn), inclusive(case, 11, tmp, fn)
        ok, err, wrong = check[1] == "True", float(check[2]), int(check[3])
        good = ok and err < 1e-2  # (OpenCV may classify a point near its bound differently)
        bad |= not good
        print("peer %s (OpenCV %s): %d instructions per call; |pose - truth| %.1e%s%s"
              % (what, ver, (b - a) // 10, err, "" if wrong < 0 else ", %d misclassified" % wrong,
                 "" if good else "  (WRONG ANSWER)"))
sys.exit(1 if bad else 0)
