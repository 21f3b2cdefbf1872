#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""ccal-chessboard --circles / --acircles against OpenCV itself (Debian's
python3-opencv: cv2.findCirclesGrid) on the same images.

  - Rendered here with a known truth: symmetric 7 x 5 and 6 x 4 grids and
    asymmetric 4 x 11 (OpenCV's pattern), 5 x 7 and 4 x 6 grids, seen
    through a perspective (tilts to about 35 deg, turned every way), blurred
    (Gaussian, sigma 0.5-1.5 px), with noise and vignetting; 4 x 4 samples
    a pixel. Found wherever OpenCV finds the grid, in OpenCV's order where
    that order is the pattern's own (asymmetric grids of odd rows) or the
    image's (symmetric grids: rows to the right): each centre within 0.3 px
    of OpenCV's, the mean at most 0.1 px; an asymmetric grid of even rows
    (one of two orders; OpenCV's may be mirrored) as a set, and reported
    symmetric. Against the truth, the mean and worst error no worse than
    OpenCV's (0.02 px and 0.05 px of slack for the rounding of the two).
  - Real: OpenCV's printed asymmetric pattern (opencv-doc's
    acircles_pattern.png, 4 x 11), scaled to a quarter and a third, and the
    half-size one warped in perspective: the same order as OpenCV's, every
    centre within 0.3 px.
  - Forms and statuses: the CSV carries the JSON's centres; "target" names
    the grid; a frame without the grid (exit 1); --circles with --acircles,
    a pattern above the detector's limit (exit 2).
Usage: test-ccal-circles.py CCAL_CHESSBOARD"""
import json, math, os, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import peer
cv2, np = peer.require("cv2", "numpy")
from tooltest import ToolTest

T = ToolTest(sys.argv[1], "ccal-circles-", timeout=300)
check = T.check
PATTERN = "/usr/share/doc/opencv-doc/opencv4/html/acircles_pattern.png"
if not os.path.exists(PATTERN):
    sys.exit("test-ccal-circles: %s missing (Debian's opencv-doc; scripts/deps.sh test)" % PATTERN)
W, H, SS = 640, 480, 4


def board_points(cols, rows, asym, s):
    """OpenCV's object points: (2 j + i % 2) s for an asymmetric grid"""
    return np.array([[((2 * j + i % 2) if asym else j) * s, i * s] for i in range(rows) for j in range(cols)], float)


def homography(pts, ang, tilt_x, tilt_y, scale):
    """the board centred, turned by ang, tilted about the image's axes (a
    pinhole of f = 700 px at 0.5 m per unit of scale), in the frame's middle"""
    c = pts.mean(axis=0)
    a, tx, ty = math.radians(ang), math.radians(tilt_x), math.radians(tilt_y)
    Rz = np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
    Rx = np.array([[1, 0, 0], [0, math.cos(tx), -math.sin(tx)], [0, math.sin(tx), math.cos(tx)]])
    Ry = np.array([[math.cos(ty), 0, math.sin(ty)], [0, 1, 0], [-math.sin(ty), 0, math.cos(ty)]])
    R = Ry @ Rx @ Rz
    f, d = 700.0, 700.0 / scale
    K = np.array([[f, 0, (W - 1) / 2], [0, f, (H - 1) / 2], [0, 0, 1]])
    Tr = np.array([[1, 0, -c[0]], [0, 1, -c[1]], [0, 0, 1]])
    M = K @ np.column_stack([R[:, 0], R[:, 1], [0, 0, d]]) @ Tr
    return M / M[2, 2]


def apply(M, p):
    q = np.column_stack([p, np.ones(len(p))]) @ M.T
    return q[:, :2] / q[:, 2:]


def render(cols, rows, asym, s, rad, M, blur, noise, vignette, seed):
    """dark circles (30) on a white card (225) two steps beyond the grid, on
    grey (120); pixel centres at integers; only the card's box in the frame
    is sampled (SS x SS a pixel), the rest is the grey"""
    pts = board_points(cols, rows, asym, s)
    lo, hi = pts.min(axis=0) - 2 * s, pts.max(axis=0) + 2 * s
    card = apply(M, np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]]))
    x0, y0 = [max(0, int(math.floor(c)) - 2) for c in card.min(axis=0)]
    x1, y1 = min(W, int(math.ceil(card[:, 0].max())) + 3), min(H, int(math.ceil(card[:, 1].max())) + 3)
    ys, xs = np.mgrid[y0 * SS:y1 * SS, x0 * SS:x1 * SS]
    u, v = (xs + 0.5) / SS - 0.5, (ys + 0.5) / SS - 0.5
    q = np.stack([u.ravel(), v.ravel(), np.ones(u.size)]) .T @ np.linalg.inv(M).T
    X, Y = q[:, 0] / q[:, 2], q[:, 1] / q[:, 2]
    g = np.where((X >= lo[0]) & (X <= hi[0]) & (Y >= lo[1]) & (Y <= hi[1]), 225.0, 120.0)
    # the nearest circle: its row, then its place in the row
    i = np.clip(np.round(Y / s), 0, rows - 1)
    for di in (-1, 0, 1):
        ii = np.clip(i + di, 0, rows - 1)
        off = ii % 2 if asym else 0
        jj = np.clip(np.round((X / s - off) / (2 if asym else 1)), 0, cols - 1)
        cx = ((2 * jj + off) if asym else jj) * s
        g = np.where((X - cx) ** 2 + (Y - ii * s) ** 2 < rad * rad, 30.0, g)
    img = np.full((H, W), 120.0)
    img[y0:y1, x0:x1] = g.reshape(y1 - y0, SS, x1 - x0, SS).mean(axis=(1, 3))
    img = cv2.GaussianBlur(img, (0, 0), blur)
    yy, xx = np.mgrid[0:H, 0:W]
    r2 = ((xx - W / 2) ** 2 + (yy - H / 2) ** 2) / (W / 2) ** 2
    img = img * (1 - vignette * r2)
    img = img + np.random.default_rng(seed).normal(0, noise, img.shape)
    return np.clip(np.round(img), 0, 255).astype(np.uint8), apply(M, pts)


def ours(files, cols, rows, asym):
    p = T.run("--pattern", "%dx%d" % (cols, rows), "--acircles" if asym else "--circles", "--json", *files)
    j = json.loads(p.stdout) if p.returncode in (0, 1) else None
    check(j is not None and j["target"] == ("acircles" if asym else "circles") and len(j["images"]) == len(files),
          "%dx%d %s: exit %d %s" % (cols, rows, "acircles" if asym else "circles", p.returncode, p.stderr[-200:]))
    return j["images"] if j is not None else [{"found": False}] * len(files)


def opencv(path, cols, rows, asym):
    g = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
    flag = cv2.CALIB_CB_ASYMMETRIC_GRID if asym else cv2.CALIB_CB_SYMMETRIC_GRID
    ok, c = cv2.findCirclesGrid(g, (cols, rows), flags=flag)
    return c.reshape(-1, 2) if ok else None


def nearest_err(found, truth):
    """each found centre's distance to the nearest true one"""
    return np.min(np.linalg.norm(found[:, None, :] - truth[None, :, :], axis=2), axis=1)


# (cols, rows, asym, step, radius, views: (turn, tilt x, tilt y, scale, blur))
GRIDS = [
    (7, 5, 0, 30.0, 9.0, [(0, 0, 0, 1.0, 0.5), (20, 25, 0, 1.0, 1.0), (-30, 0, 30, 0.9, 1.5),
                          (180, 15, -20, 1.1, 1.0), (160, -30, 10, 0.9, 0.7), (10, 35, 15, 0.8, 1.2)]),
    (6, 4, 0, 30.0, 10.0, [(5, 10, 10, 1.1, 0.8), (-170, -20, 25, 1.0, 1.3), (30, 30, -15, 0.9, 0.6)]),
    (4, 11, 1, 15.0, 5.0, [(0, 0, 0, 1.0, 0.5), (90, 20, 10, 1.0, 1.0), (200, -25, 0, 1.0, 1.5),
                           (-60, 10, 30, 0.9, 0.8), (135, 30, -20, 0.9, 1.2), (-100, -15, -25, 1.0, 0.7)]),
    (5, 7, 1, 15.0, 5.5, [(15, 15, 15, 1.1, 1.0), (250, -20, 20, 1.0, 0.6), (-20, 30, 0, 1.0, 1.4)]),
    (4, 6, 1, 15.0, 5.0, [(0, 10, 0, 1.1, 0.8), (170, -20, 15, 1.1, 1.2), (80, 25, 25, 1.0, 1.0)]),
]
seed = 1
for cols, rows, asym, s, rad, views in GRIDS:
    files, truths = [], []
    for k, (ang, tx, ty, sc, blur) in enumerate(views):
        M = homography(board_points(cols, rows, asym, s), ang, tx, ty, sc * 40.0 / (s * (2 if asym else 1)) / 1.35)
        img, truth = render(cols, rows, asym, s, rad, M, blur, 3.0, 0.3, seed)
        seed += 1
        f = T.path("grid-%dx%d-%d-%d.png" % (cols, rows, asym, k))
        cv2.imwrite(f, img)
        files.append(f)
        truths.append(truth)
    res = ours(files, cols, rows, asym)
    name = "%dx%d %s" % (cols, rows, "asymmetric" if asym else "symmetric")
    e_us, e_cv, same, ncv = [], [], [], 0
    for f, im, truth in zip(files, res, truths):
        c = opencv(f, cols, rows, asym)
        ncv += c is not None
        check(im["found"] or c is None, "%s %s: found where OpenCV finds it" % (name, os.path.basename(f)))
        if not im["found"]:
            continue
        mine = np.array(im["corners"], float)
        e_us.extend(nearest_err(mine, truth))
        if c is None:
            continue
        e_cv.extend(nearest_err(c, truth))
        if asym and rows % 2 == 0:
            check(im["symmetric"] is True, "%s: reported symmetric" % name)
            same.extend(nearest_err(mine, c))
        else:
            check(im["symmetric"] is (not asym), "%s: symmetric %s" % (name, im["symmetric"]))
            same.extend(np.linalg.norm(mine - c, axis=1))
    check(len(same) > 0 and max(same) <= 0.3 and float(np.mean(same)) <= 0.1,
          "%s: OpenCV's order, within %.3f px (mean %.4f) of its centres" %
          (name, max(same) if same else -1, float(np.mean(same)) if same else -1))
    mu, mc = float(np.mean(e_us)) if e_us else 9, float(np.mean(e_cv)) if e_cv else 0
    wu, wc = max(e_us) if e_us else 9, max(e_cv) if e_cv else 0
    check(mu <= mc + 0.02 and wu <= wc + 0.05,
          "%s against the truth: mean %.4f px (OpenCV %.4f), worst %.3f (OpenCV %.3f)" % (name, mu, mc, wu, wc))
    print("%s: %d views, OpenCV found %d; from OpenCV's centres worst %.3f mean %.4f px; against the truth "
          "ours mean %.4f worst %.3f, OpenCV's mean %.4f worst %.3f" %
          (name, len(files), ncv, max(same) if same else -1, float(np.mean(same)) if same else -1, mu, wu, mc, wc))

# OpenCV's printed pattern: scaled, and warped in perspective
src = cv2.imread(PATTERN, cv2.IMREAD_GRAYSCALE)
files = []
for sc in (0.25, 0.35):
    f = T.path("acircles-%d.png" % int(sc * 100))
    cv2.imwrite(f, cv2.resize(src, None, fx=sc, fy=sc, interpolation=cv2.INTER_AREA))
    files.append(f)
half = cv2.resize(src, None, fx=0.5, fy=0.5, interpolation=cv2.INTER_AREA)
h, w = half.shape
quad = np.float32([[0, 0], [w, 0], [w, h], [0, h]])
to = np.float32([[60, 40], [600, 90], [560, 440], [90, 400]])
f = T.path("acircles-warped.png")
cv2.imwrite(f, cv2.warpPerspective(half, cv2.getPerspectiveTransform(quad, to), (640, 480), borderValue=255))
files.append(f)
res = ours(files, 4, 11, 1)
for f, im in zip(files, res):
    c = opencv(f, 4, 11, 1)
    check(c is not None, "%s: OpenCV finds the printed pattern" % os.path.basename(f))
    check(im["found"], "%s: found" % os.path.basename(f))
    if c is not None and im["found"]:
        d = np.linalg.norm(np.array(im["corners"]) - c, axis=1)
        check(d.max() <= 0.3 and im["symmetric"] is False,
              "%s: OpenCV's order, worst %.3f px from its centres" % (os.path.basename(f), d.max()))
        print("%s: worst %.3f mean %.4f px from OpenCV's centres" % (os.path.basename(f), d.max(), d.mean()))

# forms and statuses
pj = T.run("--pattern", "4x11", "--acircles", "--json", files[0])
pc = T.run("--pattern", "4x11", "--acircles", files[0])
if pj.returncode == 0 and pc.returncode == 0:
    js = json.loads(pj.stdout)["images"][0]["corners"]
    rows = [l.split(",") for l in pc.stdout.splitlines()[1:]]
    check(len(rows) == 44 and all(abs(float(r[2]) - js[int(r[1])][0]) + abs(float(r[3]) - js[int(r[1])][1]) < 2e-6
                                  for r in rows), "CSV: the JSON's 44 centres")
else:
    check(False, "CSV and JSON: exit %d, %d" % (pj.returncode, pc.returncode))
blank = T.path("blank.pgm")
with open(blank, "wb") as fh:
    fh.write(b"P5 320 240 255\n" + bytes([200]) * (320 * 240))
p = T.run("--pattern", "4x11", "--acircles", "--json", files[0], blank)
j = json.loads(p.stdout) if p.returncode == 1 else None
check(j is not None and [i["found"] for i in j["images"]] == [True, False] and "no 4x11 circle grid" in p.stderr,
      "a frame without the grid: exit 1 (exit %d %s)" % (p.returncode, p.stderr[-200:]))
svg = T.path("grid.svg")
p = T.run("--pattern", "4x11", "--acircles", "--svg", svg, files[0])
check(p.returncode == 0 and os.path.getsize(svg) > 1000 and "4 x 11 circles" in open(svg).read(),
      "--svg: the frame with its centres (exit %d)" % p.returncode)
for args, what in ((["--pattern", "4x11", "--circles", "--acircles", blank], "exclude each other"),
                   (["--pattern", "9x9", "--circles", blank], "the detector's limit")):
    p = T.run(*args)
    check(p.returncode == 2 and what in p.stderr and p.stdout == "",
          "%s: exit 2 with '%s' (exit %d: %s)" % (" ".join(args[:3]), what, p.returncode, p.stderr[:120]))
T.finish()
