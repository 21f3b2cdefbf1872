#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes the seed corpora of the parser fuzz targets (tests/fuzz/corpus/
corner, tri, csv, pgm, scene, camfile) from the bundled data and a few hand-made
edge cases. Run from the repository root: python3 tests/fuzz/gen_parser_seeds.py"""
import math, os, shutil, sys
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import cornerfile

root = os.getcwd()
out = os.path.join(root, "tests", "fuzz", "corpus")

def put(kind, name, data):
    d = os.path.join(out, kind)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())

def src(path):
    return open(os.path.join(root, path), "rb").read()

# corner: the two experiments, one without image 3, an origin_uv/radial one
for e in ("exp1", "exp2"):
    put("corner", e, src("data/fukada1991/%s.corner" % e))
rows = [l for l in cornerfile.without_image3(src("data/fukada1991/exp1.corner").decode()).splitlines()
        if not l.startswith("#")]
put("corner", "exp1-no3", "\n".join(rows) + "\n")
put("corner", "radial", "\n".join(r.replace("origin 1", "origin_uv -4.1 3.3\nmethod radial\npair 0 2")
                                    .replace("\n1 0 0 0", "\n0 0 0 0") for r in rows) + "\n")

# tri: the bundled examples
for e in ("example.tri", "synthetic.tri"):
    put("tri", e, src("data/kaneko2002/" + e))

# csv: the bundled tables and edge cases
for e in ("cameras.csv", "points.csv", "observations.csv"):
    put("csv", e, src("data/kaneko2002/" + e))
put("csv", "blanks", "# c\n\n a , b ,c\n1,2.5e3, x \n,,\n")

# pgm: first byte 0x00 = PGM, 0xF0 | (w - 1) = raw of width w
def disc(w, h, cx, cy, r):
    return bytes(20 + int(200 * max(0.0, min(1.0, r + 0.5 - math.hypot(x - cx, y - cy))))
                 for y in range(h) for x in range(w))
px = disc(16, 12, 7.3, 5.6, 3.0)
put("pgm", "plain", b"\x00P5\n16 12\n255\n" + px)
put("pgm", "comments", b"\x00P5 # a\n16 # b\n12\n255# c\n" + px)
put("pgm", "dark", b"\x00P5\n16 12\n255\n" + bytes(255 - v for v in px))
put("pgm", "raw8", b"\xf7" + disc(8, 8, 3.5, 3.5, 2.0))

# scene: a camera and a few marks
put("scene", "small", "# a scene\ncamera 240 180 600 1 0.05 -0.1 0.02 0.05 -0.03 1.5\n" +
    "".join("mark %d %g %g %g\n" % (i, 0.1 * (i % 4) - 0.15, 0.1 * (i // 4) - 0.1, 0.02 * (i % 3))
            for i in range(8)))
print("seeds written to", out)

# camfile: OpenCV and ROS camera files, each lens model, with and without a pose
def mat(key, rows, cols, data, cv):
    nums = ", ".join(repr(float(v)) for v in data)
    if cv:
        return "%s: !!opencv-matrix\n   rows: %d\n   cols: %d\n   dt: d\n   data: [ %s ]\n" % (key, rows, cols, nums)
    return "%s:\n  rows: %d\n  cols: %d\n  data: [%s]\n" % (key, rows, cols, nums)
K = [500, 0, 320, 0, 510, 240, 0, 0, 1]
for cv in (1, 0):
    for model, d in (("plumb_bob", [-0.25, 0.08, 0.001, -0.0005, 0.01]),
                     ("rational_polynomial", [-0.2, 0.05, 0.001, 0.001, 0.0, 0.1, 0.01, 0.001]),
                     ("equidistant", [0.05, -0.01, 0.002, -0.0005]), ("none", [])):
        text = ("%YAML:1.0\n---\n" if cv else "camera_name: cam\n") + "image_width: 640\nimage_height: 480\n"
        text += mat("camera_matrix", 3, 3, K, cv) + "distortion_model: %s\n" % model
        if d:
            text += mat("distortion_coefficients", 1, len(d), d, cv)
        if model != "none":
            text += mat("rvec", 3, 1, [0.1, -0.2, 0.05], cv) + mat("tvec", 3, 1, [0.1, 0.2, 3.0], cv)
        put("camfile", "%s-%s" % ("opencv" if cv else "ros", model), text)

