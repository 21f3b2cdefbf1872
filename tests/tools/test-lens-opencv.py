#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The lens models against OpenCV itself (Debian's python3-opencv).

For 1000 random lenses of each model (radtan, rational, fisheye) and one
random point inside each lens's valid radius, lens_probe (ccal_lens_distort,
ccal_lens_undistort) is compared with
  - cv2.projectPoints / cv2.fisheye.projectPoints of (x, y, 1) with K = I,
    rvec = tvec = 0: the distorted normalised point, its Jacobian with
    respect to the coefficients, and with respect to (x, y) (OpenCV's tvec
    columns t_x, t_y: d(x_c / z_c) / d t_x = 1 / z_c = 1);
  - cv2.undistortPointsIter / cv2.fisheye.undistortPoints with tight
    criteria (100 iterations, 1e-15): the undistorted point, wherever
    OpenCV's answer distorts back onto the point (its fixed-point iteration
    diverges for some strong pincushion lenses; those are counted, and ours
    must still be the true point there and everywhere: 'truth').
Bounds (normalised units; times f ~ 1000 px gives pixels): double 1e-12
(1e-9 px), float 1e-5 relative to the term's size (float's 6e-8 times the
conditioning of these lenses). Usage: test-lens-opencv.py LENS_PROBE
Runs with the system's /usr/bin/python3 when the first python3 has no cv2."""
import os, random, subprocess, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import peer
cv2, np = peer.require("cv2", "numpy")

probe = sys.argv[1]
wrapper = os.environ.get("CCAL_TOOL_WRAPPER", "").split()
rng = random.Random(20261216)
N = 1000


def lens(model):
    k = [0.0] * 8
    if model == 3:
        k[:4] = [rng.uniform(-0.1, 0.1), rng.uniform(-0.05, 0.05), rng.uniform(-0.01, 0.01),
                 rng.uniform(-0.005, 0.005)]
    else:
        k[:5] = [rng.uniform(-0.4, 0.2), rng.uniform(-0.1, 0.2), rng.uniform(-0.002, 0.002),
                 rng.uniform(-0.002, 0.002), rng.uniform(-0.05, 0.05)]
        if model == 2:
            k[5:] = [rng.uniform(-0.2, 0.2), rng.uniform(-0.05, 0.05), rng.uniform(-0.01, 0.01)]
    return k


cases = []
for model in (1, 2, 3):
    for _ in range(N):
        cases.append((model, lens(model)))


def run(lines):
    p = subprocess.run(wrapper + [probe], input="".join(lines), capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("lens_probe failed: " + p.stderr)
    out = p.stdout.splitlines()
    return out[0].split()[1], [[float(v) for v in l.split()] for l in out[1:]]


# first pass: each lens's valid radius (a point at the centre)
real, first = run(["%d %s 0 0\n" % (m, " ".join("%.17g" % c for c in k)) for m, k in cases])
pts = []
for (m, k), row in zip(cases, first):
    assert row[0] == 0, "ccal_lens_check refused a real-size lens: %r" % (k,)
    r = min(row[1], 1.2) * 0.95 * rng.random() ** 0.5
    a = rng.uniform(0, 2 * np.pi)
    pts.append((r * np.cos(a), r * np.sin(a)))
real, rows = run(["%d %s %.17g %.17g\n" % (m, " ".join("%.17g" % c for c in k), x, y)
                  for (m, k), (x, y) in zip(cases, pts)])
tol = 1e-12 if real == "double" else 1e-5
worst = {"xd": 0.0, "Jx": 0.0, "Jk": 0.0, "xn": 0.0, "truth": 0.0}
cv_failed = {1: 0, 2: 0, 3: 0}
crit = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 100, 1e-15)
K = np.eye(3)
for (m, k), (x, y), row in zip(cases, pts, rows):
    nk = {1: 5, 2: 8, 3: 4}[m]
    X = np.array([[[x, y, 1.0]]])
    if m == 3:
        D = np.array(k[:4])
        ip, jac = cv2.fisheye.projectPoints(X, np.zeros(3), np.zeros(3), K, D)
        jx, jk = jac[:, 11:13], jac[:, 4:8]
        und = cv2.fisheye.undistortPoints(ip.reshape(1, 1, 2), K, D, R=np.eye(3), P=K, criteria=crit)
    else:
        D = np.array(k[:nk])
        ip, jac = cv2.projectPoints(X.reshape(1, 3), np.zeros(3), np.zeros(3), K, D)
        jx, jk = jac[:, 3:5], jac[:, 10:10 + nk]
        und = cv2.undistortPointsIter(ip.reshape(1, 1, 2), K, D, R=np.eye(3), P=K, criteria=crit)
    ip = ip.reshape(2)
    xd = np.array(row[2:4])
    Jx = np.array(row[4:8]).reshape(2, 2)
    Jk = np.array(row[8:24]).reshape(2, 8)[:, :nk]
    scale = 1 + abs(ip).max()
    worst["xd"] = max(worst["xd"], abs(xd - ip).max() / scale)
    worst["Jx"] = max(worst["Jx"], abs(Jx - jx).max() / (1 + abs(jx).max()))
    worst["Jk"] = max(worst["Jk"], abs(Jk - jk).max() / (1 + abs(jk).max()))
    assert row[24] == 0, "ccal_lens_undistort status %d for model %d %r at %r" % (row[24], m, k, (x, y))
    assert np.allclose(Jk[:, nk:], 0) if nk < 8 else True
    ours = np.array(row[25:27])
    cvx = und.reshape(2)
    worst["truth"] = max(worst["truth"], abs(ours - (x, y)).max() / (1 + abs(x) + abs(y)))
    # OpenCV's iteration (a fixed point, not Newton) does not always
    # converge for strong pincushion lenses near r = 1: compare where its
    # answer distorts back onto the point, count the others
    if m == 3:
        back, _ = cv2.fisheye.projectPoints(np.array([[[cvx[0], cvx[1], 1.0]]]), np.zeros(3), np.zeros(3), K, D)
    else:
        back, _ = cv2.projectPoints(np.array([[cvx[0], cvx[1], 1.0]]), np.zeros(3), np.zeros(3), K, D)
    if abs(back.reshape(2) - ip).max() > 1e-14 * scale:
        cv_failed[m] += 1
        continue
    worst["xn"] = max(worst["xn"], abs(ours - cvx).max() / (1 + abs(x) + abs(y)))
print("lens vs OpenCV %s over %d lenses (%s): worst %s" % (cv2.__version__, len(cases), real,
      ", ".join("%s %.2e" % kv for kv in worst.items())))
print("OpenCV's undistortion did not reach 1e-14 for %d radtan, %d rational, %d fisheye of %d each "
      "(ours: the true point, within 'truth' above)" % (cv_failed[1], cv_failed[2], cv_failed[3], N))
if max(cv_failed.values()) > N // 10:
    sys.exit("FAIL: OpenCV failed in too many cases for the comparison to mean much")
bad = [n for n, w in worst.items() if not w <= tol]

# the whole camera (ccal_camera_project_full) against cv2.projectPoints with
# K = [f 0 cu; 0 f p cv; 0 0 1], rvec = r, tvec = t: pixels and every
# Jacobian OpenCV returns (rvec, tvec, fx fy cx cy, dist); our J_intr
# d/d(cu, cv, f, p) is OpenCV's (cx, cy, fx + p fy, f fy) columns. The point
# Jacobian (not in OpenCV) against central differences of OpenCV's pixels.
ccases = []
for model in (0, 1, 2, 3):
    for _ in range(N):
        k = lens(model) if model else [0.0] * 8
        f = rng.uniform(300, 1500)
        cam = [rng.uniform(200, 440), rng.uniform(150, 330), f, rng.uniform(0.9, 1.1),
               rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1),
               rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(2, 6)]
        ccases.append((model, k, cam))
_, crow0 = run(["%d %s 0 0\n" % (m if m else 1, " ".join("%.17g" % c for c in (k if m else [0.0] * 8)))
                for m, k, _ in ccases])
lines = []
pts3 = []
for (m, k, cam), r0 in zip(ccases, crow0):
    # a world point whose ray lies inside the valid radius
    rv = min(r0[1], 1.0) * 0.9 if m else 1.0
    a, rr, z = rng.uniform(0, 2 * np.pi), rv * rng.random() ** 0.5, rng.uniform(1, 8)
    R, _ = cv2.Rodrigues(np.array(cam[4:7]))
    xc = np.array([rr * np.cos(a) * z, rr * np.sin(a) * z, z])
    X = R.T @ (xc - np.array(cam[7:10]))
    pts3.append(X)
    lines.append("c %d %s %s %s\n" % (m, " ".join("%.17g" % c for c in k), " ".join("%.17g" % c for c in cam),
                                      " ".join("%.17g" % c for c in X)))
_, crows = run(lines)
cw = {"uv": 0.0, "J_intr": 0.0, "J_pose": 0.0, "J_dist": 0.0, "J_point": 0.0, "normalise": 0.0}


def cv_project(m, k, cam, X):
    Kc = np.array([[cam[2], 0, cam[0]], [0, cam[2] * cam[3], cam[1]], [0, 0, 1.0]])
    rvec, tvec = np.array(cam[4:7]), np.array(cam[7:10])
    if m == 3:
        ip, jac = cv2.fisheye.projectPoints(X.reshape(1, 1, 3), rvec, tvec, Kc, np.array(k[:4]))
        return ip.reshape(2), jac[:, 8:11], jac[:, 11:14], jac[:, 0:4], jac[:, 4:8]
    nk = {0: 5, 1: 5, 2: 8}[m]
    ip, jac = cv2.projectPoints(X.reshape(1, 3), rvec, tvec, Kc, np.array(k[:nk]))
    return ip.reshape(2), jac[:, 0:3], jac[:, 3:6], jac[:, 6:10], jac[:, 10:10 + nk]


for (m, k, cam), X, row in zip(ccases, pts3, crows):
    assert row[0] == 0, "ccal_camera_project_full status %d, model %d" % (row[0], m)
    uv = np.array(row[1:3])
    Ji = np.array(row[3:11]).reshape(2, 4)
    Jp = np.array(row[11:23]).reshape(2, 6)
    Jx = np.array(row[23:29]).reshape(2, 3)
    Jd = np.array(row[29:45]).reshape(2, 8)
    ip, jr, jt, jK, jd = cv_project(m, k, cam, X)
    fxy = jK[:, 0:2]
    ji = np.column_stack([jK[:, 2], jK[:, 3], fxy[:, 0] + cam[3] * fxy[:, 1], cam[2] * fxy[:, 1]])
    sc = 1 + abs(ip).max()
    cw["uv"] = max(cw["uv"], abs(uv - ip).max() / sc)
    # d/dp = f yd: its natural scale is f (yd may be near 0)
    cw["J_intr"] = max(cw["J_intr"], abs((Ji - ji) / np.array([1, 1, 1, cam[2]])).max() / 2)
    cw["J_pose"] = max(cw["J_pose"], abs(Jp - np.column_stack([jr, jt])).max() / (1 + abs(jr).max() + abs(jt).max()))
    if m:
        nk = jd.shape[1]
        cw["J_dist"] = max(cw["J_dist"], abs(Jd[:, :nk] - jd).max() / (1 + abs(jd).max()))
        assert nk == 8 or abs(Jd[:, nk:]).max() == 0
    # d(u, v)/dX by central differences of OpenCV's pixels: truncation and
    # rounding balanced at h = 1e-5 |X|, about 1e-9 relative
    h = 1e-5 * (1 + abs(X).max())
    fd = np.column_stack([(cv_project(m, k, cam, X + h * e)[0] - cv_project(m, k, cam, X - h * e)[0]) / (2 * h)
                          for e in np.eye(3)])
    cw["J_point"] = max(cw["J_point"], abs(Jx - fd).max() / (1 + abs(fd).max()))
    assert row[45] == 0, "ccal_camera_normalise status %d, model %d" % (row[45], m)
    R, _ = cv2.Rodrigues(np.array(cam[4:7]))
    xc = R @ X + np.array(cam[7:10])
    cw["normalise"] = max(cw["normalise"], abs(np.array(row[46:48]) - xc[:2] / xc[2]).max())
print("camera vs OpenCV over %d cameras (none, radtan, rational, fisheye): worst %s" % (
    len(ccases), ", ".join("%s %.2e" % kv for kv in cw.items())))
ctol = {"uv": tol, "J_intr": tol, "J_pose": tol, "J_dist": tol, "normalise": tol,
        "J_point": 1e-7 if real == "double" else 1e-4}
bad += [n for n, w in cw.items() if not w <= ctol[n]]
if bad:
    sys.exit("FAIL: %s beyond the bounds" % ", ".join(bad))
print("OK")
