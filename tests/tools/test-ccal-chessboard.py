#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""ccal-chessboard against OpenCV itself (Debian's python3-opencv) on
opencv-doc's chessboard photos, and its output forms and statuses.

  - The left*.jpg and right*.jpg photos (9 x 6 inner corners, 640 x 480):
    the board found in every photo where cv2.findChessboardCorners finds
    it, in OpenCV's order (each corner within 0.35 px of
    cv2.findChessboardCorners + cv2.cornerSubPix with the same window,
    winSize (5, 5); a corner of another order would be a square, ~25 px,
    away), and the mean distance over each side's corners at most 0.1 px;
    --win 3 against cornerSubPix's winSize (3, 3) the same.
  - Rendered photos of known cameras (tests/common/board_render.py: 16
    views at 640 x 480, a radtan lens, squares of 15-45 px, blur 0.5-1.5
    px, noise, vignetting): every board OpenCV finds is found, and against
    the truth the mean and the worst corner error are no worse than those
    of cv2.findChessboardCorners + cv2.cornerSubPix (winSize (5, 5), the
    same window) on the same images.
  - The forms: the CSV (view,corner,u,v) carries the JSON's corners (to its
    6 decimals) and is what ccal-calibrate --corners reads (the same
    calibration as from the images); '-' reads standard input.
  - A board that looks the same turned half round (8 x 6 inner corners:
    9 x 7 squares, both odd), drawn here: found, reported symmetric, corner
    0 the one nearest the image's origin, every corner within 0.1 px of its
    drawn position.
  - Statuses: a frame without the board (exit 1, found false, its lattice
    count, corners []), a missing file, a pattern below 3 x 3 or above the
    detector's limit, --win outside 1..15, no image (exit 2).
Usage: test-ccal-chessboard.py CCAL_CHESSBOARD [CCAL_CALIBRATE]"""
import json, os, random, subprocess, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import peer
cv2, np = peer.require("cv2", "numpy")
import board_render
from tooltest import ToolTest

T = ToolTest(sys.argv[1], "ccal-chessboard-", timeout=300)
check = T.check
calibrate = sys.argv[2] if len(sys.argv) > 2 else None
PHOTOS = "/usr/share/doc/opencv-doc/examples/data"
if not os.path.exists(os.path.join(PHOTOS, "left01.jpg")):
    sys.exit("test-ccal-chessboard: %s/left01.jpg missing (Debian's opencv-doc; scripts/deps.sh test)" % PHOTOS)
CRIT = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 0.001)

p = T.run("--help")
check(p.returncode == 0 and p.stdout.startswith("usage: ccal-chessboard"), "--help: exit %d" % p.returncode)

for side in ("left", "right"):
    files = [os.path.join(PHOTOS, "%s%02d.jpg" % (side, k)) for k in range(1, 15)
             if os.path.exists(os.path.join(PHOTOS, "%s%02d.jpg" % (side, k)))]
    for win in (5, 3):
        p = T.run("--pattern", "9x6", "--json", "--win", str(win), *files)
        j = json.loads(p.stdout) if p.returncode in (0, 1) else None
        check(j is not None and j["pattern"] == [9, 6] and len(j["images"]) == len(files),
              "%s photos, win %d: exit %d %s" % (side, win, p.returncode, p.stderr[-200:]))
        if j is None:
            continue
        dists, worst = [], 0.0
        for f, im in zip(files, j["images"]):
            g = cv2.imread(f, cv2.IMREAD_GRAYSCALE)
            ok, c = cv2.findChessboardCorners(g, (9, 6))
            check(im["file"] == f and im["width"] == 640 and im["height"] == 480, "%s: file and size" % f)
            check(im["found"] or not ok, "%s: found where OpenCV finds it" % f)
            if not (ok and im["found"]):
                continue
            c = cv2.cornerSubPix(g, c, (win, win), (-1, -1), CRIT).reshape(-1, 2)
            mine = np.array(im["corners"], float)
            check(mine.shape == (54, 2) and im["lattice"] == 54 and im["symmetric"] is False,
                  "%s: 54 corners, not symmetric" % f)
            if mine.shape == (54, 2):
                d = np.linalg.norm(mine - c, axis=1)
                worst = max(worst, float(d.max()))
                dists.extend(d)
        mean = float(np.mean(dists)) if dists else 1.0
        check(worst <= 0.35 and mean <= 0.1, "%s photos, win %d: worst %.3f px, mean %.4f px from cornerSubPix's"
              % (side, win, worst, mean))
        print("%s photos, win %d: %d corners, worst %.3f px, mean %.4f px from cv2.cornerSubPix's"
              % (side, win, len(dists), worst, mean))

# rendered photos of known cameras (tests/common/board_render.py): 16 views
# at 640 x 480 through a radtan lens, squares of 15-45 px, blur 0.5-1.5 px,
# noise, vignetting; against the truth, ours and OpenCV's
# findChessboardCorners + cornerSubPix (winSize (5, 5): the same 11 px
# window), each board compared in whichever of its two orders is nearer
rng = random.Random(20261217)
errs = {"ours": [], "opencv": []}
found = {"ours": 0, "opencv": 0}
files, truths = [], []
while len(files) < 16:
    W, H = 640, 480
    f = rng.uniform(0.9, 1.1) * 0.95 * W
    K = np.array([[f, 0, W / 2 + rng.uniform(-12, 12)], [0, f * rng.uniform(0.99, 1.01), H / 2 + rng.uniform(-9, 9)],
                  [0, 0, 1]])
    d = np.array([rng.uniform(-0.3, -0.1), rng.uniform(0.0, 0.1), rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3),
                  0.0])
    rv, tv = board_render.pose(rng, (0.1, 0.6), 0.5, (40, 30), (340, 900))
    if not board_render.fits(K, d, rv, tv, W, H):
        continue
    img = board_render.render(K, d, rv, tv, W=W, H=H, blur=rng.uniform(0.5, 1.5), noise=2.0, vig=0.3,
                              seed=len(files) + 1)
    path = T.path("rendered-%02d.png" % len(files))
    cv2.imwrite(path, img)
    files.append(path)
    truths.append(board_render.corners(K, d, rv, tv))


def to_truth(c, t):
    """distances of corners c to truth t in the nearer of the two orders"""
    a, b = np.linalg.norm(c - t, axis=1), np.linalg.norm(c[::-1] - t, axis=1)
    return a if a.mean() <= b.mean() else b


p = T.run("--pattern", "9x6", "--json", *files)
j = json.loads(p.stdout) if p.returncode in (0, 1) else None
check(j is not None and len(j["images"]) == len(files), "rendered: exit %d %s" % (p.returncode, p.stderr[-200:]))
for k, (path, t) in enumerate(zip(files, truths)):
    g = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
    ok, c = cv2.findChessboardCorners(g, (9, 6))
    im = j["images"][k] if j is not None else {"found": False}
    check(im["found"] or not ok, "rendered %d: found where OpenCV finds it" % k)
    if ok:
        found["opencv"] += 1
        errs["opencv"].append(to_truth(cv2.cornerSubPix(g, c, (5, 5), (-1, -1), CRIT).reshape(-1, 2), t))
    if im["found"]:
        found["ours"] += 1
        errs["ours"].append(to_truth(np.array(im["corners"], float), t))
stat = {}
for who in ("ours", "opencv"):
    e = np.concatenate(errs[who]) if errs[who] else np.array([9.0])
    stat[who] = (float(e.mean()), float(e.max()))
print("rendered photos: found %d (OpenCV %d) of %d; against the truth mean %.4f px, worst %.4f px "
      "(OpenCV's mean %.4f, worst %.4f)" % (found["ours"], found["opencv"], len(files), stat["ours"][0],
                                             stat["ours"][1], stat["opencv"][0], stat["opencv"][1]))
check(found["ours"] >= found["opencv"] and stat["ours"][0] <= stat["opencv"][0] and
      stat["ours"][1] <= stat["opencv"][1],
      "rendered photos: mean and worst error no worse than OpenCV's (%s)" % (stat,))

# the CSV carries the JSON's corners and is what ccal-calibrate --corners reads
files = [os.path.join(PHOTOS, "left%02d.jpg" % k) for k in (1, 2, 3, 4, 5, 6)]
pj = T.run("--pattern", "9x6", "--json", *files)
pc = T.run("--pattern", "9x6", *files)
check(pj.returncode == 0 and pc.returncode == 0, "CSV and JSON: exit %d, %d" % (pj.returncode, pc.returncode))
if pj.returncode == 0 and pc.returncode == 0:
    lines = pc.stdout.splitlines()
    check(lines[0] == "view,corner,u,v" and len(lines) == 1 + 54 * len(files), "CSV: header and 54 rows an image")
    js = json.loads(pj.stdout)
    rows = [l.split(",") for l in lines[1:]]
    err = max(abs(float(r[2]) - js["images"][files.index(r[0])]["corners"][int(r[1])][0]) +
              abs(float(r[3]) - js["images"][files.index(r[0])]["corners"][int(r[1])][1]) for r in rows)
    check(err <= 2e-6, "CSV: the JSON's corners to 1e-6 px (%.2g)" % err)
    if calibrate is not None:
        csv = T.path("corners.csv")
        with open(csv, "w") as fh:
            fh.write(pc.stdout)
        wrap = T.wrapper + [calibrate]
        a = subprocess.run(wrap + ["--pattern", "9x6", "--square-mm", "25", "--json", *files],
                           capture_output=True, text=True, timeout=300)
        b = subprocess.run(wrap + ["--pattern", "9x6", "--square-mm", "25", "--json", "--size", "640x480",
                                   "--corners", csv], capture_output=True, text=True, timeout=300)
        ok = a.returncode in (0, 3) and b.returncode in (0, 3)
        ja, jb = (json.loads(a.stdout), json.loads(b.stdout)) if ok else ({}, {})
        # the CSV's 6 decimals move the fit by far less than 1e-3 px
        check(ok and all(abs(ja[k] - jb[k]) < 1e-3 for k in ("fx", "fy", "cx", "cy")),
              "ccal-calibrate --corners on the CSV: the images' calibration (%s)" %
              ([(ja.get(k), jb.get(k)) for k in ("fx", "cx")] if ok else (a.stderr, b.stderr)))
    with open(files[0], "rb") as fh:
        r = subprocess.run(T.wrapper + [T.tool, "--pattern", "9x6", "--json", "-"], input=fh.read(),
                           capture_output=True, timeout=120)
    ji = json.loads(r.stdout) if r.returncode == 0 else None
    check(ji is not None and ji["images"][0]["corners"] == js["images"][0]["corners"],
          "'-' reads standard input: the file's corners (exit %d)" % r.returncode)

# a board that looks the same turned half round, drawn: 9 x 7 squares of 30 px
# (8 x 6 inner corners), the first inner corner at (100.5, 80.5) on pixel
# boundaries, drawn with 4 x 4 samples a pixel and blurred a little
S, X0, Y0 = 30, 100.5, 80.5
H, W = 480, 640
ys, xs = np.mgrid[0:H * 4, 0:W * 4]
u, v = (xs + 0.5) / 4 - 0.5, (ys + 0.5) / 4 - 0.5
qi, qj = np.floor((u - (X0 - S)) / S), np.floor((v - (Y0 - S)) / S)
inside = (qi >= 0) & (qi < 9) & (qj >= 0) & (qj < 7)
big = np.where(inside & ((qi + qj) % 2 == 0), 30.0, 220.0)
img = cv2.GaussianBlur(big.reshape(H, 4, W, 4).mean(axis=(1, 3)), (0, 0), 0.7)
sym = T.path("symmetric.png")
cv2.imwrite(sym, np.round(img).astype(np.uint8))
p = T.run("--pattern", "8x6", "--json", sym)
j = json.loads(p.stdout) if p.returncode == 0 else None
check(j is not None and j["images"][0]["found"] and j["images"][0]["symmetric"] is True,
      "symmetric board: found and reported (exit %d %s)" % (p.returncode, p.stderr[-200:]))
if j is not None and j["images"][0]["found"]:
    c = np.array(j["images"][0]["corners"])
    truth = np.array([[X0 + S * i, Y0 + S * r] for r in range(6) for i in range(8)])
    # corner 0 the one nearest the origin; 8 corners a row, so the rows run
    # along the board's long side (u here), the columns a quarter-turn
    # clockwise from them (down): the drawn order itself
    d = float(np.abs(c - truth).max())
    check(np.argmin(np.hypot(c[:, 0], c[:, 1])) == 0 and d <= 0.1,
          "symmetric board: corner 0 nearest the origin, corners within %.3f px of the drawing" % d)

# statuses
blank = T.path("blank.pgm")
with open(blank, "wb") as fh:
    fh.write(b"P5 640 480 255\n" + bytes([128]) * (640 * 480))
p = T.run("--pattern", "9x6", "--json", os.path.join(PHOTOS, "left01.jpg"), blank)
j = json.loads(p.stdout) if p.returncode == 1 else None
check(j is not None and [i["found"] for i in j["images"]] == [True, False] and j["images"][1]["corners"] == []
      and j["images"][1]["lattice"] == 0 and "blank.pgm: no 9x6 board" in p.stderr,
      "a frame without the board: exit 1, found false (exit %d %s)" % (p.returncode, p.stderr[-200:]))
for args, what in ((["--pattern", "9x6", T.path("missing.jpg")], "cannot open"),
                   (["--pattern", "2x6", blank], "needs two integers in 3..1000"),
                   (["--pattern", "30x30", blank], "the detector's limit"),
                   (["--pattern", "9x6", "--win", "0", blank], "--win"),
                   (["--pattern", "9x6"], "at least one image"),
                   ([blank], "--pattern")):
    p = T.run(*args)
    check(p.returncode == 2 and what in p.stderr and p.stdout == "",
          "%s: exit 2 with '%s' (exit %d: %s)" % (" ".join(args[:3]), what, p.returncode, p.stderr[:120]))
T.finish()
