#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""ccal-corner --camera: a room corner seen through a distorting lens.

Random corner scenes (the world frame at the vertex, reference points on the
three walls) are imaged by OpenCV itself: cv2.projectPoints with a radtan
lens gives the pixels of the observation file, and cv2.FileStorage writes the
camera file (intrinsics and lens). Then:
  1. with --camera, the closed forms run on the undistorted points and the
     refinement through the lens recovers the true f and pose (1e-9 relative
     in double from 17-digit pixels; float: its rounding times the problem's
     conditioning, bounded below);
  2. with the same camera but no lens in the file, the result is off by far
     more: the distortion is not negligible in these scenes (the test of 1 is
     not passing by accident);
  3. --out writes the camera with the file's lens and the estimated pose, and
     cv2.projectPoints of that file reproduces the observation pixels;
  4. a point that cannot be undistorted (far outside the valid radius) is
     refused with exit 2 naming the point.
Usage: test-ccal-corner-lens.py CCAL_CORNER"""
import json, math, os, random, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import peer
from tooltest import ToolTest
cv2, np = peer.require("cv2", "numpy")

T = ToolTest(sys.argv[1], "ccal-cornerlens-", timeout=120)
tmp, flt, check, run = T.tmp, T.flt, T.check, T.run


def write_camera(path, K, dist, w=640, h=480):
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_WRITE)
    fs.write("image_width", w)
    fs.write("image_height", h)
    fs.write("camera_matrix", K)
    fs.write("distortion_coefficients", dist)
    fs.release()


def scene(seed):
    """A camera looking at the corner from outside, the truth and the file."""
    rng = random.Random(seed)
    d = np.array([rng.uniform(0.5, 1) for _ in range(3)])
    d /= np.linalg.norm(d)
    r3 = -d
    r1 = np.array([r3[1], -r3[0], 0.0])
    r1 /= np.linalg.norm(r1)
    r2 = np.cross(r3, r1)
    roll = rng.uniform(-0.5, 0.5)
    r1, r2 = math.cos(roll) * r1 + math.sin(roll) * r2, -math.sin(roll) * r1 + math.cos(roll) * r2
    R = np.array([r1, r2, r3])
    D = rng.uniform(1500, 3000)
    T = D * d                        # the lens centre in world mm
    t = -R @ T                       # world -> camera
    fx = rng.uniform(500, 900)
    rat = rng.uniform(0.95, 1.05)    # s_y / s_x = fx / fy
    K = np.array([[fx, 0, rng.uniform(300, 340)], [0, fx / rat, rng.uniform(220, 260)], [0, 0, 1]])
    dist = np.array([rng.uniform(-0.3, -0.15), rng.uniform(0.02, 0.1), rng.uniform(-1e-3, 1e-3),
                     rng.uniform(-1e-3, 1e-3), 0.0])
    pts = [(0, 0, 0), (300, 0, 0), (0, 300, 0), (0, 0, 300)]
    for _ in range(10):
        w = rng.randrange(3)
        p = [rng.uniform(50, 600) for _ in range(3)]
        p[w] = 0.0
        pts.append(tuple(p))
    X = np.array(pts, float)
    rvec, _ = cv2.Rodrigues(R)
    uv, _ = cv2.projectPoints(X, rvec, t, K, dist)
    uv = uv.reshape(-1, 2)
    lines = ["ccal-corner 1", "rat %.17g" % rat, "psi_deg 0", "phi_deg 0", "axes 1 2 1 3 1 4", "origin 1",
             "points"]
    for i, (p, q) in enumerate(zip(X, uv)):
        lines.append("%d %.17g %.17g %.17g %.17g %.17g" % (i + 1, p[0], p[1], p[2], q[0], q[1]))
    lines.append("end")
    return "\n".join(lines) + "\n", K, dist, rvec.ravel(), t, X, uv


worst, worst_nolens = 0.0, float("inf")
for seed in range(12):
    text, K, dist, rvec, t, X, uv = scene(seed)
    obs = os.path.join(tmp, "s%d.corner" % seed)
    with open(obs, "w") as f:
        f.write(text)
    cam = os.path.join(tmp, "cam%d.yaml" % seed)
    write_camera(cam, K, dist)
    out = os.path.join(tmp, "out%d.yaml" % seed)
    r = run("--json", "--camera", cam, "--out", out, obs)
    check(r.returncode == 0, "scene %d --camera: rc %d %s" % (seed, r.returncode, r.stderr))
    if r.returncode != 0:
        continue
    j = json.loads(r.stdout)
    L = j["lens"]
    check(L is not None and L["status"] == "ok", "scene %d: lens refinement %r" % (seed, L))
    if L is None or L["status"] != "ok":
        continue
    e = max(abs(L["f"] - K[0, 0]) / K[0, 0], np.max(np.abs(np.array(L["tvec"]) - t)) / np.linalg.norm(t),
            np.max(np.abs(np.array(L["rvec"]) - rvec)))
    worst = max(worst, e)
    # the closed forms on the undistorted points are exact too (f from image 4)
    e4 = abs(j["best"]["f4"] - K[0, 0]) / K[0, 0]
    tol = 1e-9 if not flt else 2e-4  # float: 1.9e-5 seen (pixels of ~500 carry 6e-5 px each)
    check(e <= tol and e4 <= (1e-7 if not flt else 1e-3),
          "scene %d: relative error %.3g (closed form %.3g), bound %.3g" % (seed, e, e4, tol))
    # 3. the written camera reproduces the pixels through OpenCV
    fs = cv2.FileStorage(out, cv2.FILE_STORAGE_READ)
    K2, d2 = fs.getNode("camera_matrix").mat(), fs.getNode("distortion_coefficients").mat().ravel()
    rv2, tv2 = fs.getNode("rvec").mat().ravel(), fs.getNode("tvec").mat().ravel()
    fs.release()
    check(np.allclose(d2[:5], dist, rtol=0, atol=1e-12 if not flt else 1e-6),
          "scene %d: written lens %r" % (seed, d2))
    uv2, _ = cv2.projectPoints(X, rv2, tv2, K2, d2)
    de = np.max(np.abs(uv2.reshape(-1, 2) - uv))
    check(de <= (1e-6 if not flt else 0.05), "scene %d: written camera reprojects to %.3g px" % (seed, de))
    # 2. the same camera without its lens: the distortion matters here
    nolens = os.path.join(tmp, "nolens%d.yaml" % seed)
    write_camera(nolens, K, np.zeros(5))
    r = run("--json", "--camera", nolens, obs)
    if r.returncode in (0, 1) and r.stdout:
        j2 = json.loads(r.stdout)
        if j2["lens"] is not None:
            worst_nolens = min(worst_nolens, abs(j2["lens"]["f"] - K[0, 0]) / K[0, 0])
    else:
        worst_nolens = min(worst_nolens, float("inf"))
print("12 scenes through a radtan lens: worst relative error %.3g with --camera; without the lens in the file "
      "the best f is off by %.3g" % (worst, worst_nolens))
check(worst_nolens > 1e-3, "ignoring the lens costs at least 1e-3 in f (got %.3g)" % worst_nolens)

# 4. a pixel the lens cannot undistort: k1 = -0.3 alone folds at r = 1.05,
# where the distorted radius peaks at 0.70; a pixel 2 fx from the centre has
# no undistorted ray
text, K, dist, rvec, t, X, uv = scene(0)
bad = text.splitlines()
for i, line in enumerate(bad):
    if line.startswith("5 "):
        tok = line.split()
        tok[4], tok[5] = "%.17g" % (K[0, 2] + 2 * K[0, 0]), "%.17g" % K[1, 2]
        bad[i] = " ".join(tok)
path = os.path.join(tmp, "bad.corner")
with open(path, "w") as f:
    f.write("\n".join(bad) + "\n")
cam = os.path.join(tmp, "fold.yaml")
write_camera(cam, K, np.array([-0.3, 0, 0, 0, 0]))
r = run("--camera", cam, path)
check(r.returncode == 2 and "point 5" in r.stderr and "undistorted" in r.stderr,
      "a point beyond the lens: rc %d %r" % (r.returncode, r.stderr))
r = run("--camera", os.path.join(tmp, "missing.yaml"), path)
check(r.returncode == 2 and "missing.yaml" in r.stderr, "a missing camera file: rc %d %r" % (r.returncode, r.stderr))

T.finish()
