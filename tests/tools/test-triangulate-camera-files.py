#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""ccal-triangulate and camera files (OpenCV as the peer and the imager).

  1. --out writes the jointly estimated cameras of data/kaneko2002/synthetic.tri
     as camera files; the same input with 'calibrate no' and every camera
     given by --camera NAME=FILE triangulates every track frame to the same
     points (the 17-digit files carry the cameras exactly).
  2. Those cameras given a radtan lens (through cv2.FileStorage), the track
     points imaged by cv2.projectPoints through the lens, and triangulated by
     ccal-triangulate --camera: the points come back to 1e-9 (double; float:
     1e-4 of the scene); with the lens-free files the same pixels miss by far
     more (the lens matters in this scene).
  3. Input errors: --camera with an unknown name, a file without a pose,
     --camera together with the joint estimate: exit 2 with a message.
Usage: test-triangulate-camera-files.py CCAL_TRIANGULATE DATA_DIR"""
import json, math, os, random, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import peer
from tooltest import ToolTest
cv2, np = peer.require("cv2", "numpy")

data = sys.argv[2]
T = ToolTest(sys.argv[1], "ccal-tricam-", timeout=300)
tmp, flt, check, run = T.tmp, T.flt, T.check, T.run


def track_points(j):
    return {(t["name"], p["frame"]): p["xyz"] for t in j["tracks"] for p in t["points"] if p["status"] == "ok"}


src = os.path.join(data, "kaneko2002", "synthetic.tri")
prefix = os.path.join(tmp, "cam")
r = run("--json", "--out", prefix, src)
check(r.returncode == 0, "joint estimate with --out: rc %d %s" % (r.returncode, r.stderr))
joint = track_points(json.loads(r.stdout))
names = [c["name"] for c in json.loads(r.stdout)["cameras"]]
check(len(joint) > 50 and names == ["A", "B"], "tracks %d, cameras %r" % (len(joint), names))

# 1. the same tracks through the written files
text = open(src).read().replace("sigma_px 0.288675", "sigma_px 0.288675\ncalibrate no")
given = os.path.join(tmp, "given.tri")
with open(given, "w") as f:
    f.write(text)
cams = ["--camera", "A=%s-A.yaml" % prefix, "--camera", "B=%s-B.yaml" % prefix]
r = run("--json", *cams, given)
check(r.returncode == 0, "calibrate no with --camera: rc %d %s" % (r.returncode, r.stderr))
if r.returncode == 0:
    back = track_points(json.loads(r.stdout))
    worst = max(max(abs(a - b) for a, b in zip(back[k], joint[k])) for k in joint) if back.keys() == joint.keys() else 1
    print("tracks through the written camera files: worst difference %.3g m" % worst)
    check(worst <= (1e-9 if not flt else 1e-4), "tracks through the files differ by %.3g" % worst)

# 2. a lens on both cameras, the pixels made by OpenCV
dist = {"A": np.array([-0.12, 0.03, 4e-4, -3e-4, 0.0]), "B": np.array([-0.08, 0.01, -2e-4, 5e-4, 0.0])}
rng = np.random.default_rng(3)
pts = np.array([[rng.uniform(0.2, 1.2), rng.uniform(0.5, 1.5), rng.uniform(0.5, 1.5)] for _ in range(40)])
lines = ["ccal-triangulate 1", "board_centre 255.5", "sigma_px 0.1", "calibrate no",
         "camera A 0 0 0 0 0 0 700", "camera B 0 0 0 0 0 0 700"]
for name in "AB":
    fs = cv2.FileStorage("%s-%s.yaml" % (prefix, name), cv2.FILE_STORAGE_READ)
    K, rv, tv = fs.getNode("camera_matrix").mat(), fs.getNode("rvec").mat(), fs.getNode("tvec").mat()
    fs.release()
    for lensed in (True, False):
        out = os.path.join(tmp, "%s-%s.yaml" % ("lens" if lensed else "nolens", name))
        fs = cv2.FileStorage(out, cv2.FILE_STORAGE_WRITE)
        fs.write("image_width", 512)
        fs.write("image_height", 512)
        fs.write("camera_matrix", K)
        fs.write("distortion_coefficients", dist[name] if lensed else np.zeros(5))
        fs.write("rvec", rv)
        fs.write("tvec", tv)
        fs.release()
    uv, _ = cv2.projectPoints(pts, rv, tv, K, dist[name])
    for i, q in enumerate(uv.reshape(-1, 2)):
        lines.append("track T %s %d %.17g %.17g" % (name, i, q[0], q[1]))
lines.append("end")
lens_tri = os.path.join(tmp, "lens.tri")
with open(lens_tri, "w") as f:
    f.write("\n".join(lines) + "\n")
errs = {}
for kind in ("lens", "nolens"):
    r = run("--json", "--camera", "A=%s/%s-A.yaml" % (tmp, kind), "--camera", "B=%s/%s-B.yaml" % (tmp, kind),
            lens_tri)
    check(r.returncode == 0, "%s: rc %d %s" % (kind, r.returncode, r.stderr))
    if r.returncode == 0:
        got = track_points(json.loads(r.stdout))
        check(len(got) == 40, "%s: %d of 40 points" % (kind, len(got)))
        errs[kind] = max(max(abs(a - b) for a, b in zip(got[("T", i)], pts[i])) for i in range(40) if ("T", i) in got)
        # a camera with a lens has no 7 parameters: its lens centre -R^T t, the angles and B null;
        # without the lens the file's camera is the paper's, whose 7 parameters come back
        for c in json.loads(r.stdout)["cameras"]:
            fs = cv2.FileStorage(os.path.join(tmp, "%s-%s.yaml" % (kind, c["name"])), cv2.FILE_STORAGE_READ)
            Rm = cv2.Rodrigues(fs.getNode("rvec").mat())[0]
            centre = -Rm.T @ fs.getNode("tvec").mat().ravel()
            fs.release()
            e = max(abs(a - b) for a, b in zip(c["O"], centre))
            check(e <= (1e-12 if not flt else 1e-4) * (1 + np.linalg.norm(centre)),
                  "%s camera %s: O is the lens centre (off by %.3g)" % (kind, c["name"], e))
            check((c["theta"] is None and c["B"] is None) if kind == "lens" else c["B"] > 0,
                  "%s camera %s: angles and B %r %r" % (kind, c["name"], c["theta"], c["B"]))
print("40 points through lensed cameras: worst error %.3g m with the lens, %.3g m without"
      % (errs.get("lens", -1), errs.get("nolens", -1)))
check(errs.get("lens", 1) <= (1e-9 if not flt else 1e-4), "with the lens: %.3g" % errs.get("lens", 1))
check(errs.get("nolens", 0) > 1e-3, "without the lens the points must miss (%.3g)" % errs.get("nolens", 0))

# 3. input errors
r = run("--camera", "C=%s-A.yaml" % prefix, given)
check(r.returncode == 2 and "no camera 'C'" in r.stderr, "unknown name: rc %d %r" % (r.returncode, r.stderr))
r = run("--camera", "A=%s-A.yaml" % prefix, src)
check(r.returncode == 2 and "calibrate no" in r.stderr, "with the joint estimate: rc %d %r" % (r.returncode, r.stderr))
nopose = os.path.join(tmp, "nopose.yaml")
fs = cv2.FileStorage(nopose, cv2.FILE_STORAGE_WRITE)
fs.write("image_width", 512)
fs.write("image_height", 512)
fs.write("camera_matrix", np.array([[700.0, 0, 255.5], [0, 700, 255.5], [0, 0, 1]]))
fs.write("distortion_coefficients", np.zeros(5))
fs.release()
r = run("--camera", "A=" + nopose, given)
check(r.returncode == 2 and "no pose" in r.stderr, "a file without a pose: rc %d %r" % (r.returncode, r.stderr))
r = run("--camera", "A", given)
check(r.returncode == 2 and "NAME=CAM.yaml" in r.stderr, "no '=': rc %d %r" % (r.returncode, r.stderr))

T.finish()
