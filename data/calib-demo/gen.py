#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes the calibration demo (README.md here): corners.csv, the inner
corners of a 9 x 6 chessboard of 25 mm squares in twelve views by a
640x480 camera with OpenCV radial-tangential distortion, Gaussian noise of
0.25 px, and one view (v07) whose rows 2 and 3 are swapped (a detector
that ordered the corners wrongly); truth.txt, the camera and the poses.
Deterministic (fixed seed). Usage: python3 data/calib-demo/gen.py"""
import math, os, random, sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "tests", "common"))
import pinhole

W, H, FX, FY, CX, CY = 640, 480, 612.0, 615.5, 318.5, 243.0
DIST = [-0.22, 0.07, 0.0008, -0.0004, 0.0]
COLS, ROWS, SQ, SIGMA = 9, 6, 25.0, 0.25


def project(rv, tv, X):
    return pinhole.project_radtan(FX, FY, CX, CY, DIST, rv, tv, X)


rng = random.Random(2027)
views = []
while len(views) < 12:
    rv = [rng.uniform(0.2, 0.55) * rng.choice((-1, 1)), rng.uniform(0.2, 0.55) * rng.choice((-1, 1)),
          rng.uniform(-0.3, 0.3)]
    R = pinhole.rodrigues(rv)
    centre = [rng.uniform(-40, 40), rng.uniform(-30, 30), rng.uniform(420, 650)]
    tv = [centre[i] - (R[i][0] * 100.0 + R[i][1] * 62.5) for i in range(3)]
    px = [project(rv, tv, (SQ * (c % COLS), SQ * (c // COLS), 0.0)) for c in range(COLS * ROWS)]
    if min(min(u, v) for u, v in px) < 8 or max(u for u, _ in px) > W - 9 or max(v for _, v in px) > H - 9:
        continue
    views.append((rv, tv, [(u + rng.gauss(0, SIGMA), v + rng.gauss(0, SIGMA)) for u, v in px]))
with open(os.path.join(here, "corners.csv"), "w") as f:
    f.write("# 9 x 6 inner corners, 25 mm squares, 640 x 480 (data/calib-demo/gen.py)\n")
    f.write("view,corner,u,v\n")
    for k, (_, _, px) in enumerate(views):
        order = list(range(COLS * ROWS))
        if k == 7:  # rows 2 and 3 swapped
            order = [c + COLS if c // COLS == 2 else c - COLS if c // COLS == 3 else c for c in order]
        for c in range(COLS * ROWS):
            u, v = px[order[c]]
            f.write("v%02d,%d,%.4f,%.4f\n" % (k, c, u, v))
with open(os.path.join(here, "truth.txt"), "w") as f:
    f.write("fx %.4f fy %.4f cx %.4f cy %.4f\n" % (FX, FY, CX, CY))
    f.write("dist %s\n" % " ".join("%g" % d for d in DIST))
    f.write("noise %.2f px per coordinate; view v07 has rows 2 and 3 swapped\n" % SIGMA)
    for k, (rv, tv, _) in enumerate(views):
        f.write("v%02d rvec %s tvec %s\n" % (k, " ".join("%.6f" % a for a in rv), " ".join("%.4f" % a for a in tv)))
