#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""ccal-calibrate against OpenCV itself (Debian's python3-opencv) on real
photos and on rendered corners of a known camera.

  - The photos as images: the board found in every one of opencv-doc's
    left and right photos by ccal/chessboard.h, in OpenCV's order, each
    corner within 0.35 px of cv2.findChessboardCorners + cv2.cornerSubPix
    (the same 11 px window) and their mean distance at most 0.1 px on
    each side's photos, and the calibration within 0.5 px of
    fx, fy, cx, cy of cv2.calibrateCamera on OpenCV's corners, its RMS no
    more than 1 % above OpenCV's (it is 2-3 % below);
    a PNG gives the JPEG's corners; a frame without the board is
    reported and not used; images of two sizes are refused.

  - Real: the left*.jpg and right*.jpg chessboard photos of Debian's
    opencv-doc (9 x 6, 640 x 480), their corners found by
    cv2.findChessboardCorners and cv2.cornerSubPix (OpenCV's tutorial
    settings), calibrated by cv2.calibrateCameraExtended and by
    ccal-calibrate on the same corners with the same free coefficients:
    fx, fy, cx, cy within 0.5 px (double: 1e-4 px, the same minimum), the
    RMS within 1 % (double: 1e-9), the lens coefficients and every view's
    RMS (OpenCV's perViewErrors) to 1e-6 (double), and the reported sigmas
    in OpenCV's ratio: OpenCV estimates the noise as sum |e|^2 / (N - p)
    over N points, this library over the 2 N coordinates, (2 N - p), so
    ours / OpenCV's = sqrt((N - p) / (2 N - p)) (to 1e-4; the covariance
    matrices are otherwise the same). The flagged views are those whose F
    statistic from OpenCV's per-view errors has a tail below 0.001 (the
    tail by quadrature here). The camera file (-o) loads in
    cv2.FileStorage with the same matrix and coefficients.
  - OpenCV's flags: CALIB_FIX_K3 (--dist k1,k2,p1,p2), no lens
    (--dist none), CALIB_FIX_ASPECT_RATIO (--fix-aspect),
    CALIB_FIX_PRINCIPAL_POINT (--fix-principal-point) on the left photos.
  - Rendered photos (tests/common/board_render.py: perspective, a radtan lens,
    blur 0.5-1.5 px, noise, vignetting; 64 sets of 8 views at 400 x 300):
    every board found by both, and against the truth, summed over the
    sets, the error of every parameter (fx, fy, cx, cy, k1, k2, p1, p2,
    k3) no larger than that of OpenCV's pipeline (findChessboardCorners,
    cornerSubPix, calibrateCamera) on the same images, and the image
    mapped through the estimated camera (each pixel's true ray) no worse
    than OpenCV's. The per-parameter sums need the 64 (with 16, sets 1-16,
    cx came out 4 % and k3 7 % above OpenCV's, sampling noise between two
    estimators of like quality: over all 64 each is 5-22 % below), which
    only the plain double build runs; float, cross, sanitizer and coverage
    builds run 8 sets: every board found and the mapped image no worse.
  - Rendered corners of 20 known cameras (radtan lens, 0.3 px noise, 8 to
    12 views): every parameter's error against the truth no larger than
    cv2.calibrateCamera's (+ 1e-6 relative; float: + 5 %).
  - A fisheye lens (--fisheye) on rendered corners against
    cv2.fisheye.calibrate (CALIB_RECOMPUTE_EXTRINSIC | CALIB_FIX_SKEW).
  - Bad input: fewer than 3 views (exit 1), every view of one orientation
    (exit 1, degenerate), a view with two rows of corners swapped (exit 3,
    that view flagged and no other), a repeated or out-of-range corner, a
    missing column, an image argument (exit 2, file:line); nothing is
    written to -o on a failure; --drop-flagged leaves the flagged view out
    and gives the fit of the others. --svg writes a picture.
Usage: test-ccal-calibrate.py CCAL_CALIBRATE"""
import json, math, os, random, subprocess, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import peer
cv2, np = peer.require("cv2", "numpy")
import board_render
from tooltest import ToolTest

T = ToolTest(sys.argv[1], "ccal-calibrate-", timeout=300)
check, flt = T.check, T.flt
PHOTOS = "/usr/share/doc/opencv-doc/examples/data"
COLS, ROWS, SQ = 9, 6, 25.0
OBJ = np.zeros((COLS * ROWS, 3), np.float32)
OBJ[:, :2] = np.mgrid[0:COLS, 0:ROWS].T.reshape(-1, 2) * SQ


def write_corners(path, views):
    """views: [(label, [(corner, u, v)])]"""
    with open(path, "w") as fh:
        fh.write("view,corner,u,v\n")
        for lab, pts in views:
            for c, u, v in pts:
                fh.write("%s,%d,%.17g,%.17g\n" % (lab, c, u, v))


def calibrate(path, *extra, size="640x480"):
    p = T.run("--pattern", "%dx%d" % (COLS, ROWS), "--square-mm", str(SQ), "--size", size, "--corners", path,
              "--json", *extra)
    return p, (json.loads(p.stdout) if p.returncode in (0, 3) and p.stdout.strip() else None)


def f_tail(x, d1, d2):
    """P(F(d1, d2) >= x) by Simpson's rule in t = x + u^2 (independent of
    the library's continued fraction)"""
    a, b = 0.5 * d1, 0.5 * d2
    lc = math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(d1 / d2)

    def dens(t):
        return math.exp(lc + (a - 1) * math.log(t) - (a + b) * math.log1p(d1 * t / d2))
    U, M = math.sqrt(200.0), 4000
    s = 0.0
    for i in range(M + 1):
        u = U * i / M
        w = 1 if i in (0, M) else (4 if i % 2 else 2)
        s += w * 2 * u * dens(x + u * u)
    return s * U / M / 3


# ---- the photos
if not os.path.exists(os.path.join(PHOTOS, "left01.jpg")):
    sys.exit("test-ccal-calibrate: %s/left01.jpg missing (Debian's opencv-doc; scripts/deps.sh test)" % PHOTOS)


def photo_views(side):
    out = []
    for k in range(1, 15):
        f = os.path.join(PHOTOS, "%s%02d.jpg" % (side, k))
        if not os.path.exists(f):
            continue
        g = cv2.imread(f, cv2.IMREAD_GRAYSCALE)
        ok, c = cv2.findChessboardCorners(g, (COLS, ROWS))
        if not ok:
            continue
        c = cv2.cornerSubPix(g, c, (11, 11), (-1, -1),
                             (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 0.001))
        out.append((os.path.basename(f), [(i, float(p[0]), float(p[1])) for i, p in enumerate(c.reshape(-1, 2))]))
    return out


def cv_arrays(views):
    obj = [np.array([OBJ[c] for c, _, _ in pts], np.float32) for _, pts in views]
    img = [np.array([[u, v] for _, u, v in pts], np.float32).reshape(-1, 1, 2) for _, pts in views]
    return obj, img


def compare_photos(side, views, flags, extra, nd):
    path = T.path("%s.csv" % side)
    write_corners(path, views)
    obj, img = cv_arrays(views)
    rms, K, d, _, _, sdi, _, pve = cv2.calibrateCameraExtended(obj, img, (640, 480), None, None, flags=flags)
    cam = T.path("%s-cam.yaml" % side)
    p, j = calibrate(path, *extra, "-o", cam)
    what = "%s %s" % (side, " ".join(extra) or "default")
    check(j is not None, "%s: calibrated (exit %d: %s)" % (what, p.returncode, p.stderr.strip()))
    if j is None:
        return
    tol = 0.5 if flt else 1e-4
    for key, ref in (("fx", K[0, 0]), ("fy", K[1, 1]), ("cx", K[0, 2]), ("cy", K[1, 2])):
        check(abs(j[key] - ref) <= tol, "%s: %s %.9g, OpenCV %.9g" % (what, key, j[key], ref))
    check(abs(j["rms_px"] / rms - 1) <= (1e-2 if flt else 1e-9), "%s: rms %.9g, OpenCV %.9g" % (what, j["rms_px"], rms))
    check(len(j["dist"]) == nd, "%s: %d coefficients" % (what, len(j["dist"])))
    dt = 5e-3 if flt else 1e-6
    for k in range(min(nd, 5)):
        check(abs(j["dist"][k] - d.ravel()[k]) <= dt * max(1, abs(d.ravel()[k])),
              "%s: dist[%d] %.9g, OpenCV %.9g" % (what, k, j["dist"][k], d.ravel()[k]))
    for v, e in zip(j["views"], pve.ravel()):
        check(abs(v["rms_px"] - e) <= (1e-2 if flt else 1e-6), "%s: view %s rms %.9g, OpenCV %.9g"
              % (what, v["file"], v["rms_px"], e))
    # the sigmas in OpenCV's ratio (parameters OpenCV reports as 0 are fixed there)
    n = sum(len(pts) for _, pts in views)
    nfree = int(np.count_nonzero(sdi[:4 + nd])) + 6 * len(views)
    ratio = math.sqrt((n - nfree) / (2 * n - nfree))
    pairs = [("fx", 0), ("fy", 1), ("cx", 2), ("cy", 3)]
    for key, i in pairs:
        if sdi[i, 0] > 0:
            check(abs(j["sigma"][key] / sdi[i, 0] / ratio - 1) <= (2e-2 if flt else 1e-4),
                  "%s: sigma %s %.6g, OpenCV %.6g x %.6f" % (what, key, j["sigma"][key], sdi[i, 0], ratio))
    for k in range(min(nd, 5)):
        if sdi[4 + k, 0] > 0:
            check(abs(j["sigma"]["dist"][k] / sdi[4 + k, 0] / ratio - 1) <= (2e-2 if flt else 1e-4),
                  "%s: sigma dist[%d] %.6g, OpenCV %.6g x %.6f" % (what, k, j["sigma"]["dist"][k], sdi[4 + k, 0],
                                                                   ratio))
    # the flags: the F test of each view against the others, from OpenCV's errors
    dof = 2 * n - nfree
    ssq = [e * e * len(pts) for e, (_, pts) in zip(pve.ravel(), views)]
    for (lab, pts), s, v in zip(views, ssq, j["views"]):
        d1 = 2 * len(pts) - 6
        d2 = dof - d1
        tail = f_tail((s / d1) / ((sum(ssq) - s) / d2), d1, d2)
        if abs(math.log10(max(tail, 1e-300)) + 3) > 0.2:  # not at the threshold itself
            check(v["flagged"] == (tail < 1e-3), "%s: view %s flagged %s, F tail %.3g" % (what, lab, v["flagged"], tail))
    check(p.returncode == (3 if any(v["flagged"] for v in j["views"]) else 0), "%s: exit %d" % (what, p.returncode))
    fs = cv2.FileStorage(cam, cv2.FILE_STORAGE_READ)
    Kf, df = fs.getNode("camera_matrix").mat(), fs.getNode("distortion_coefficients").mat()
    check(Kf is not None and abs(Kf[0, 0] - j["fx"]) <= 1e-6 * j["fx"] and abs(Kf[1, 2] - j["cy"]) <= 1e-6 * j["cy"],
          "%s: the camera file's matrix" % what)
    # (an ideal pinhole is written as five zero coefficients)
    dj = j["dist"] if nd else [0.0] * 5
    check(df is not None and df.size == len(dj) and all(abs(a - b) <= 1e-9 + 1e-6 * abs(b) for a, b in zip(df.ravel(), dj)),
          "%s: the camera file's coefficients %s" % (what, None if df is None else df.ravel()))
    print("%s: fx %.4f (OpenCV %.4f) cx %.4f (%.4f) rms %.5f (%.5f), flagged %s" % (
        what, j["fx"], K[0, 0], j["cx"], K[0, 2], j["rms_px"], rms, [v["file"] for v in j["views"] if v["flagged"]]))


left = photo_views("left")
right = photo_views("right")
check(len(left) >= 12 and len(right) >= 12, "corners found in %d left and %d right photos" % (len(left), len(right)))
compare_photos("left", left, 0, [], 5)
compare_photos("right", right, 0, [], 5)
compare_photos("left", left, cv2.CALIB_FIX_K3, ["--dist", "k1,k2,p1,p2"], 5)
compare_photos("left", left, cv2.CALIB_FIX_K1 | cv2.CALIB_FIX_K2 | cv2.CALIB_FIX_K3 | cv2.CALIB_ZERO_TANGENT_DIST,
               ["--dist", "none"], 0)
compare_photos("left", left, cv2.CALIB_FIX_ASPECT_RATIO, ["--fix-aspect"], 5)
compare_photos("left", left, cv2.CALIB_FIX_PRINCIPAL_POINT, ["--fix-principal-point"], 5)

# ---- the photos themselves: the board found by ccal/chessboard.h
def cv_pipeline(files, win):
    obj, img, found = [], [], {}
    for f in files:
        g = cv2.imread(f, cv2.IMREAD_GRAYSCALE)
        ok, c = cv2.findChessboardCorners(g, (COLS, ROWS))
        if ok:
            c = cv2.cornerSubPix(g, c, (win, win), (-1, -1),
                                 (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 0.001))
            obj.append(OBJ)
            img.append(c)
            found[f] = c.reshape(-1, 2)
    rms, K, d, _, _ = cv2.calibrateCamera(obj, img, (640, 480), None, None)
    return rms, K, d, found


for side in ("left", "right"):
    files = [os.path.join(PHOTOS, "%s%02d.jpg" % (side, k)) for k in range(1, 15)
             if os.path.exists(os.path.join(PHOTOS, "%s%02d.jpg" % (side, k)))]
    rms, K, d, found = cv_pipeline(files, 5)
    out = T.path("%s-found.csv" % side)
    p = T.run("--pattern", "9x6", "--square-mm", "25", "--json", "--corners-out", out, *files)
    j = json.loads(p.stdout) if p.returncode in (0, 3) else None
    check(j is not None and all(v["found"] for v in j["views"]) and len(j["views"]) == len(found),
          "%s photos: every board found (exit %d: %s)" % (side, p.returncode, p.stderr.strip()[-200:]))
    check(p.stderr.count("54 corners") == len(files), "%s photos: progress for every image" % side)
    if j is None:
        continue
    # the whole pipeline against OpenCV's (findChessboardCorners, cornerSubPix
    # with the same 11 px window, calibrateCamera): within 0.5 px, the RMS
    # no more than 1 % above OpenCV's (ours is 2-3 % below: the corners fit
    # the model better)
    for key, ref in (("fx", K[0, 0]), ("fy", K[1, 1]), ("cx", K[0, 2]), ("cy", K[1, 2])):
        check(abs(j[key] - ref) <= 0.5, "%s photos: %s %.4f, OpenCV's pipeline %.4f" % (side, key, j[key], ref))
    check(j["rms_px"] <= 1.01 * rms, "%s photos: rms %.5f, OpenCV's pipeline %.5f" % (side, j["rms_px"], rms))
    # each board in OpenCV's order, its corners within 0.35 px of cornerSubPix's
    # (the bound on the mean distance over all corners: 0.1 px; seen
    # 0.06-0.08, the worst image's own mean 0.102)
    rows_ = [l.split(",") for l in open(out).read().splitlines()[1:]]
    worst, dists, img_means = 0.0, [], []
    for f, c in found.items():
        mine = np.array([[float(r[2]), float(r[3])] for r in rows_ if r[0] == f])
        check(len(mine) == 54, "%s: 54 corners written" % f)
        if len(mine) == 54:
            d = np.linalg.norm(mine - c, axis=1)
            worst = max(worst, float(d.max()))
            dists.extend(d)
            img_means.append(float(d.mean()))
    check(worst <= 0.35, "%s photos: corners within %.3f px of cv2.cornerSubPix's" % (side, worst))
    check(len(dists) > 0 and float(np.mean(dists)) <= 0.1,
          "%s photos: mean distance to cv2.cornerSubPix's corners %.4f px" % (side, float(np.mean(dists or [1]))))
    print("%s photos: fx %.3f (OpenCV %.3f), cx %.3f (%.3f), rms %.4f (%.4f), corners within %.3f px, "
          "mean distance %.4f px (worst image %.4f)" % (side, j["fx"], K[0, 0], j["cx"], K[0, 2], j["rms_px"], rms,
                                                     worst, float(np.mean(dists or [0])), max(img_means or [0])))
# a PNG of a photo gives the JPEG's corners; a frame without the board is reported, not used
png = T.path("left03.png")
cv2.imwrite(png, cv2.imread(os.path.join(PHOTOS, "left03.jpg"), cv2.IMREAD_GRAYSCALE))
blank = T.path("blank.pgm")
with open(blank, "wb") as fh:
    fh.write(b"P5 640 480 255\n" + bytes([128]) * (640 * 480))
files = [os.path.join(PHOTOS, "left%02d.jpg" % k) for k in (1, 3, 4, 5)]
p = T.run("--pattern", "9x6", "--square-mm", "25", "--json", "--corners-out", T.path("four.csv"), *(files + [png, blank]))
j = json.loads(p.stdout) if p.returncode in (0, 3) else None
check(j is not None and [v["found"] for v in j["views"]] == [True] * 5 + [False] and "blank.pgm" in j["views"][5]["file"],
      "a PNG and a blank frame: exit %d, %s" % (p.returncode, None if j is None else [v["found"] for v in j["views"]]))
if j is not None:
    got = [l.split(",") for l in open(T.path("four.csv")).read().splitlines()[1:]]
    a = [r[2:] for r in got if r[0].endswith("left03.jpg")]
    b = [r[2:] for r in got if r[0].endswith("left03.png")]
    check(a == b and len(a) == 54, "the PNG's corners are the JPEG's")
# images of two sizes: refused, nothing written
p = T.run("--pattern", "9x6", "--square-mm", "25", "-o", out, os.path.join(PHOTOS, "left01.jpg"),
          os.path.join(PHOTOS, "left.jpg") if os.path.exists(os.path.join(PHOTOS, "left.jpg")) else blank + "x")
check(p.returncode == 2 and not os.path.exists(out + "x"), "two sizes: exit %d (%s)" % (p.returncode, p.stderr.strip()[-160:]))
small = T.path("small.pgm")
with open(small, "wb") as fh:
    fh.write(b"P5 320 240 255\n" + bytes([128]) * (320 * 240))
cam = T.path("never2.yaml")
p = T.run("--pattern", "9x6", "--square-mm", "25", "-o", cam, os.path.join(PHOTOS, "left01.jpg"), small)
check(p.returncode == 2 and "one camera, one size" in p.stderr and not os.path.exists(cam),
      "mixed sizes: exit %d (%s)" % (p.returncode, p.stderr.strip()[-160:]))
p = T.run("--pattern", "9x6", "--square-mm", "25", T.path("missing.jpg"))
check(p.returncode == 2 and "cannot open" in p.stderr, "a missing image: exit %d" % p.returncode)

# ---- rendered photos of known cameras (tests/common/board_render.py)
render_image = board_render.render


def rendered_set(seed, nv, W, H):
    r = random.Random(seed)
    f = r.uniform(0.9, 1.1) * 0.95 * W
    K = np.array([[f, 0, W / 2 + r.uniform(-8, 8)], [0, f * r.uniform(0.99, 1.01), H / 2 + r.uniform(-6, 6)], [0, 0, 1]])
    d = np.array([r.uniform(-0.3, -0.15), r.uniform(0.02, 0.1), r.uniform(-1e-3, 1e-3), r.uniform(-1e-3, 1e-3), 0.0])
    files = []
    while len(files) < nv:
        rv, tv = board_render.pose(r, (0.2, 0.55), 0.3, (30, 20), (330, 420))
        if not board_render.fits(K, d, rv, tv, W, H):
            continue
        img = render_image(K, d, rv, tv, W=W, H=H, blur=r.uniform(0.5, 1.5), noise=2.0, vig=0.3,
                           seed=seed * 100 + len(files))
        path = T.path("r%d-%02d.png" % (seed, len(files)))
        cv2.imwrite(path, img)
        files.append(path)
    return K, d, files


# per parameter, the error against the truth summed over the sets, ours
# and OpenCV's pipeline (findChessboardCorners, cornerSubPix with the same
# 11 px window, calibrateCamera) on the same rendered photos
err = {"ours": np.zeros(9), "opencv": np.zeros(9)}
mapsq = {"ours": 0.0, "opencv": 0.0}


def map_error2(K, d, Ke, de, W, H):
    """sum over a 16 x 12 grid of pixels of |pixel through the estimate -
    pixel|^2, each pixel's true ray projected through the estimated camera
    (what the intrinsics and lens are for, whatever their trade-offs)"""
    g = np.array([[(i + 0.5) * W / 16, (j + 0.5) * H / 12] for j in range(12) for i in range(16)])
    n = cv2.undistortPointsIter(g.reshape(-1, 1, 2), K, d, None, None,
                                (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 50, 1e-12)).reshape(-1, 2)
    X = np.hstack([n, np.ones((len(n), 1))])
    q, _ = cv2.projectPoints(X, np.zeros(3), np.zeros(3), Ke, de)
    return float(((q.reshape(-1, 2) - g) ** 2).sum()), len(g)
# 64 sets: the per-parameter sums of two estimators of like quality need
# them (the sums over 16 sets differ from those over 64 by up to 10 %); they
# take a minute natively and two or more under an emulator, a sanitizer or
# coverage, so only the plain double build runs them: the others run 8 sets
# (every board found, the mapped image no worse), the same code in their
# precision or instrumentation; the float path's accuracy is checked on the
# photos and the rendered corners above and below
sanitized = os.environ.get("CCAL_SANITIZE", "none") not in ("", "none")
full = not (sanitized or flt or T.wrapper or os.environ.get("CCAL_COVERAGE", "false") == "true")
nsets = 64 if full else 8
for seed in range(1, nsets + 1):
    K, d, files = rendered_set(seed, 8, 400, 300)
    p = T.run("--pattern", "9x6", "--square-mm", "25", "--json", *files)
    j = json.loads(p.stdout) if p.returncode in (0, 3) else None
    obj, img = [], []
    for f in files:
        g = cv2.imread(f, cv2.IMREAD_GRAYSCALE)
        ok, c = cv2.findChessboardCorners(g, (COLS, ROWS))
        if ok:
            obj.append(OBJ)
            img.append(cv2.cornerSubPix(g, c, (5, 5), (-1, -1),
                                        (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 0.001)))
    check(j is not None and all(v["found"] for v in j["views"]) and len(img) == len(files),
          "rendered photos %d: every board found by both (ours %s, OpenCV %d of %d)" % (
              seed, None if j is None else sum(v["found"] for v in j["views"]), len(img), len(files)))
    if j is None or len(img) < 3:
        continue
    rms, Kc, dc, _, _ = cv2.calibrateCamera(obj, img, (400, 300), None, None)
    true = np.array([K[0, 0], K[1, 1], K[0, 2], K[1, 2]] + list(d))
    err["ours"] += np.abs(np.array([j["fx"], j["fy"], j["cx"], j["cy"]] + j["dist"]) - true)
    err["opencv"] += np.abs(np.array([Kc[0, 0], Kc[1, 1], Kc[0, 2], Kc[1, 2]] + list(dc.ravel()[:5])) - true)
    Ke = np.array([[j["fx"], 0, j["cx"]], [0, j["fy"], j["cy"]], [0, 0, 1]])
    mapsq["ours"] += map_error2(K, d, Ke, np.array(j["dist"]), 400, 300)[0]
    mapsq["opencv"] += map_error2(K, d, Kc, dc.ravel()[:5], 400, 300)[0]
    print("rendered photos %d: rms %.4f (OpenCV %.4f)" % (seed, j["rms_px"], rms))
names = ["fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"]
print("rendered photos, summed |error| per parameter: " +
      ", ".join("%s %.3g (OpenCV %.3g)" % (n, a, b) for n, a, b in zip(names, err["ours"], err["opencv"])))
print("rendered photos, the image mapped through the estimate: rms %.4f px (OpenCV %.4f)" % (
    math.sqrt(mapsq["ours"] / (192 * nsets)), math.sqrt(mapsq["opencv"] / (192 * nsets))))
# every parameter's summed error no larger than OpenCV's (seen over the
# 64 sets: 5-22 % below), and the image mapped through the estimate no
# worse (seen: 1.85 px against 2.26 px)
worse = [n for n, a, b in zip(names, err["ours"], err["opencv"]) if a > b]
check(not full or not worse, "rendered photos: errors above OpenCV's for %s" % worse)
check(mapsq["ours"] <= mapsq["opencv"], "rendered photos: the image mapped through the estimate no worse than OpenCV's")

# ---- rendered corners of known cameras
rng = random.Random(20261216)


def render(K, d, nv, sigma, fisheye=False):
    views = []
    truth = []
    while len(views) < nv:
        rv = np.array([rng.uniform(0.2, 0.6) * rng.choice((-1, 1)), rng.uniform(0.2, 0.6) * rng.choice((-1, 1)),
                       rng.uniform(-0.3, 0.3)])
        R, _ = cv2.Rodrigues(rv)
        centre = np.array([rng.uniform(-40, 40), rng.uniform(-30, 30), rng.uniform(450, 700)])
        tv = centre - R @ np.array([100.0, 62.5, 0])
        if fisheye:
            p, _ = cv2.fisheye.projectPoints(OBJ.reshape(-1, 1, 3).astype(float), rv, tv, K, d)
        else:
            p, _ = cv2.projectPoints(OBJ.astype(float), rv, tv, K, d)
        p = p.reshape(-1, 2)
        if p.min() < 5 or p[:, 0].max() > 634 or p[:, 1].max() > 474:
            continue
        p = p + np.array([[rng.gauss(0, sigma), rng.gauss(0, sigma)] for _ in range(len(p))])
        views.append(("r%02d" % len(views), [(i, float(a), float(b)) for i, (a, b) in enumerate(p)]))
        truth.append((rv, tv))
    return views, truth


worse, apart = 0, 0.0
for trial in range(20):
    K = np.array([[rng.uniform(500, 800), 0, rng.uniform(300, 340)], [0, 0, rng.uniform(220, 260)], [0, 0, 1]])
    K[1, 1] = K[0, 0] * rng.uniform(0.98, 1.02)
    d = np.array([rng.uniform(-0.3, -0.1), rng.uniform(0, 0.1), rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3),
                  0.0])
    views, _ = render(K, d, rng.randint(8, 12), 0.3)
    path = T.path("render.csv")
    write_corners(path, views)
    obj, img = cv_arrays(views)
    rms, Kc, dc, _, _ = cv2.calibrateCamera(obj, img, (640, 480), None, None)
    p, j = calibrate(path)
    check(j is not None, "render %d: calibrated (exit %d)" % (trial, p.returncode))
    if j is None:
        continue
    ours = [j["fx"], j["fy"], j["cx"], j["cy"]] + j["dist"]
    theirs = [Kc[0, 0], Kc[1, 1], Kc[0, 2], Kc[1, 2]] + list(dc.ravel()[:5])
    true = [K[0, 0], K[1, 1], K[0, 2], K[1, 2]] + list(d)
    sig = [j["sigma"][k] for k in ("fx", "fy", "cx", "cy")] + j["sigma"]["dist"]
    for k, (a, b, t, sg) in enumerate(zip(ours, theirs, true, sig)):
        # both stop at the same minimum to their own convergence tests: no
        # larger an error than OpenCV's beyond 1e-3 sigma (float: 0.05 sigma)
        ea, eb = abs(a - t), abs(b - t)
        apart = max(apart, abs(a - b) / sg)
        if ea > eb + (5e-2 if flt else 1e-3) * sg:
            worse += 1
            print("render %d parameter %d: error %.4g, OpenCV's %.4g (sigma %.3g)" % (trial, k, ea, eb, sg))
print("rendered cameras: ours and OpenCV's at most %.2g sigma apart" % apart)
check(worse == 0, "rendered cameras: %d parameters with a larger error than OpenCV's" % worse)

# ---- a fisheye lens against cv2.fisheye.calibrate
K = np.array([[420.0, 0, 322.0], [0, 424.0, 238.0], [0, 0, 1]])
d = np.array([0.05, -0.02, 0.01, -0.004])
views, _ = render(K, d, 10, 0.3, fisheye=True)
path = T.path("fisheye.csv")
write_corners(path, views)
obj, img = cv_arrays(views)
obj = [o.reshape(-1, 1, 3).astype(np.float64) for o in obj]
img = [i.astype(np.float64) for i in img]
rms, Kf, df, _, _ = cv2.fisheye.calibrate(obj, img, (640, 480), None, None,
                                          flags=cv2.fisheye.CALIB_RECOMPUTE_EXTRINSIC | cv2.fisheye.CALIB_FIX_SKEW,
                                          criteria=(cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, 200, 1e-12))
p, j = calibrate(path, "--fisheye")
check(j is not None and j["model"] == "fisheye", "fisheye: calibrated (exit %d: %s)" % (p.returncode, p.stderr.strip()))
if j is not None:
    # the same minimum: within 1e-3 sigma (float 0.05 sigma)
    for key, ref, t in (("fx", Kf[0, 0], K[0, 0]), ("fy", Kf[1, 1], K[1, 1]), ("cx", Kf[0, 2], K[0, 2]),
                        ("cy", Kf[1, 2], K[1, 2])):
        check(abs(j[key] - ref) <= (5e-2 if flt else 1e-3) * j["sigma"][key],
              "fisheye: %s %.6f, OpenCV %.6f (truth %g)" % (key, j[key], ref, t))
    for k in range(4):
        check(abs(j["dist"][k] - df.ravel()[k]) <= (5e-2 if flt else 1e-3) * j["sigma"]["dist"][k],
              "fisheye: k%d %.6g, OpenCV %.6g" % (k + 1, j["dist"][k], df.ravel()[k]))
    print("fisheye: fx %.4f (OpenCV %.4f), dist %s (OpenCV %s), rms %.4f" % (j["fx"], Kf[0, 0], j["dist"], df.ravel(),
                                                                       j["rms_px"]))

# ---- bad input
K = np.array([[600.0, 0, 320], [0, 603, 240], [0, 0, 1]])
d = np.array([-0.2, 0.05, 0, 0, 0])
views, truth = render(K, d, 8, 0.2)
out = T.path("never.yaml")
path = T.path("two.csv")
write_corners(path, views[:2])
p, _ = calibrate(path, "-o", out)
check(p.returncode == 1 and "2 views" in p.stderr and not os.path.exists(out), "two views: exit %d (%s)" % (
    p.returncode, p.stderr.strip()))
# one orientation: the board moved, not turned
rv, tv = truth[0]
par = []
for k in range(6):
    q, _ = cv2.projectPoints(OBJ.astype(float), rv, tv + np.array([10.0 * k, -5.0 * k, 20.0 * k]), K, d)
    q = q.reshape(-1, 2) + np.array([[rng.gauss(0, 0.2), rng.gauss(0, 0.2)] for _ in range(len(q))])
    par.append(("p%d" % k, [(i, float(a), float(b)) for i, (a, b) in enumerate(q)]))
path = T.path("parallel.csv")
write_corners(path, par)
p, _ = calibrate(path, "-o", out)
check(p.returncode == 1 and "degenerate" in p.stderr and not os.path.exists(out),
      "parallel views: exit %d (%s)" % (p.returncode, p.stderr.strip()))
# two rows swapped in view 3
bad = [(lab, list(pts)) for lab, pts in views]
lab, pts = bad[3]
row2 = [(c, u, v) for c, u, v in pts if c // COLS == 2]
row3 = [(c, u, v) for c, u, v in pts if c // COLS == 3]
swapped = {c: (u, v) for (c, _, _), (_, u, v) in zip(row2 + row3, row3 + row2)}
bad[3] = (lab, [(c,) + swapped.get(c, (u, v)) for c, u, v in pts])
path = T.path("swapped.csv")
write_corners(path, bad)
p, j = calibrate(path)
check(p.returncode == 3 and j is not None and [v["flagged"] for v in j["views"]] == [k == 3 for k in range(8)]
      and "do not fit" in p.stderr, "swapped rows: exit %d, flags %s" % (
          p.returncode, None if j is None else [v["flagged"] for v in j["views"]]))
# --drop-flagged: that view out, the result the fit of the other seven
p, j = calibrate(path, "--drop-flagged")
path7 = T.path("seven.csv")
write_corners(path7, [v for k, v in enumerate(bad) if k != 3])
p7, j7 = calibrate(path7)
check(p.returncode == 0 and j is not None and [dv["file"] for dv in j["dropped"]] == [bad[3][0]] and
      len(j["views"]) == 7 and j7 is not None and all(abs(j[k] - j7[k]) <= 1e-9 * abs(j7[k]) for k in ("fx", "fy", "cx", "cy")),
      "--drop-flagged: exit %d, dropped %s" % (p.returncode, None if j is None else j["dropped"]))
# malformed files
for name, text, what in (("rep.csv", "view,corner,u,v\na,0,1,2\na,0,3,4\n", "repeated"),
                         ("range.csv", "view,corner,u,v\na,54,1,2\n", "54"),
                         ("col.csv", "view,corner,u\na,0,1\n", "no column 'v'")):
    path = T.path(name)
    with open(path, "w") as fh:
        fh.write(text)
    p, _ = calibrate(path)
    check(p.returncode == 2 and what in p.stderr and ("%s:" % path) in p.stderr,
          "%s: exit %d (%s)" % (name, p.returncode, p.stderr.strip()))
p = T.run("--pattern", "9x6", "--square-mm", "25", "--size", "640x480", "--corners", path,
          os.path.join(PHOTOS, "left01.jpg"))
check(p.returncode == 2 and "either images or --corners" in p.stderr,
      "images and --corners both: exit %d (%s)" % (p.returncode, p.stderr.strip()))
p = T.run("--help")
check(p.returncode == 0 and "usage: ccal-calibrate" in p.stdout, "--help")
# the picture
path = T.path("good.csv")
write_corners(path, views)
svg = T.path("cal.svg")
p, j = calibrate(path, "--svg", svg)
check(p.returncode == 0 and os.path.getsize(svg) > 1000, "--svg: exit %d" % p.returncode)
T.finish()
