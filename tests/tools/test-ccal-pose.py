#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""ccal-pose and ccal_p3p against OpenCV itself (Debian's python3-opencv).

  - P3P: for 300 random configurations, p3p_probe (ccal_p3p) against
    cv2.solveP3P (SOLVEPNP_P3P and SOLVEPNP_AP3P) with K = I: every OpenCV
    solution that is a solution (its three points back on their rays to
    1e-9, in front) is among ours, and every one of ours is a solution.
  - The planar start: for 100 views of a 7 x 5 grid through radtan lenses,
    p3p_probe (ccal_pose_planar) against cv2.solvePnPGeneric with
    SOLVEPNP_IPPE: noise-free, the truth is our first pose (1e-9) and both
    of OpenCV's poses are ours (1e-6: OpenCV's second pose carries its own
    rounding, 1e-7); with 0.5 px noise our better pose's
    residual is within 1 % of OpenCV's (the homographies differ).
  - The general start: for 100 random non-planar scenes (6 to 35 points)
    through radtan lenses, ccal_pose_epnp against cv2.solvePnP with
    SOLVEPNP_EPNP: noise-free both at the truth; with 0.5 px noise our
    residual no more than 5 % above OpenCV's (at most 2 of 50).
  - The bundled demo (data/pose-demo): the five mismatches flagged and no
    other point, the pose within 3 sigma of the truth it was made with, and
    the same minimum as cv2.solvePnP (SOLVEPNP_ITERATIVE, started from the
    truth) on the points ccal-pose kept; cv2.solvePnPRansac with the same
    pixel bound keeps the same points.
  - 40 random scenes (40 points, 12 moved by 20-100 px, 0.5 px noise, a
    radtan lens), the camera file written by cv2.FileStorage: the moved
    points and only they flagged, the pose at cv2.solvePnP's minimum on
    the other 28 (double: 1e-4 sigma; float: 0.05 sigma, float's rounding
    of pixels near 600 over a 0.5 px sigma).
  - Exit statuses and messages: a fit that does not match the stated sigma
    (3, with a warning), most points flagged (a warning), no consensus (1),
    bad input (2).
Usage: test-ccal-pose.py CCAL_POSE P3P_PROBE DATA_DIR"""
import json, math, os, random, subprocess, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import peer
cv2, np = peer.require("cv2", "numpy")
from tooltest import ToolTest

tool, probe, data = sys.argv[1:4]
T = ToolTest(tool, "ccal-pose-", timeout=300)
rng = random.Random(20261216)
flt = T.flt


def rod(r):
    R, _ = cv2.Rodrigues(np.array(r, float).reshape(3, 1))
    return R


def reproj_ok(X, x, r, t, tol):
    R = rod(r)
    for k in range(3):
        y = R @ np.array(X[k]) + np.array(t)
        if y[2] <= 0 or abs(y[0] / y[2] - x[k][0]) + abs(y[1] / y[2] - x[k][1]) > tol:
            return False
    return True


# --- P3P against cv2.solveP3P --------------------------------------------
lines, cases = [], []
for i in range(300):
    r = [rng.uniform(-1.2, 1.2) for _ in range(3)]
    t = [rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(4, 8)]
    X = [[rng.uniform(-1.5, 1.5) for _ in range(3)] for _ in range(3)]
    R = rod(r)
    x = []
    for P in X:
        y = R @ np.array(P) + np.array(t)
        x.append([y[0] / y[2], y[1] / y[2]])
    cases.append((X, x, r, t))
    lines.append(" ".join("%.17g" % v for v in sum(X, []) + sum(x, [])))
out = subprocess.run(T.wrapper + [probe], input="\n".join(lines) + "\n", capture_output=True, text=True,
                     timeout=300)
T.check(out.returncode == 0, "p3p_probe ran (%s)" % out.stderr.strip())
rows = out.stdout.split("\n")[1:]
pos, missing, extra_ours, bad_ours, opencv_valid = 0, 0, 0, 0, 0
tol_sol = 1e-2 if flt else 1e-7
for X, x, r, t in cases:
    if pos >= len(rows) or not rows[pos].strip():
        T.check(False, "p3p_probe: output ends early")
        break
    st, n = map(int, rows[pos].split())
    ours = [list(map(float, rows[pos + 1 + k].split())) for k in range(n)]
    pos += 1 + n
    for s in ours:
        if not reproj_ok(X, x, s[:3], s[3:], 1e-3 if flt else 1e-9):
            bad_ours += 1
    theirs = []
    for flag in (cv2.SOLVEPNP_P3P, cv2.SOLVEPNP_AP3P):
        _, rv, tv = cv2.solveP3P(np.array(X, float), np.array(x, float), np.eye(3), None, flag)
        for a, b in zip(rv, tv):
            a, b = a.ravel().tolist(), b.ravel().tolist()
            if reproj_ok(X, x, a, b, 1e-9):
                theirs.append(a + b)
    opencv_valid += len(theirs)
    for s in theirs:
        if not any(max(abs(s[k] - o[k]) for k in range(6)) < tol_sol * 8 for o in ours):
            missing += 1
    for o in ours:
        if not any(max(abs(s[k] - o[k]) for k in range(6)) < tol_sol * 8 for s in theirs):
            extra_ours += 1
print("p3p: %d OpenCV solutions checked, %d missing from ours, %d of ours not found by OpenCV, "
      "%d of ours not a solution" % (opencv_valid, missing, extra_ours, bad_ours))
T.check(opencv_valid > 300, "OpenCV found solutions")
T.check(bad_ours == 0, "every ccal_p3p solution maps its points onto their rays")
# float: about 1 % of draws lose a clustered root (ccal/pnp.h)
T.check(missing <= (opencv_valid // 40 if flt else 0), "OpenCV's solutions are among ours")


# --- the planar start against cv2.solvePnPGeneric(SOLVEPNP_IPPE) ---------
lines, cases = [], []
for i in range(100):
    fx = rng.uniform(500, 900)
    K = np.array([[fx, 0, rng.uniform(300, 340)], [0, fx * rng.uniform(0.98, 1.02), rng.uniform(220, 260)], [0, 0, 1]])
    d = np.array([rng.uniform(-0.3, 0), rng.uniform(0, 0.1), rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3), 0])
    r = [rng.uniform(-0.7, 0.7), rng.uniform(-0.7, 0.7), rng.uniform(-3, 3)]
    t = [rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(1.0, 2.5)]
    X = np.array([[0.1 * a - 0.3, 0.1 * b - 0.2, 0.0] for b in range(5) for a in range(7)])
    uv, _ = cv2.projectPoints(X, np.array(r), np.array(t), K, d)
    uv = uv.reshape(-1, 2) + (np.array([[rng.gauss(0, 0.5), rng.gauss(0, 0.5)] for _ in X]) if i >= 50 else 0)
    cases.append((K, d, X, uv, r, t))
    lines.append("P %d %s %s" % (len(X), " ".join("%.17g" % v for v in [K[0, 0], K[1, 1], K[0, 2], K[1, 2]] + list(d)),
                                 " ".join("%.17g %.17g %.17g %.17g %.17g" % (P[0], P[1], P[2], q[0], q[1]) for P, q in zip(X, uv))))
out = subprocess.run(T.wrapper + [probe], input="\n".join(lines) + "\n", capture_output=True, text=True, timeout=300)
T.check(out.returncode == 0, "p3p_probe planar ran (%s)" % out.stderr.strip())
rows = out.stdout.split("\n")[1:]
pos, worst_exact, worst_rot, worst_t, worst_rms_rel, both = 0, 0.0, 0.0, 0.0, 0.0, 0
for i, (K, d, X, uv, r, t) in enumerate(cases):
    st, n = map(int, rows[pos].split())
    ours = [list(map(float, rows[pos + 1 + k].split())) for k in range(n)]
    pos += 1 + n
    T.check(st == 0 and n >= 1, "planar %d: a pose (%d, %d)" % (i, st, n))
    if st != 0 or n == 0:
        continue
    _, rv, tv, err = cv2.solvePnPGeneric(X, uv, K, d, flags=cv2.SOLVEPNP_IPPE)
    theirs = [(a.ravel().tolist() + b.ravel().tolist(), float(e)) for a, b, e in zip(rv, tv, np.array(err).ravel())]
    if i < 50:
        # noise-free: the truth first, OpenCV's two poses ours
        worst_exact = max(worst_exact, max(abs(ours[0][k] - (r + t)[k]) for k in range(6)))
        for sol, e in theirs:
            worst_rot = max(worst_rot, min(max(abs(o[k] - sol[k]) for k in range(3)) for o in ours))
            worst_t = max(worst_t, min(max(abs(o[k] - sol[k]) for k in range(3, 6)) for o in ours))
        both += n == 2 and len(theirs) == 2
    else:
        # noisy: the better pose's residual as small as OpenCV's (its homography differs)
        worst_rms_rel = max(worst_rms_rel, ours[0][6] / theirs[0][1] - 1)
print("planar: noise-free, the first pose within %.2e of the truth; OpenCV's IPPE poses: rotations within %.2e, "
      "translations %.2e (%d of 50 with two each); noisy: our best residual at most %.2f %% above OpenCV's"
      % (worst_exact, worst_rot, worst_t, both, 100 * worst_rms_rel))
T.check(worst_exact < (2e-3 if flt else 1e-9), "planar: the truth is the first pose")
# OpenCV's second pose agrees to 1e-7 only (its own rounding: the truth, its first, agrees to 1e-12)
T.check(max(worst_rot, worst_t) < (2e-3 if flt else 1e-6), "planar: OpenCV's IPPE poses are ours")
T.check(both >= 45, "planar: two poses of slant views")
T.check(worst_rms_rel < (0.05 if flt else 0.01), "planar: the residual of OpenCV's IPPE")

# --- the general start against cv2.solvePnP(SOLVEPNP_EPNP) ---------------
lines, cases = [], []
for i in range(100):
    fx = rng.uniform(500, 900)
    K = np.array([[fx, 0, rng.uniform(300, 340)], [0, fx * rng.uniform(0.98, 1.02), rng.uniform(220, 260)], [0, 0, 1]])
    d = np.array([rng.uniform(-0.3, 0), rng.uniform(0, 0.1), rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3), 0])
    r = [rng.uniform(-1, 1) for _ in range(3)]
    t = [rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(4, 7)]
    X = np.array([[rng.uniform(-1.5, 1.5) for _ in range(3)] for _ in range(6 + i % 30)])
    uv, _ = cv2.projectPoints(X, np.array(r), np.array(t), K, d)
    uv = uv.reshape(-1, 2) + (np.array([[rng.gauss(0, 0.5), rng.gauss(0, 0.5)] for _ in X]) if i >= 50 else 0)
    cases.append((K, d, X, uv, r, t))
    lines.append("E %d %s %s" % (len(X), " ".join("%.17g" % v for v in [K[0, 0], K[1, 1], K[0, 2], K[1, 2]] + list(d)),
                                 " ".join("%.17g %.17g %.17g %.17g %.17g" % (P[0], P[1], P[2], q[0], q[1]) for P, q in zip(X, uv))))
out = subprocess.run(T.wrapper + [probe], input="\n".join(lines) + "\n", capture_output=True, text=True, timeout=300)
T.check(out.returncode == 0, "p3p_probe epnp ran (%s)" % out.stderr.strip())
rows = out.stdout.split("\n")[1:]
pos, worst_exact, worst_cv, worse = 0, 0.0, 0.0, 0
for i, (K, d, X, uv, r, t) in enumerate(cases):
    st, n = map(int, rows[pos].split())
    ours = [list(map(float, rows[pos + 1 + k].split())) for k in range(n)]
    pos += 1 + n
    T.check(st == 0 and n == 1, "epnp %d: a pose (%d)" % (i, st))
    if st != 0:
        continue
    ok, rv, tv = cv2.solvePnP(X, uv, K, d, flags=cv2.SOLVEPNP_EPNP)
    proj, _ = cv2.projectPoints(X, rv, tv, K, d)
    cv_rms = float(np.sqrt(np.mean((proj.reshape(-1, 2) - uv) ** 2)))
    if i < 50:
        worst_exact = max(worst_exact, max(abs(ours[0][k] - (r + t)[k]) for k in range(6)))
        worst_cv = max(worst_cv, max(abs(ours[0][k] - (rv.ravel().tolist() + tv.ravel().tolist())[k]) for k in range(6)))
    else:
        worse += ours[0][6] > 1.05 * cv_rms
print("epnp: noise-free within %.2e of the truth (OpenCV's EPnP %.2e from ours); noisy: %d of 50 with a "
      "residual over 1.05 x OpenCV's" % (worst_exact, worst_cv, worse))
T.check(worst_exact < (1e-3 if flt else 1e-10), "epnp: the truth on noise-free pixels")
# OpenCV undistorts with a fixed few iterations: its EPnP is good to ~1e-5 here
T.check(worst_cv < (1e-3 if flt else 1e-4), "epnp: OpenCV's EPnP on noise-free pixels")
T.check(worse <= 2, "epnp: a residual as small as OpenCV's EPnP")

# --- the bundled demo -----------------------------------------------------
def read_points(path):
    pts = []
    for ln in open(path):
        if ln.startswith("#") or ln.startswith("id"):
            continue
        f = ln.strip().split(",")
        pts.append((int(f[0]), [float(v) for v in f[1:4]], [float(v) for v in f[4:6]]))
    return pts


def read_camera(path):
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_READ)
    K, d = fs.getNode("camera_matrix").mat(), fs.getNode("distortion_coefficients").mat().ravel()
    fs.release()
    return K, d


def opencv_pose(pts, ids, K, d, r0, t0):
    X = np.array([p[1] for p in pts if p[0] in ids], float)
    uv = np.array([p[2] for p in pts if p[0] in ids], float)
    ok, rv, tv = cv2.solvePnP(X, uv, K, d, np.array(r0, float).reshape(3, 1), np.array(t0, float).reshape(3, 1),
                              True, cv2.SOLVEPNP_ITERATIVE)
    # cv2.solvePnP's LM stops early; a few more rounds of its refinement
    rv, tv = cv2.solvePnPRefineLM(X, uv, K, d, rv, tv,
                                  (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_COUNT, 200, 1e-15))
    return rv.ravel().tolist(), tv.ravel().tolist()


cam = os.path.join(data, "pose-demo", "camera.yaml")
pfile = os.path.join(data, "pose-demo", "points.csv")
truth = {}
for ln in open(os.path.join(data, "pose-demo", "truth.txt")):
    if not ln.startswith("#"):
        f = ln.split()
        truth[f[0]] = [float(v) for v in f[1:]]
res = T.run("--camera", cam, "--points", pfile, "--sigma-px", "%g" % truth["sigma_px"][0], "--json")
T.check(res.returncode == 0, "demo: exit 0 (%d: %s)" % (res.returncode, res.stderr.strip()))
j = json.loads(res.stdout)
T.check(sorted(j["outliers"]) == [int(v) for v in truth["mismatched"]], "demo: the five mismatches flagged: %s" % j["outliers"])
T.check(j["status"] == "ok" and j["fit_ok"] is True and j["dof"] == 2 * len(j["inliers"]) - 6, "demo: status, fit, dof")
for key in ("rvec", "tvec"):
    for k in range(3):
        z = (j[key][k] - truth[key][k]) / j["sigma"][key][k]
        T.check(abs(z) < 3, "demo: %s[%d] within 3 sigma of the truth (%.2f sigma)" % (key, k, z))
pts = read_points(pfile)
K, d = read_camera(cam)
rcv, tcv = opencv_pose(pts, set(j["inliers"]), K, d, truth["rvec"], truth["tvec"])
worst = max(max(abs(rcv[k] - j["rvec"][k]) / j["sigma"]["rvec"][k], abs(tcv[k] - j["tvec"][k]) / j["sigma"]["tvec"][k])
            for k in range(3))
print("demo: |ccal-pose - cv2.solvePnP| <= %.2e sigma" % worst)
T.check(worst < (0.05 if flt else 1e-4), "demo: the minimum of cv2.solvePnP on the same points")
bound = math.sqrt(-2 * math.log(1e-3)) * truth["sigma_px"][0]
ok, rv, tv, inl = cv2.solvePnPRansac(np.array([p[1] for p in pts], float), np.array([p[2] for p in pts], float), K, d,
                                     reprojectionError=bound, iterationsCount=1000, confidence=0.999)
cv_in = sorted(pts[i][0] for i in inl.ravel())
T.check(cv_in == sorted(j["inliers"]), "demo: cv2.solvePnPRansac keeps the same points (%s)" % cv_in)

# --- random scenes through camera files written by OpenCV -----------------
worst, flagged_wrong, missed_moved = 0.0, 0, 0
for s in range(40):
    K = np.array([[rng.uniform(500, 900), 0, rng.uniform(300, 340)], [0, 0, rng.uniform(220, 260)], [0, 0, 1]])
    K[1, 1] = K[0, 0] * rng.uniform(0.98, 1.02)
    d = np.array([rng.uniform(-0.3, 0.0), rng.uniform(0, 0.1), rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3), 0])
    r = [rng.uniform(-0.8, 0.8) for _ in range(3)]
    t = [rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(4, 7)]
    pts = []
    while len(pts) < 40:
        X = [rng.uniform(-1.5, 1.5) for _ in range(3)]
        uv, _ = cv2.projectPoints(np.array([X], float), np.array(r, float), np.array(t, float), K, d)
        u, v = uv.ravel()
        if 0 <= u < 640 and 0 <= v < 480:
            u, v = u + rng.gauss(0, 0.5), v + rng.gauss(0, 0.5)
            if len(pts) < 12:
                a, m = rng.uniform(0, 2 * math.pi), rng.uniform(20, 100)
                u, v = u + m * math.cos(a), v + m * math.sin(a)
            pts.append((len(pts) + 1, X, [u, v]))
    cf, pf = T.path("cam%d.yaml" % s), T.path("pts%d.csv" % s)
    fs = cv2.FileStorage(cf, cv2.FILE_STORAGE_WRITE)
    fs.write("image_width", 640)
    fs.write("image_height", 480)
    fs.write("camera_matrix", K)
    fs.write("distortion_coefficients", d.reshape(1, 5))
    fs.release()
    with open(pf, "w") as f:
        f.write("id,X,Y,Z,u,v\n")
        for p in pts:
            f.write("%d,%.17g,%.17g,%.17g,%.17g,%.17g\n" % (p[0], p[1][0], p[1][1], p[1][2], p[2][0], p[2][1]))
    res = T.run("--camera", cf, "--points", pf, "--sigma-px", "0.5", "--seed", str(s), "--json")
    if res.returncode not in (0, 3):
        T.check(False, "scene %d: exit %d (%s)" % (s, res.returncode, res.stderr.strip()))
        continue
    j = json.loads(res.stdout)
    flagged_wrong += sorted(j["outliers"]) != list(range(1, 13))
    missed_moved += not set(range(1, 13)) <= set(j["outliers"])
    rcv, tcv = opencv_pose(pts, set(j["inliers"]), K, d, r, t)  # the same points
    wz = max(max(abs(rcv[k] - j["rvec"][k]) / j["sigma"]["rvec"][k],
                 abs(tcv[k] - j["tvec"][k]) / j["sigma"]["tvec"][k]) for k in range(3))
    worst = max(worst, wz)
print("scenes: %d of 40 with a wrong outlier set, |ccal-pose - cv2.solvePnP on its inliers| <= %.2e sigma" %
      (flagged_wrong, worst))
# a good point beyond 3.72 sigma is flagged at rate <= 1e-3: 28 x 40 points, ~1 expected
T.check(missed_moved == 0, "scenes: every moved point flagged")
T.check(flagged_wrong <= 4, "scenes: the moved points and only they flagged")
T.check(worst < (0.05 if flt else 1e-4), "scenes: the minimum of cv2.solvePnP on the good points")

# --- exit statuses and messages -------------------------------------------
res = T.run("--camera", cam, "--points", pfile, "--sigma-px", "0.25", "--alpha", "1e-12")
T.check(res.returncode == 3 and "do not fit" in res.stderr and "rvec" in res.stdout,
        "half the noise, the points kept: exit 3, the pose and a warning (%d: %s)" % (res.returncode, res.stderr.strip()))
res = T.run("--camera", cam, "--points", pfile, "--sigma-px", "0.1")
T.check("points are outliers" in res.stderr,
        "a fifth of the noise: most points flagged, and a warning (%d: %s)" % (res.returncode, res.stderr.strip()))
rnd = T.path("random.csv")
with open(rnd, "w") as f:
    f.write("id,X,Y,Z,u,v\n")
    for k in range(12):
        f.write("%d,%g,%g,%g,%g,%g\n" % (k, rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1) + 5,
                                         rng.uniform(0, 640), rng.uniform(0, 480)))
res = T.run("--camera", cam, "--points", rnd, "--sigma-px", "0.01", "--alpha", "0.5", "--json")
T.check(res.returncode == 1 and json.loads(res.stdout)["status"] == "no solution" and "no pose" in res.stderr,
        "random pixels: exit 1, no pose (%d: %s)" % (res.returncode, res.stderr.strip()))
few = T.path("few.csv")
with open(few, "w") as f:
    f.write("id,X,Y,Z,u,v\n1,0,0,0,1,1\n2,1,0,0,2,2\n3,0,1,0,3,3\n")
bad = T.path("bad.csv")
with open(bad, "w") as f:
    f.write("id,X,Y,Z,u,v\n1,0,0,0,1,1\n2,1,0,0,2,2\n3,0,1,0,3,3\n3,1,1,0,4,4\n")
nocol = T.path("nocol.csv")
with open(nocol, "w") as f:
    f.write("id,X,Y,Z,u\n1,0,0,0,1\n")
for args, what, msg in (([ "--points", few], "3 points", "need 4"),
                        (["--points", bad], "a repeated id", "repeated"),
                        (["--points", nocol], "no v column", "no column 'v'"),
                        (["--points", pfile, "--sigma-px", "-1"], "a negative sigma", "--sigma-px"),
                        (["--points", pfile, "--alpha", "1"], "alpha 1", "--alpha"),
                        (["--points", pfile, "--seed", "x"], "a bad seed", "--seed"),
                        (["--points", pfile, "--ros"], "--ros without --out", "--ros needs --out"),
                        ([], "no --points", "required")):
    res = T.run("--camera", cam, *args)
    T.check(res.returncode == 2 and msg in res.stderr, "%s: exit 2 naming it (%d: %s)" % (what, res.returncode, res.stderr.strip()))
res = T.run("--help")
T.check(res.returncode == 0 and "usage: ccal-pose" in res.stdout, "--help")
out = T.path("pose.yaml")
res = T.run("--camera", cam, "--points", pfile, "--sigma-px", "0.5", "--out", out)
T.check(res.returncode == 0, "--out: exit 0")
fs = cv2.FileStorage(out, cv2.FILE_STORAGE_READ)
rv_out = fs.getNode("rvec").mat()
fs.release()
T.check(rv_out is not None and abs(rv_out.ravel()[0] - truth["rvec"][0]) < 0.03, "--out: the pose in the camera file")
T.finish()
