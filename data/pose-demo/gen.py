#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes the pose demo (README.md here): camera.yaml, a 640x480 camera
with OpenCV radial-tangential distortion; points.csv, 24 marks on three
faces of a box corner (mm) with their pixels at a known pose, Gaussian
noise of 0.5 px, and five mismatches (ids 3 and 17 swapped, ids 8, 12, 21
moved by 15-40 px); truth.txt, the pose and the mismatched ids.
Deterministic (fixed seed). Usage: python3 data/pose-demo/gen.py"""
import math, os, random, sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "tests", "common"))
import pinhole

W, H, FX, FY, CX, CY = 640, 480, 610.0, 612.0, 322.5, 238.0
DIST = [-0.21, 0.065, 0.0008, -0.0004, 0.0]
RVEC, TVEC = [0.35, -0.52, 0.12], [-40.0, 25.0, 900.0]
SIGMA = 0.5


def project(X):
    return pinhole.project_radtan(FX, FY, CX, CY, DIST, RVEC, TVEC, X)


rng = random.Random(2026)
pts = []
for k in range(24):
    face, i, j = k // 8, (k % 8) % 4, (k % 8) // 4
    s, q = 60.0 + 80.0 * i, 80.0 + 120.0 * j
    X = [(s, 0.0, q), (0.0, s, q), (s, q, 0.0)][face]
    pts.append([k + 1, X, list(project(X))])
for p in pts:
    p[2] = [p[2][0] + rng.gauss(0, SIGMA), p[2][1] + rng.gauss(0, SIGMA)]
# mismatches: a swapped pair and three displaced marks
a, b = pts[2], pts[16]
a[2], b[2] = b[2], a[2]
for k in (8, 12, 21):
    ang, m = rng.uniform(0, 2 * math.pi), rng.uniform(15, 40)
    pts[k - 1][2] = [pts[k - 1][2][0] + m * math.cos(ang), pts[k - 1][2][1] + m * math.sin(ang)]
with open(os.path.join(here, "points.csv"), "w") as f:
    f.write("# written by gen.py: 24 marks (mm) on a box corner, pixels with 0.5 px noise;\n"
            "# ids 3 and 17 swapped, 8, 12 and 21 moved by 15-40 px\n")
    f.write("id,X,Y,Z,u,v\n")
    for k, X, uv in pts:
        f.write("%d,%.1f,%.1f,%.1f,%.3f,%.3f\n" % (k, X[0], X[1], X[2], uv[0], uv[1]))
with open(os.path.join(here, "camera.yaml"), "w") as f:
    f.write("%%YAML:1.0\n---\nimage_width: %d\nimage_height: %d\n" % (W, H))
    f.write("camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n")
    f.write("   data: [ %.17g, 0., %.17g, 0., %.17g, %.17g, 0., 0., 1. ]\n" % (FX, CX, FY, CY))
    f.write("distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n")
    f.write("   data: [ %s ]\n" % ", ".join("%.17g" % d for d in DIST))
    f.write("distortion_model: plumb_bob\n")
with open(os.path.join(here, "truth.txt"), "w") as f:
    f.write("# the pose points.csv was made with (x_cam = R(rvec) X + tvec, mm)\n")
    f.write("rvec %s\ntvec %s\nsigma_px %g\nmismatched 3 8 12 17 21\n" %
            (" ".join("%.17g" % v for v in RVEC), " ".join("%.17g" % v for v in TVEC), SIGMA))
