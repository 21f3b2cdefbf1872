#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes the serial demo (README.md here): three 240x180 grey frames of
twelve bright marks on two planes, seen by a 300 px camera moving by a few
millimetres per frame, the scene file for ccal-serial (the marks and a
starting camera 0.6 degrees and 2 cm off the first pose), camera.yaml (the
same camera as a camera file) and truth.csv (the poses the frames were
rendered with). Deterministic (fixed seed).
Usage: python3 data/serial-demo/gen.py"""
import os, random, sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "tests", "common"))
import discs
import pinhole

W, H, F, CU, CV = 240, 180, 300.0, 120.0, 90.0
marks = [(-0.3 + 0.2 * (k % 4), -0.2 + 0.2 * ((k // 4) % 3), 0.25 if k % 2 else 0.0) for k in range(12)]


def truth(i):
    return [0.05 + 0.002 * i, -0.10 + 0.003 * i, 0.02], [0.05 + 0.004 * i, -0.03, 1.5 - 0.005 * i]


def project(r, t, X):
    return pinhole.project(CU, CV, F, r, t, X)


rng = random.Random(11)
with open(os.path.join(here, "truth.csv"), "w") as tf:
    tf.write("seq,r0,r1,r2,t0,t1,t2\n")
    for i in range(3):
        r, t = truth(i)
        tf.write("%d,%s\n" % (i, ",".join("%.6f" % v for v in r + t)))
        with open(os.path.join(here, "frame%02d.pgm" % i), "wb") as f:
            f.write(b"P5\n# data/serial-demo/gen.py\n%d %d\n255\n" % (W, H) +
                    discs.render(W, H, [project(r, t, X) for X in marks], radius=3.0, bg=30.0, amp=190.0,
                                 sigma=2.0, rng=rng))
r0, t0 = truth(0)
with open(os.path.join(here, "scene.txt"), "w") as f:
    f.write("# ccal-serial scene (docs in ccal-serial --help): the camera cu cv f p and a starting pose\n"
            "# (rvec, tvec; 0.6 degrees and 2 cm off the first frame's), then the marks (m)\n")
    f.write("camera %g %g %g 1 %.6f %.6f %.6f %.6f %.6f %.6f\n"
            % (CU, CV, F, r0[0], r0[1] + 0.01, r0[2], t0[0] + 0.02, t0[1], t0[2]))
    for k, X in enumerate(marks):
        f.write("mark %d %g %g %g\n" % (k, X[0], X[1], X[2]))
# the camera as a calibration would hand it on (an OpenCV camera file, no lens)
with open(os.path.join(here, "camera.yaml"), "w") as f:
    f.write("%%YAML:1.0\n---\nimage_width: %d\nimage_height: %d\ncamera_matrix: !!opencv-matrix\n"
            "   rows: 3\n   cols: 3\n   dt: d\n   data: [ %g, 0., %g, 0., %g, %g, 0., 0., 1. ]\n"
            "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
            "   data: [ 0., 0., 0., 0., 0. ]\n" % (W, H, F, CU, F, CV))
