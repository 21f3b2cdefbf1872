# SPDX-License-Identifier: MIT
"""Chessboard photos of a known camera, for the host tests that compare
with OpenCV (test-ccal-calibrate.py, test-ccal-chessboard.py): a board of
(cols + 1) x (rows + 1) squares of sq mm (dark 25, light 235, the square
at the origin dark) on a light margin one square wide, 128 beyond, seen
through OpenCV's radtan lens (K, d) from pose (rv, tv); 16 samples a pixel
where a square's edge or corner crosses it, vignetting, a Gaussian blur,
Gaussian noise. Pixel centres at integers (OpenCV's convention).
Uses numpy and cv2 (the caller's, from peer.require)."""
import numpy as np
import cv2

RAYS = {}


def render(K, d, rv, tv, W=640, H=480, sq=25.0, cols=9, rows=6, blur=1.0, noise=2.0, vig=0.3, seed=0):
    rng = np.random.default_rng(seed)
    k = np.arange(16)
    ox = ((k + 0.5) / 16 - 0.5).astype(np.float32); oy = (((5 * k + 3) % 16 + 0.5) / 16 - 0.5).astype(np.float32)
    xs, ys = np.meshgrid(np.arange(W, dtype=np.float64), np.arange(H, dtype=np.float64))
    key = (np.asarray(K, float).tobytes(), np.asarray(d, float).tobytes(), W, H)
    if key not in RAYS: # every pixel's normalised ray, once per camera (a set's 8 views share it)
        pts = np.stack([xs.ravel(), ys.ravel()], axis=1).reshape(-1, 1, 2)
        RAYS.clear()
        RAYS[key] = cv2.undistortPointsIter(pts, K, d, None, None,
                                            (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 50, 1e-12)).reshape(-1, 2)
    n = RAYS[key]
    R, _ = cv2.Rodrigues(np.asarray(rv, float))
    ray = np.stack([n[:, 0], n[:, 1], np.ones(len(n))], axis=1) @ R
    C = -R.T @ np.asarray(tv, float)
    s = -C[2] / ray[:, 2]
    X = (C[0] + s * ray[:, 0]).reshape(H, W); Y = (C[1] + s * ray[:, 1]).reshape(H, W)
    front = (s > 0).reshape(H, W)
    # the board point of each sample by the map's local Jacobian (its
    # second-order error ~1e-4 of a pixel's footprint); 16 samples only
    # where the pixel or one of its 8 neighbours sees another grey at its
    # centre (a square's edge or corner within the footprint), else the
    # centre's grey
    bw, bh = (cols + 1) * sq, (rows + 1) * sq

    def grey(Xq, Yq):
        qi = np.floor(Xq / sq); qj = np.floor(Yq / sq)
        inb = (qi >= 0) & (qi <= cols) & (qj >= 0) & (qj <= rows)
        inm = (qi >= -1) & (qi <= cols + 1) & (qj >= -1) & (qj <= rows + 1)
        return np.where(inb & (((qi + qj) % 2) == 0), 25.0, np.where(inm, 235.0, 128.0))
    img = grey(X, Y)
    pad = np.pad(img, 1, mode="edge")
    mixed = np.zeros((H, W), bool)
    for dy in (0, 1, 2):
        for dx in (0, 1, 2):
            mixed |= pad[dy:dy + H, dx:dx + W] != img
    m = mixed.ravel()
    Xu, Xv = np.gradient(X, axis=1).ravel()[m], np.gradient(X, axis=0).ravel()[m]
    Yu, Yv = np.gradient(Y, axis=1).ravel()[m], np.gradient(Y, axis=0).ravel()[m]
    Xs = X.ravel()[m][:, None] + Xu[:, None] * ox + Xv[:, None] * oy
    Ys = Y.ravel()[m][:, None] + Yu[:, None] * ox + Yv[:, None] * oy
    img = img.ravel()
    img[m] = grey(Xs, Ys).mean(axis=1)
    img = img.reshape(H, W)
    img[~front] = 128.0
    r2 = ((xs - W / 2) ** 2 + (ys - H / 2) ** 2) / (W / 2) ** 2
    img = img * (1 - vig * r2)
    if blur > 0:
        img = cv2.GaussianBlur(img, (0, 0), blur)
    img = img + rng.normal(0, noise, img.shape)
    return np.clip(np.round(img), 0, 255).astype(np.uint8)


def corners(K, d, rv, tv, sq=25.0, cols=9, rows=6):
    """the inner corners' true pixels, row-major from the one nearest the
    board's origin (cols x rows, 2)"""
    obj = np.array([[(i + 1) * sq, (j + 1) * sq, 0.0] for j in range(rows) for i in range(cols)])
    p, _ = cv2.projectPoints(obj, np.asarray(rv, float), np.asarray(tv, float), K, d)
    return p.reshape(-1, 2)


def pose(r, tilt, roll, xy, z, sq=25.0, cols=9, rows=6):
    """a random pose (rv, tv) from random.Random r: tilted tilt[0]..tilt[1]
    rad either way about x and y, rolled within +-roll, the board's centre
    at x, y within +-xy[0], +-xy[1] and z in z[0]..z[1] (mm)"""
    rv = np.array([r.uniform(*tilt) * r.choice((-1, 1)), r.uniform(*tilt) * r.choice((-1, 1)), r.uniform(-roll, roll)])
    R, _ = cv2.Rodrigues(rv)
    centre = np.array([0.5 * (cols + 1) * sq, 0.5 * (rows + 1) * sq, 0.0])
    tv = np.array([r.uniform(-xy[0], xy[0]), r.uniform(-xy[1], xy[1]), r.uniform(*z)]) - R @ centre
    return rv, tv


def fits(K, d, rv, tv, W, H, sq=25.0, cols=9, rows=6):
    """the board and its margin inside the frame, 4 px clear of its edges"""
    e = [-sq, (cols + 2) * sq]
    f = [-sq, (rows + 2) * sq]
    q, _ = cv2.projectPoints(np.array([[x, y, 0.0] for x in e for y in f]), np.asarray(rv, float),
                             np.asarray(tv, float), K, d)
    q = q.reshape(-1, 2)
    return q.min() >= 4 and q[:, 0].max() <= W - 5 and q[:, 1].max() <= H - 5
