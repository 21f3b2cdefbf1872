#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""ccal-corner --image PHOTO --marks MARKS.csv on room corners and box
corners rendered with a known camera (corner_render:
tests/unit/corner_scene.h's ray caster: shaded, textured faces, six dark
marks, box blur, noise, vignetting, optionally a barrel lens), against
their truth and against OpenCV.

  - The photo: the vertex within 0.5 px of the origin's projection (1 px
    through a lens, whose curved edges are fitted straight); each edge's
    direction within 0.5 deg of the axis's image direction at the vertex
    (1.5 deg through a lens); every mark found
    and matched to its id, within 0.5 px of its centre's projection; the
    matching's cost below its runners-up (the edges given to the axes
    another way, other marks, another junction: a box shows several).
  - The camera, OpenCV's convention: fx within 1 % of the truth (2 % for a
    box), cx, cy the image centre (or the camera file's), the lens centre
    within 1 % of its distance from the vertex (2 % for a box), the rotation within 0.5 deg; and the pose
    against cv2.solvePnP on the same six marks with the same intrinsics:
    within 0.1 deg and 0.2 % of the distance. With --camera (the true
    intrinsics and lens), the same through the lens.
  - --out writes that camera; the text report names the photo and the camera.
  - Statuses: a frame without a corner (exit 1), a marks file of one mark,
    --image without --marks, --image with an observation file (exit 2).
Usage: test-ccal-corner-photo.py CCAL_CORNER CORNER_RENDER"""
import json, math, os, subprocess, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import peer
cv2, np = peer.require("cv2", "numpy")
from tooltest import ToolTest

T = ToolTest(sys.argv[1], "ccal-corner-photo-", timeout=300)
check = T.check
RENDER = sys.argv[2]


def render(name, w, h, f, eye, roll, blur, noise, vignette, k1, seed, box=False):
    img, marks = T.path(name + ".pgm"), T.path(name + ".csv")
    p = subprocess.run(T.wrapper + [RENDER, img, marks, str(w), str(h), str(f), *map(str, eye), str(roll),
                                    str(blur), str(noise), str(vignette), str(k1), str(seed)] +
                       (["box"] if box else []),
                       capture_output=True, text=True, timeout=300)
    if p.returncode != 0:
        check(False, "%s: corner_render exit %d %s" % (name, p.returncode, p.stderr))
        return None
    return img, marks, json.loads(p.stdout)


def write_camera(path, truth, k1, w, h):
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_WRITE)
    fs.write("image_width", w)
    fs.write("image_height", h)
    fs.write("camera_matrix", np.array([[truth["fx"], 0, truth["cx"]], [0, truth["fy"], truth["cy"]], [0, 0, 1]]))
    fs.write("distortion_coefficients", np.array([[k1, 0, 0, 0, 0]], float))
    fs.release()


def angle_deg(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return math.degrees(math.acos(max(-1.0, min(1.0, float(a @ b) / (np.linalg.norm(a) * np.linalg.norm(b))))))


def rot_angle_deg(r1, r2):
    R1, R2 = cv2.Rodrigues(np.array(r1, float))[0], cv2.Rodrigues(np.array(r2, float))[0]
    return math.degrees(math.acos(max(-1.0, min(1.0, (np.trace(R1.T @ R2) - 1) / 2))))


# name, w, h, f, eye (mm), roll (deg), blur, noise, vignette, k1; the
# boxes are corner_render's 800 mm box seen from outside (its marks span
# less depth: 0.1 px on a mark moves f 1 %, so f and the lens centre
# within 2 %)
SCENES = [
    ("level", 640, 480, 560, (2600, 2200, 1600), 0, 1, 2, 0.3, 0),
    ("rolled", 640, 480, 600, (3000, 1500, 1200), 10, 2, 3, 0.3, 0),
    ("high", 640, 480, 520, (1800, 2600, 2000), -15, 0, 2, 0.2, 0),
    ("small", 320, 240, 280, (2600, 2000, 1500), 5, 1, 2, 0.3, 0),
    ("lens", 640, 480, 560, (2600, 2200, 1600), 0, 1, 2, 0.3, -0.2),
    ("box", 640, 480, 560, (-1800, -1400, 1300), 0, 1, 2, 0.3, 0),
    ("box-rolled", 640, 480, 600, (-2000, -1200, 1500), 8, 2, 3, 0.3, 0),
]
for seed, (name, w, h, f, eye, roll, blur, noise, vig, k1) in enumerate(SCENES, 1):
    box = name.startswith("box")
    tol = 0.02 if box else 0.01
    got = render(name, w, h, f, eye, roll, blur, noise, vig, k1, seed, box)
    if got is None:
        continue
    img, marks, truth = got
    args = ["--image", img, "--marks", marks, "--json"]
    cam = None
    if k1 != 0:
        cam = T.path(name + "-camera.yaml")
        write_camera(cam, truth, k1, w, h)
        args += ["--camera", cam]
    p = T.run(*args)
    j = json.loads(p.stdout) if p.returncode == 0 else None
    check(j is not None, "%s: exit %d %s" % (name, p.returncode, p.stderr[-300:]))
    if j is None:
        continue
    dv = math.hypot(j["vertex_px"][0] - truth["vertex"][0], j["vertex_px"][1] - truth["vertex"][1])
    de = max(angle_deg(j["edges_px"][a], truth["edges"][a]) for a in "xyz")
    # through a lens the edges curve and are fitted as straight lines: the
    # vertex moves (0.89 px with k1 -0.2), the camera does not (its marks)
    check(dv <= (1.0 if k1 else 0.5) and de <= (1.5 if k1 else 0.5),
          "%s: vertex %.3f px, edges %.3f deg off" % (name, dv, de))
    ids = [m["id"] for m in j["marks"]]
    dm = max([math.hypot(m["u"] - truth["marks"][m["id"] - 10][0], m["v"] - truth["marks"][m["id"] - 10][1])
              for m in j["marks"]] or [9])
    check(sorted(ids) == list(range(10, 16)) and dm <= 0.5, "%s: marks %s, worst %.3f px" % (name, ids, dm))
    a = j["assignment"]
    check(a["cost_px"] < min(a["axes_runner_up_px"], a["marks_runner_up_px"], a["junction_runner_up_px"]),
          "%s: the matching's cost %.3f below its runners-up %.3f, %.3f, %.3f" %
          (name, a["cost_px"], a["axes_runner_up_px"], a["marks_runner_up_px"], a["junction_runner_up_px"]))
    c = j["camera"]
    check(c is not None, "%s: a camera" % name)
    if c is None:
        continue
    eye_v = np.array(eye, float)
    dC = float(np.linalg.norm(np.array(j["lens_centre_mm"]) - eye_v))
    dR = rot_angle_deg(c["rvec"], truth["rvec"])
    check(abs(c["fx"] / truth["fx"] - 1) <= tol and abs(c["fy"] - c["fx"]) <= 1e-9 * c["fx"] and
          abs(c["cx"] - truth["cx"]) < 1e-9 and abs(c["cy"] - truth["cy"]) < 1e-9,
          "%s: fx %.2f (truth %.2f), cx %.2f cy %.2f" % (name, c["fx"], truth["fx"], c["cx"], c["cy"]))
    check(dC <= tol * np.linalg.norm(eye_v) and dR <= 0.5,
          "%s: lens centre %.1f mm off (%.2f %%), rotation %.3f deg off" %
          (name, dC, 100 * dC / np.linalg.norm(eye_v), dR))
    # the peer: cv2.solvePnP on the matched marks with our intrinsics
    X = np.loadtxt(marks, delimiter=",", skiprows=1)
    byid = {int(r[0]): r[1:4] for r in X}
    obj = np.array([byid[m["id"]] for m in j["marks"]], float)
    pix = np.array([[m["u"], m["v"]] for m in j["marks"]], float)
    K = np.array([[c["fx"], 0, c["cx"]], [0, c["fy"], c["cy"]], [0, 0, 1]])
    dist = np.array([k1, 0, 0, 0, 0], float)
    ok, rv, tv = cv2.solvePnP(obj, pix, K, dist, np.array(c["rvec"]).reshape(3, 1),
                              np.array(c["tvec"]).reshape(3, 1), useExtrinsicGuess=True,
                              flags=cv2.SOLVEPNP_ITERATIVE)
    pr = rot_angle_deg(rv.ravel(), c["rvec"])
    pt = float(np.linalg.norm(tv.ravel() - np.array(c["tvec"]))) / float(np.linalg.norm(tv))
    check(ok and pr <= 0.1 and pt <= 0.002, "%s: against cv2.solvePnP: %.4f deg, %.4f %%" % (name, pr, 100 * pt))
    print("%s (%dx%d%s): vertex %.3f px (junction %d of %d), edges %.3f deg, marks %.3f px; fx %.2f (truth %.0f), "
          "lens centre %.1f mm (%.2f %%), rotation %.3f deg; solvePnP %.4f deg %.4f %%; cost %.2f, runners-up "
          "%.2f / %.2f / %.2f px" %
          (name, w, h, ", lens" if k1 else "", dv, a["junction"] + 1, a["junctions"], de, dm, c["fx"], truth["fx"],
           dC, 100 * dC / np.linalg.norm(eye_v), dR, pr, 100 * pt, a["cost_px"], a["axes_runner_up_px"],
           a["marks_runner_up_px"], a["junction_runner_up_px"]))

# --out and the text report
got = render("out", 640, 480, 560, (2600, 2200, 1600), 0, 1, 2, 0.3, 0, 9)
if got is not None:
    img, marks, truth = got
    out = T.path("out-camera.yaml")
    p = T.run("--image", img, "--marks", marks, "--out", out)
    check(p.returncode == 0 and "camera (OpenCV): fx" in p.stdout and "edge Z: direction" in p.stdout,
          "text report: exit %d %s" % (p.returncode, p.stderr[-200:]))
    if p.returncode == 0:
        fs = cv2.FileStorage(out, cv2.FILE_STORAGE_READ)
        K = fs.getNode("camera_matrix").mat()
        check(K is not None and abs(K[0, 2] - 319.5) < 1e-9 and abs(K[0, 0] / 560 - 1) < 0.01,
              "--out: the camera in the photo's pixels (K %s)" % (K,))
    # statuses
    blank = T.path("blank.pgm")
    with open(blank, "wb") as fh:
        fh.write(b"P5 640 480 255\n" + bytes([150]) * (640 * 480))
    one = T.path("one.csv")
    with open(one, "w") as fh:
        fh.write("id,X,Y,Z\n1,0,0,500\n")
    for args, code, what in ((["--image", blank, "--marks", marks], 1, "no corner found"),
                             (["--image", img, "--marks", one], 2, "1 marks; need 3"),
                             (["--image", img], 2, "--image and --marks go together"),
                             (["--image", img, "--marks", marks, marks], 2, "not both")):
        p = T.run(*args)
        check(p.returncode == code and what in p.stderr, "%s: exit %d with '%s' (exit %d: %s)" %
              (" ".join(os.path.basename(x) for x in args), code, what, p.returncode, p.stderr[:160]))
T.finish()
