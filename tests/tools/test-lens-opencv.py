#!/usr/bin/env python3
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

try:
    import cv2
    import numpy as np
except ImportError:
    if os.path.exists("/usr/bin/python3") and sys.executable != "/usr/bin/python3":
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    print("SKIP: python3-opencv (cv2, numpy) is not installed (scripts/deps.sh test)")
    sys.exit(77)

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
if bad:
    sys.exit("FAIL: %s beyond %.0e" % (", ".join(bad), tol))
print("OK")
