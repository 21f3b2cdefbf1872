#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Every tool's --svg picture, drawn from the bundled data, is checked as a
person would look at it:
  1. it is well-formed SVG with a viewBox, and every element (marks, text,
     ticks, legend, scale bar, embedded image) lies inside the canvas;
  2. every data mark lies inside its panel (nothing clipped or off-panel);
  3. each panel has ticks on both axes and axis labels with a unit in
     parentheses; there is a legend, and the spatial pictures (corner,
     triangulation, capture) have a scale bar;
  4. rendered by librsvg (rsvg-convert, Debian's librsvg2-bin) it is not
     blank: its panels hold drawn pixels;
  5. ccal-capture and ccal-chessboard embed the frames as PNGs whose
     pixels are the input frames' exactly, and ccal-capture's file stays
     small.
Usage: test-pictures.py DATA_DIR NAME=TOOL...   (NAME: ccal-corner, ccal-triangulate,
       ccal-plan, ccal-capture, ccal-calibrate, ccal-chessboard; the ones not built are
       left out)"""
import base64, os, re, shutil, subprocess, sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import peer
from tooltest import ToolTest
cv2, np = peer.require("cv2", "numpy")

data = sys.argv[1]
tools = dict(a.split("=", 1) for a in sys.argv[2:])
T = ToolTest(next(iter(tools.values())), "ccal-pictures-")
check = T.check
NS = "{http://www.w3.org/2000/svg}"
if shutil.which("rsvg-convert") is None:
    sys.exit("test-pictures: rsvg-convert is not installed (Debian's librsvg2-bin; scripts/deps.sh test)")


def run(name, *args):
    return subprocess.run(T.wrapper + [tools[name]] + list(args), capture_output=True, text=True, timeout=120)


def nums(s):
    return [float(v) for v in re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", s)]


def extent(el):
    """The element's box on the canvas (x0, y0, x1, y1), or None."""
    tag, a = el.tag.replace(NS, ""), el.attrib
    g = lambda k: float(a.get(k, 0))
    if tag == "circle":
        return g("cx") - g("r"), g("cy") - g("r"), g("cx") + g("r"), g("cy") + g("r")
    if tag == "ellipse":
        r = max(g("rx"), g("ry"))  # any rotation
        return g("cx") - r, g("cy") - r, g("cx") + r, g("cy") + r
    if tag in ("rect", "image") and "x" in a:
        return g("x"), g("y"), g("x") + g("width"), g("y") + g("height")
    if tag == "line":
        return min(g("x1"), g("x2")), min(g("y1"), g("y2")), max(g("x1"), g("x2")), max(g("y1"), g("y2"))
    if tag == "polyline":
        v = nums(a["points"])
        return min(v[0::2]), min(v[1::2]), max(v[0::2]), max(v[1::2])
    if tag == "path":
        # M x y, then relative h / v steps (what the tools write)
        x = y = 0.0
        xs, ys = [], []
        for cmd, arg in re.findall(r"([MhvHV])\s*(-?[\d.]+(?:\s+-?[\d.]+)?)", a["d"]):
            v = nums(arg)
            if cmd == "M":
                x, y = v[0], v[1]
            elif cmd == "h":
                x += v[0]
            elif cmd == "v":
                y += v[0]
            xs.append(x)
            ys.append(y)
        return min(xs), min(ys), max(xs), max(ys)
    if tag == "text" and "x" in a:
        size = float(a.get("font-size", 10))
        w = 0.6 * size * len("".join(el.itertext()))
        x0 = g("x") - {"start": 0, "middle": w / 2, "end": w}[a.get("text-anchor", "start")]
        return x0, g("y") - size, x0 + w, g("y") + 0.3 * size
    return None


def picture(name, svg, spatial):
    """checks 1-4 of one picture; returns its root"""
    try:
        root = ET.parse(svg).getroot()
    except ET.ParseError as e:
        check(False, "%s: not well-formed SVG: %s" % (name, e))
        return None
    vb = nums(root.attrib.get("viewBox", ""))
    check(len(vb) == 4, "%s: a viewBox" % name)
    if len(vb) != 4:
        return root
    W, H = vb[2], vb[3]
    panels, marks = [], []
    count = {}
    rotated = {}  # text in a translate(x y) rotate(-90) group (a y label): its canvas box
    for g in root.iter(NS + "g"):
        t = nums(g.attrib.get("transform", ""))
        for el in g:
            e = extent(el)
            if e is not None and len(t) >= 2:
                rotated[el] = (t[0] + e[1], t[1] - e[2], t[0] + e[3], t[1] - e[0])
    for el in root.iter():
        cls = el.attrib.get("class", "").split()
        for c in cls:
            count[c] = count.get(c, 0) + 1
        e = rotated.get(el, extent(el))
        if e is None:
            continue
        if not (e[0] >= -1 and e[1] >= -1 and e[2] <= W + 1 and e[3] <= H + 1):
            check(False, "%s: <%s class=%r> at %s leaves the %gx%g canvas" % (name, el.tag.replace(NS, ""),
                                                                        el.attrib.get("class"), e, W, H))
        if "panel" in cls:
            panels.append(e)
        if "mark" in cls:
            marks.append((el, e))
    check(len(panels) >= 1, "%s: at least one panel" % name)
    inside = lambda p, e: e[0] >= p[0] - 1.5 and e[1] >= p[1] - 1.5 and e[2] <= p[2] + 1.5 and e[3] <= p[3] + 1.5
    for el, e in marks:
        tag = el.tag.replace(NS, "")
        box = e
        if tag in ("ellipse", "line"):
            # an error ellipse or a magnified difference may reach out; its anchor must not
            a = el.attrib
            c = (float(a.get("cx", a.get("x1", 0))), float(a.get("cy", a.get("y1", 0))))
            box = (c[0], c[1], c[0], c[1])
        check(any(inside(p, box) for p in panels), "%s: mark <%s> at %s outside every panel" % (name, tag, box))
    check(len(marks) >= 3, "%s: data marks drawn (%d)" % (name, len(marks)))
    check(count.get("tick", 0) >= 8 * len(panels), "%s: ticks on both axes of every panel (%d for %d panels)"
          % (name, count.get("tick", 0), len(panels)))
    labels = ["".join(t.itertext()) for t in root.iter(NS + "text") if "axis-label" in t.attrib.get("class", "")]
    check(len(labels) == 2 * len(panels) and all(re.search(r"\(.+\)", l) for l in labels),
          "%s: two axis labels with units per panel: %r" % (name, labels))
    check(count.get("legend", 0) >= 2, "%s: a legend" % name)
    if spatial:
        check(count.get("scale", 0) >= 2, "%s: a scale bar" % name)
    # 4. rendered, the panels hold drawn pixels
    png = svg + ".png"
    r = subprocess.run(["rsvg-convert", svg, "-o", png], capture_output=True, text=True)
    check(r.returncode == 0, "%s: rsvg-convert: %s" % (name, r.stderr.strip()))
    img = cv2.imread(png, cv2.IMREAD_GRAYSCALE) if r.returncode == 0 else None
    check(img is not None and img.shape == (int(H), int(W)), "%s: rendered at %gx%g" % (name, W, H))
    if img is not None:
        for p in panels:
            sub = img[int(p[1]) + 2:int(p[3]) - 2, int(p[0]) + 2:int(p[2]) - 2]
            frac = float(np.mean(np.abs(sub.astype(int) - int(np.median(sub))) > 40))
            check(frac > 0.002, "%s: panel at %s rendered blank (%.4f of its pixels drawn)" % (name, p, frac))
    print("%s: %gx%g, %d panel(s), %d marks, %d ticks" % (name, W, H, len(panels), len(marks), count.get("tick", 0)))
    return root


def svg_of(name, *args):
    path = T.path(name + ".svg")
    r = run(name, "--svg", path, *args)
    check(r.returncode == 0, "%s --svg: rc %d %s" % (name, r.returncode, r.stderr))
    return path if r.returncode == 0 else None


if "ccal-corner" in tools:
    for exp in ("exp1", "exp2"):
        p = svg_of("ccal-corner", os.path.join(data, "fukada1991", exp + ".corner"))
        if p:
            picture("ccal-corner " + exp, p, True)
if "ccal-triangulate" in tools:
    for ex in ("example", "synthetic"):
        p = svg_of("ccal-triangulate", os.path.join(data, "kaneko2002", ex + ".tri"))
        if p:
            root = picture("ccal-triangulate " + ex, p, True)
            if root is not None:
                units = ["".join(t.itertext()) for t in root.iter(NS + "text")
                         if "axis-label" in t.attrib.get("class", "")]
                check(all("(m)" in u for u in units), "ccal-triangulate %s: axes in the file's unit (m)" % ex)
if "ccal-calibrate" in tools:
    p = svg_of("ccal-calibrate", "--pattern", "9x6", "--square-mm", "25", "--size", "640x480", "--corners",
               os.path.join(data, "calib-demo", "corners.csv"), "--drop-flagged")
    if p:
        picture("ccal-calibrate", p, False)
if "ccal-plan" in tools:
    p = svg_of("ccal-plan", "--focal-mm", "6", "--pixel-mm", "0.006", "--width-px", "640", "--grid", "10",
               "--depth-ratio", "1.6", "--sigma-px", "0.3")
    if p:
        picture("ccal-plan", p, False)
if "ccal-capture" in tools:
    frames = sorted(os.path.join(data, "serial-demo", f) for f in os.listdir(os.path.join(data, "serial-demo"))
                    if f.endswith(".pgm"))
    p = svg_of("ccal-capture", *frames, "-o", T.path("demo.wire"))
    if p:
        root = picture("ccal-capture", p, True)
        size = os.path.getsize(p)
        check(size < 100000, "ccal-capture: the picture is %d bytes (the frame should be a PNG)" % size)
        imgs = [] if root is None else list(root.iter(NS + "image"))
        check(len(imgs) == 1, "ccal-capture: one embedded frame (%d)" % len(imgs))
        if imgs:
            href = imgs[0].attrib.get("href", "")
            check(href.startswith("data:image/png;base64,"), "ccal-capture: the frame is a PNG data URI")
            got = cv2.imdecode(np.frombuffer(base64.b64decode(href.split(",", 1)[1]), np.uint8),
                               cv2.IMREAD_UNCHANGED)
            want = cv2.imread(frames[-1], cv2.IMREAD_UNCHANGED)
            check(got is not None and want is not None and got.shape == want.shape and np.array_equal(got, want),
                  "ccal-capture: the embedded PNG is the last frame, pixel for pixel")
if "ccal-chessboard" in tools:
    photo = "/usr/share/doc/opencv-doc/examples/data/left01.jpg"
    check(os.path.exists(photo), "ccal-chessboard: %s (Debian's opencv-doc)" % photo)
    if os.path.exists(photo):
        png = T.path("left01.png")
        want = cv2.imread(photo, cv2.IMREAD_GRAYSCALE)
        cv2.imwrite(png, want)
        blank = T.path("blank.pgm")
        with open(blank, "wb") as fh:
            fh.write(b"P5 320 240 255\n" + bytes([128]) * (320 * 240))
        path = T.path("ccal-chessboard.svg")
        r = run("ccal-chessboard", "--svg", path, "--pattern", "9x6", png, blank)
        check(r.returncode == 1 and os.path.exists(path), "ccal-chessboard --svg: rc %d %s" % (r.returncode, r.stderr))
        if os.path.exists(path):
            root = picture("ccal-chessboard", path, True)
            imgs = [] if root is None else list(root.iter(NS + "image"))
            check(len(imgs) == 2, "ccal-chessboard: two embedded frames (%d)" % len(imgs))
            if imgs:
                got = cv2.imdecode(np.frombuffer(base64.b64decode(imgs[0].attrib.get("href", ",").split(",", 1)[1]),
                                                 np.uint8), cv2.IMREAD_UNCHANGED)
                check(got is not None and got.shape == want.shape and np.array_equal(got, want),
                      "ccal-chessboard: the embedded PNG is the photo, pixel for pixel")
T.finish()
