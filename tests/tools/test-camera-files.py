#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Camera files against OpenCV (python3-opencv) and a YAML parser (python3-yaml).

  1. 200 random cameras (none, radtan 5, rational 8, fisheye 4; 48 under an
     emulator, where each of the tool's runs costs a QEMU start), each with a
     pose, written by cv2.FileStorage: ccal-project --camera projects world
     points exactly as cv2.projectPoints / cv2.fisheye.projectPoints (1e-12
     relative in double, 1e-5 in float).
  2. The same cameras converted by ccal-project --out (OpenCV YAML, and ROS
     camera_info with --ros): cv2.FileStorage reads our OpenCV file back with
     the same numbers (17 digits: exact in double); yaml.safe_load reads the
     ROS file, whose P is [K | 0], R the identity; our reader reads both
     back to the same projections.
  3. The chain: ccal-corner --out writes the refined camera of the paper's
     experiment 1; cv2.projectPoints of the file's camera reproduces the
     points' measured pixels to the refinement's residuals, and ccal-project
     --camera gives the same pixels as OpenCV.
  4. Bad files: each refused with exit 2 and a FILE:LINE (or FILE:) message.
Usage: test-camera-files.py CCAL_PROJECT CCAL_CORNER DATA_DIR"""
import atexit, json, os, random, shutil, subprocess, sys, tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import peer
cv2, np, yaml = peer.require("cv2", "numpy", "yaml")

project, corner, data = sys.argv[1], sys.argv[2], sys.argv[3]
wrapper = os.environ.get("CCAL_TOOL_WRAPPER", "").split()
real = os.environ.get("CCAL_REAL", "double")
tol = 1e-12 if real == "double" else 1e-5
rng = random.Random(7)
tmp = tempfile.mkdtemp(prefix="ccal-camfile-")
atexit.register(shutil.rmtree, tmp, True)  # also on sys.exit
fails = []


def run(args, expect=0):
    p = subprocess.run(wrapper + args, capture_output=True, text=True)
    if p.returncode != expect:
        sys.exit("%s: exit %d (expected %d)\n%s%s" % (" ".join(args), p.returncode, expect, p.stdout, p.stderr))
    return p


def projected(path, pts_csv):
    out = json.loads(run([project, "--json", "--camera", path, pts_csv]).stdout)
    return np.array([[q["u"], q["v"]] for q in out["points"]])


MODELS = {0: ("none", 0), 1: ("plumb_bob", 5), 2: ("rational_polynomial", 8), 3: ("fisheye", 4)}
worst = {"opencv": 0.0, "reread": 0.0, "ros": 0.0}
NCAM = 48 if wrapper else 200
for i in range(NCAM):
    m = i % 4
    name, nk = MODELS[m]
    f = rng.uniform(300, 1500)
    K = np.array([[f, 0, rng.uniform(200, 440)], [0, f * rng.uniform(0.9, 1.1), rng.uniform(150, 330)], [0, 0, 1.0]])
    if m == 3:
        D = np.array([rng.uniform(-0.1, 0.1), rng.uniform(-0.05, 0.05), rng.uniform(-0.01, 0.01),
                      rng.uniform(-0.005, 0.005)])
    elif m:
        D = np.array([rng.uniform(-0.3, 0.1), rng.uniform(-0.05, 0.1), rng.uniform(-0.002, 0.002),
                      rng.uniform(-0.002, 0.002), rng.uniform(-0.02, 0.02)] +
                     ([rng.uniform(-0.1, 0.1), rng.uniform(-0.02, 0.02), rng.uniform(-0.005, 0.005)] if m == 2 else []))
    else:
        D = np.zeros(5)
    rvec = np.array([rng.uniform(-1, 1) for _ in range(3)])
    tvec = np.array([rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(3, 6)])
    path = os.path.join(tmp, "cv%d.yaml" % i)
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_WRITE)
    fs.write("image_width", 640)
    fs.write("image_height", 480)
    fs.write("camera_matrix", K)
    fs.write("distortion_model", name)
    fs.write("distortion_coefficients", D.reshape(1, -1))
    fs.write("rvec", rvec.reshape(3, 1))
    fs.write("tvec", tvec.reshape(3, 1))
    fs.release()
    # points in front, inside the lenses' valid radius (|x/z| < 0.5)
    R, _ = cv2.Rodrigues(rvec)
    X = []
    for _ in range(8):
        z = rng.uniform(2, 6)
        xc = np.array([rng.uniform(-0.5, 0.5) * z, rng.uniform(-0.4, 0.4) * z, z])
        X.append(R.T @ (xc - tvec))
    X = np.array(X)
    pts_csv = os.path.join(tmp, "p%d.csv" % i)
    with open(pts_csv, "w") as fp:
        fp.write("id,X,Y,Z\n")
        for k, x in enumerate(X):
            fp.write("%d,%.17g,%.17g,%.17g\n" % (k + 1, x[0], x[1], x[2]))
    if m == 3:
        ref = cv2.fisheye.projectPoints(X.reshape(1, -1, 3), rvec, tvec, K, D)[0].reshape(-1, 2)
    else:
        ref = cv2.projectPoints(X, rvec, tvec, K, D)[0].reshape(-1, 2)
    ours = projected(path, pts_csv)
    scale = 1 + abs(ref).max()
    worst["opencv"] = max(worst["opencv"], abs(ours - ref).max() / scale)
    # converted by our writer: OpenCV, then ROS
    out_cv = os.path.join(tmp, "ours%d.yaml" % i)
    out_ros = os.path.join(tmp, "ros%d.yaml" % i)
    run([project, "--camera", path, "--out", out_cv])
    run([project, "--camera", path, "--out", out_ros, "--ros"])
    fs = cv2.FileStorage(out_cv, cv2.FILE_STORAGE_READ)
    K2, D2 = fs.getNode("camera_matrix").mat(), fs.getNode("distortion_coefficients").mat().ravel()
    r2, t2 = fs.getNode("rvec").mat().ravel(), fs.getNode("tvec").mat().ravel()
    fs.release()
    if real == "double" and not (np.array_equal(K2, K) and np.array_equal(D2, D) and
                                 np.array_equal(r2, rvec) and np.array_equal(t2, tvec)):
        fails.append("camera %d: OpenCV reads back other numbers from our file" % i)
    worst["reread"] = max(worst["reread"], abs(projected(out_cv, pts_csv) - ref).max() / scale)
    ros = yaml.safe_load(open(out_ros))
    Kr = np.array(ros["camera_matrix"]["data"]).reshape(3, 3)
    Pr = np.array(ros["projection_matrix"]["data"]).reshape(3, 4)
    want_model = {0: "plumb_bob", 1: "plumb_bob", 2: "rational_polynomial", 3: "equidistant"}[m]
    if (ros["distortion_model"] != want_model or ros["image_width"] != 640 or
            not np.allclose(Pr[:, :3], Kr) or not np.allclose(Pr[:, 3], 0) or
            not np.allclose(np.array(ros["rectification_matrix"]["data"]), np.eye(3).ravel()) or
            not np.allclose(Kr, K, rtol=tol, atol=0)):
        fails.append("camera %d: the ROS file does not hold the camera" % i)
    worst["ros"] = max(worst["ros"], abs(projected(out_ros, pts_csv) - ref).max() / scale)
print("%d cameras: worst |ours - OpenCV| / (1 + |uv|): %s" %
      (NCAM, ", ".join("%s %.2e" % kv for kv in worst.items())))
fails += ["%s %.2e beyond %.0e" % (k, v, tol) for k, v in worst.items() if not v <= tol]

# the chain: ccal-corner --out -> OpenCV and ccal-project
cam = os.path.join(tmp, "exp1.yaml")
run([corner, "--out", cam, os.path.join(data, "fukada1991", "exp1.corner")])
fs = cv2.FileStorage(cam, cv2.FILE_STORAGE_READ)
K, D = fs.getNode("camera_matrix").mat(), fs.getNode("distortion_coefficients").mat()
rvec, tvec = fs.getNode("rvec").mat(), fs.getNode("tvec").mat()
fs.release()
pts, uv4, in_pts = [], [], False
for line in open(os.path.join(data, "fukada1991", "exp1.corner")):
    w = line.split("#")[0].split()
    if w == ["points"]:
        in_pts = True
    elif in_pts and len(w) >= 6:
        pts.append([float(v) for v in w[1:4]])
        uv4.append([float(v) for v in w[4:6]])
pts, uv4 = np.array(pts), np.array(uv4)
ref = cv2.projectPoints(pts, rvec, tvec, K, D)[0].reshape(-1, 2)
pts_csv = os.path.join(tmp, "exp1.csv")
with open(pts_csv, "w") as fp:
    fp.write("id,X,Y,Z\n")
    for k, x in enumerate(pts):
        fp.write("%d,%.17g,%.17g,%.17g\n" % (k + 1, x[0], x[1], x[2]))
ours = projected(cam, pts_csv)
rms = float(np.sqrt(((ref - uv4) ** 2).mean()))
print("exp. 1 camera from ccal-corner --out: %d points, OpenCV reprojection RMS %.3f px, "
      "|ccal-project - OpenCV| %.2e px" % (len(pts), rms, abs(ours - ref).max()))
# the tool reports the refinement's RMS per coordinate; OpenCV must see the same
tool_rms = json.loads(run([corner, "--json", os.path.join(data, "fukada1991", "exp1.corner")]).stdout)["refined"]["image4"]["rms_px"]
print("ccal-corner's own refined RMS %.6f px, OpenCV's of the written camera %.6f px" % (tool_rms, rms))
if not abs(rms - tool_rms) <= 1e-9 * tool_rms + (0 if real == "double" else 1e-4):
    fails.append("exp. 1: the written camera does not reproject as the refinement did (RMS %.6f vs %.6f px)" % (rms, tool_rms))
if not abs(ours - ref).max() <= tol * (1 + abs(ref).max()):
    fails.append("exp. 1: ccal-project differs from OpenCV")

# bad files: exit 2 with the file (and line) named
good = open(os.path.join(tmp, "cv1.yaml")).read()
bad = {
    "no camera_matrix": good.replace("camera_matrix", "camera_matrixx"),
    "2x3 camera matrix": good.replace("camera_matrix: !!opencv-matrix\n   rows: 3", "camera_matrix: !!opencv-matrix\n   rows: 2"),
    "unknown model": good.replace("plumb_bob", "brown_conrady"),
    "not a number": good.replace("image_width: 640", "image_width: wide"),
    "rvec without tvec": good.split("tvec")[0],
    "fisheye with 5": good.replace("plumb_bob", "equidistant"),
    "not YAML": "camera_matrix: [1, 2\n",
    "infinite": good.replace("image_height: 480", "image_height: 480\ncamera_name: x").replace("rvec: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ ", "rvec: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ .inf, "),
}
for what, text in bad.items():
    path = os.path.join(tmp, "bad.yaml")
    open(path, "w").write(text)
    p = subprocess.run(wrapper + [project, "--camera", path, pts_csv], capture_output=True, text=True)
    if p.returncode != 2 or path + ":" not in p.stderr:
        fails.append("%s: exit %d, message %r" % (what, p.returncode, p.stderr.strip()))
    else:
        print("refused (%s): %s" % (what, p.stderr.strip().splitlines()[0]))
if fails:
    sys.exit("FAIL:\n  " + "\n  ".join(fails))
print("OK")
