#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The peer's side of the refinement benchmarks: instructions per call of
cv::solvePnPRefineLM on pnp_6, pnp_22 and pnp_100 (the noisy pixels, K
known, from the true pose perturbed as ccal-bench perturbs it) and of
cv::calibrateCamera on calib_twoplane_1view (the file's flags 233: the
intrinsic guess fx = fy = 760, cx = 330, cy = 232, no lens), counted by
callgrind as the inclusive cost of the OpenCV function itself, with 1 and
11 calls (3 for the calibration), the difference per call. Each result is
printed as a RESULT line (the parameters ccal-bench prints for the same
case) for scripts/bench.sh's same-minimum test.

Usage: python3 bench/peer-refine.py     (needs valgrind and Debian's python3-opencv)
"""
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
CHILD = r"""
import sys, re, numpy as np, cv2
case, n, path = sys.argv[1], int(sys.argv[2]), sys.argv[3]
lines = open(path).read().splitlines()
rows = [l for l in lines if not l.startswith("#")][1:]
K = np.array([[800.0, 0, 320], [0, 800, 240], [0, 0, 1]])
if case == "calib":
    d = np.array([[float(v) for v in l.split(",")] for l in rows])
    obj, img = [d[:, 1:4].astype(np.float32)], [d[:, 4:6].astype(np.float32).reshape(-1, 1, 2)]
    Kg = np.array([[760.0, 0, 330], [0, 760, 232], [0, 0, 1]])
    for _ in range(n):
        rms, Ke, dist, rv, tv = cv2.calibrateCamera(obj, img, (640, 480), Kg.copy(), np.zeros(5), flags=233)
    r, t = rv[0].ravel(), tv[0].ravel()
    print("RESULT calib %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g" % (
        Ke[0, 0], Ke[1, 1] / Ke[0, 0], Ke[0, 2], Ke[1, 2], r[0], r[1], r[2], t[0], t[1], t[2]))
else:
    d = np.array([[float(v) for v in l.split(",")] for l in rows])
    X, uv = d[:, 0:3].copy(), d[:, 5:7].copy()
    c = [l for l in lines if "rvec=" in l][0]
    r0 = np.array([float(v) for v in re.search(r"rvec=([^ ]+)", c).group(1).split(",")]) + [0.02, -0.015, 0.01]
    t0 = np.array([float(v) for v in re.search(r"tvec=([^ ]+)", c).group(1).split(",")]) + [0.05, -0.05, 0.2]
    for _ in range(n):
        r, t = cv2.solvePnPRefineLM(X, uv, K, None, r0.copy().reshape(3, 1), t0.copy().reshape(3, 1),
                                    (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_COUNT, 200, 1e-14))
    r, t = r.ravel(), t.ravel()
    print("RESULT %s 800 1 320 240 %.10g %.10g %.10g %.10g %.10g %.10g" % (case, r[0], r[1], r[2], t[0], t[1], t[2]))
"""
CASES = [("pose6", "pnp_6.csv", "cv::solvePnPRefineLM(", 11), ("pose22", "pnp_22.csv", "cv::solvePnPRefineLM(", 11),
         ("pose100", "pnp_100.csv", "cv::solvePnPRefineLM(", 11),
         ("calib", "calib_twoplane_1view.csv", "cv::calibrateCamera(", 3)]


def inclusive(case, data, fn, n, tmp):
    script = os.path.join(tmp, "child.py")
    with open(script, "w") as fh:
        fh.write(CHILD)
    out = os.path.join(tmp, "cg.%s.%d" % (case, n))
    r = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out, "/usr/bin/python3", script,
                        case, str(n), os.path.join(HERE, "data", data)], check=True, capture_output=True, text=True)
    result = [l for l in r.stdout.splitlines() if l.startswith("RESULT")][-1]
    ann = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", out], check=True,
                         capture_output=True, text=True).stdout
    for line in ann.splitlines():
        if fn in line:
            return int(re.match(r"\s*([\d,]+)", line).group(1).replace(",", "")), result
    sys.exit("peer-refine: %s not found in the profile" % fn)


with tempfile.TemporaryDirectory() as tmp:
    for case, data, fn, n in CASES:
        (a, res), (b, _) = inclusive(case, data, fn, 1, tmp), inclusive(case, data, fn, n, tmp)
        print("peer %s %s: %d instructions per call" % (case, fn.rstrip("("), (b - a) // (n - 1)))
        print(res)
