#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""ccal-serial when the prediction fails: wire frames (docs/wire.md, encoded
here by an independent COBS and CRC-16/CCITT-FALSE) of the serial demo's
twelve marks, 0.2 px noise, through the scene's camera:

  frame 0  unlabelled, at the scene's starting pose: tracked as before
           (no restart, no outlier, chi2 test passed);
  frame 1  the camera has jumped 0.25 rad and 0.2 m, every mark labelled,
           marks 3 and 7 given each other's ids: the prediction is useless,
           RANSAC restarts from the labels, flags exactly marks 3 and 7, and
           the pose is within 4 sigma (its own reported sigma) of the truth;
  frame 2  unlabelled again near frame 1's pose: tracked from the restart;
  frame 3  unlabelled, one detection moved by 3 px (inside the 4 px gate): the
           fit test fails, RANSAC flags it, the pose stays within 4 sigma;
  frame 4  three labelled marks only: no pose ('not converged' or
           degenerate), and the estimate is not carried over.
Usage: test-serial-restart.py CCAL_SERIAL DATA_DIR"""
import json, math, os, random, struct, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import pinhole
from tooltest import ToolTest

tool, data = sys.argv[1:3]
T = ToolTest(tool, "ccal-serial-restart-")
rng = random.Random(7)
scene = os.path.join(data, "serial-demo", "scene.txt")
marks, cam = {}, None
for ln in open(scene):
    f = ln.split()
    if not f or f[0].startswith("#"):
        continue
    if f[0] == "camera":
        cam = [float(v) for v in f[1:]]
    elif f[0] == "mark":
        marks[int(f[1])] = [float(v) for v in f[2:5]]
CU, CV, F, P = cam[:4]


def project(r, t, X):
    u, v = pinhole.project(CU, CV, F, r, t, X)
    return u, CV + (v - CV) * P


def crc16(b):
    c = 0xFFFF
    for x in b:
        c ^= x << 8
        for _ in range(8):
            c = ((c << 1) ^ 0x1021) & 0xFFFF if c & 0x8000 else (c << 1) & 0xFFFF
    return c


def cobs(raw):
    out, block = bytearray(), bytearray()
    for x in raw:
        if x == 0:
            out += bytes([len(block) + 1]) + block
            block = bytearray()
        else:
            block.append(x)
            if len(block) == 254:
                out += bytes([255]) + block
                block = bytearray()
    out += bytes([len(block) + 1]) + block
    return bytes(out)


def frame(seq, recs):
    raw = struct.pack("<BBHIB", 1, 1, seq, 1000 * seq, len(recs))
    for mid, u, v in recs:
        raw += struct.pack("<Hiib", mid, int(round(u * 1024)), int(round(v * 1024)), 100)
    raw += struct.pack(">H", crc16(raw))
    return b"\x00" + cobs(raw) + b"\x00"


def obs(r, t, ids, labelled, noise=0.2):
    recs = []
    for k in ids:
        u, v = project(r, t, marks[k])
        recs.append([k if labelled else 0xFFFF, u + rng.gauss(0, noise), v + rng.gauss(0, noise)])
    return recs


r0, t0 = cam[4:7], cam[7:10]
r1 = [r0[0] + 0.15, r0[1] - 0.2, r0[2] + 0.05]
t1 = [t0[0] + 0.2, t0[1] - 0.1, t0[2] + 0.1]
r2 = [r1[0] + 0.002, r1[1], r1[2]]
ids = sorted(marks)
f1 = obs(r1, t1, ids, True)
f1[3][0], f1[7][0] = 7, 3  # two labels swapped
f3 = obs(r2, t1, ids, False)
f3[5][1] += 3.0
stream = (frame(0, obs(r0, t0, ids, False)) + frame(1, f1) + frame(2, obs(r2, t1, ids, False)) +
          frame(3, f3) + frame(4, obs(r2, t1, ids[:3], True)))
wire = T.path("restart.wire")
open(wire, "wb").write(stream)
res = T.run("--scene", scene, "--sigma-px", "0.2", "--gate", "4", "--min-marks", "6", "--json", wire)
T.check(res.returncode == 0, "exit 0 (%d: %s)" % (res.returncode, res.stderr.strip()))
poses = [json.loads(l) for l in res.stdout.split("\n") if l.strip()]
T.check(len(poses) == 5, "five frames (%d)" % len(poses))


def within(p, r, t, k=4.0):
    z = [abs(p["r"][i] - r[i]) / p["sigma_r"][i] for i in range(3)] + \
        [abs(p["t"][i] - t[i]) / p["sigma_t"][i] for i in range(3)]
    return max(z) < k, max(z)


if len(poses) == 5:
    p = poses[0]
    T.check(p["status"] == "ok" and not p["restart"] and p["outliers"] == 0 and p["chi2_p"] >= 0.01,
            "frame 0 tracked: %s" % p)
    p = poses[1]
    ok, z = within(p, r1, t1)
    T.check(p["status"] == "ok" and p["restart"] and p["outliers"] == 2, "frame 1 restarted, 2 outliers: %s" % p)
    T.check(ok, "frame 1 within 4 sigma of the truth (%.2f)" % z)
    p = poses[2]
    ok, z = within(p, r2, t1)
    T.check(p["status"] == "ok" and not p["restart"] and p["matched"] == 12, "frame 2 tracked: %s" % p)
    T.check(ok, "frame 2 within 4 sigma of the truth (%.2f)" % z)
    p = poses[3]
    ok, z = within(p, r2, t1)
    T.check(p["status"] == "ok" and p["restart"] and p["outliers"] == 1, "frame 3: the moved mark flagged: %s" % p)
    T.check(ok, "frame 3 within 4 sigma of the truth (%.2f)" % z)
    p = poses[4]
    T.check(p["status"] != "ok" and p["r"] == poses[3]["r"], "frame 4: no pose, the estimate kept: %s" % p)
T.finish()
