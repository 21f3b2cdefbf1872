#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Hostile input to the host tools (regression tests of the hardening work):
every case once crashed, overflowed, hung or exited 0 with a wrong answer.
Usage: test-tool-inputs.py DATA_DIR NAME=PATH... (tools: ccal-project,
ccal-triangulate, ccal-plan, ccal-capture, ccal-serial, ccal-calibrate,
ccal-chessboard; any may be absent).
CCAL_TOOL_WRAPPER names an emulator for cross builds."""
import atexit, json, os, resource, shlex, shutil, subprocess, sys, tempfile
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import discs

data = sys.argv[1]
tools = dict(a.split("=", 1) for a in sys.argv[2:])
wrapper = shlex.split(os.environ.get("CCAL_TOOL_WRAPPER", ""))
tmp = tempfile.mkdtemp()
atexit.register(shutil.rmtree, tmp, True)  # also on sys.exit
failures = []

def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)

def limit_memory():
    # 1 GiB of address space: a tool that trusts a 4 GiB header dies
    resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))

# no address-space limit under an emulator or a sanitizer (ASan reserves terabytes)
can_limit = not wrapper and os.environ.get("CCAL_SANITIZE", "none") in ("none", "")

def run(name, *args, stdout=subprocess.PIPE, limit=False, inp=None):
    return subprocess.run(wrapper + [tools[name]] + list(args), stdout=stdout, stderr=subprocess.PIPE,
                          input=inp, timeout=120, preexec_fn=limit_memory if limit and can_limit else None)

def write(name, content, mode="w"):
    path = os.path.join(tmp, name)
    with open(path, mode) as f:
        f.write(content)
    return path

def jload(r):
    try:
        return json.loads(r.stdout)
    except ValueError:
        return None

def full(name, *args):
    if not os.path.exists("/dev/full"):
        return
    with open("/dev/full", "w") as f:
        r = run(name, *args, stdout=f)
    check(r.returncode != 0 and b"standard output" in r.stderr, "%s >/dev/full exits %d" % (name, r.returncode))

k = os.path.join(data, "kaneko2002")
if "ccal-project" in tools:
    cams = open(os.path.join(k, "cameras.csv")).read()
    pts = open(os.path.join(k, "points.csv")).read()
    longname = "camera_with_a_name_longer_than_thirty_one_characters"
    cams2 = cams.replace("\nA,", "\n" + longname + ",").replace("\nB,", '\nB"q,')
    r = run("ccal-project", "--json", "--kaneko", write("c2.csv", cams2), os.path.join(k, "points.csv"))
    ok = r.returncode == 0
    j = jload(r) if ok else None
    ok = j is not None and [c["name"] for c in j["cameras"]] == [longname, 'B"q']
    check(ok, "ccal-project keeps long names and escapes quotes in JSON (rc %d)" % r.returncode)
    for bad in ("1.7", "1e308", "99999999999999999999"):
        p2 = pts.replace("\n1,", "\n%s," % bad, 1)
        r = run("ccal-project", "--kaneko", os.path.join(k, "cameras.csv"), write("p.csv", p2))
        check(r.returncode == 2 and b"not an integer" in r.stderr, "ccal-project refuses id %s (rc %d)" % (bad, r.returncode))
    p2 = pts.replace("\n2,", "\n1,", 1)
    r = run("ccal-project", "--kaneko", os.path.join(k, "cameras.csv"), write("p.csv", p2))
    check(r.returncode == 2 and b"listed twice" in r.stderr, "ccal-project refuses a duplicate point id")
    r = run("ccal-project", "--json", "--kaneko", os.path.join(k, "cameras.csv"), os.path.join(k, "points.csv"))
    xs = [p["xgb"] for p in jload(r)["projections"]]
    check(all(len(repr(x).replace("-", "").replace(".", "")) > 10 for x in xs), "ccal-project JSON at full precision")
    full("ccal-project", "--kaneko", os.path.join(k, "cameras.csv"), os.path.join(k, "points.csv"))

if "ccal-triangulate" in tools:
    syn = open(os.path.join(k, "synthetic.tri")).read()
    extra = "".join("obs A 1 396 200\n" for _ in range(300))
    bad = syn.replace("obs A 1 396 200\n", "obs A 1 396 200\n" + extra, 1)
    path = write("dup.tri", bad)
    lineno = syn.split("\n").index("obs A 1 396 200") + 2
    r = run("ccal-triangulate", path)
    check(r.returncode == 2 and ("%s:%d: duplicate observation" % (path, lineno)).encode() in r.stderr,
          "ccal-triangulate rejects duplicate observations at FILE:LINE (rc %d: %s)" % (r.returncode, r.stderr[:120]))
    r = run("ccal-triangulate", "--json", os.path.join(k, "synthetic.tri"))
    check(r.returncode == 0, "ccal-triangulate synthetic scene still works")
    full("ccal-triangulate", os.path.join(k, "synthetic.tri"))

if "ccal-calibrate" in tools:
    cal = ("--pattern", "1000x1000", "--square-mm", "1", "--size", "640x480", "--corners")
    # 5000 views of one point each on a 10^6-corner board: room per view
    # grows with its rows, so this fits in 1 GiB and is refused by count
    path = write("many.csv", "view,corner,u,v\n" + "".join("v%d,%d,1,2\n" % (k, k) for k in range(5000)))
    r = run("ccal-calibrate", *cal, path, limit=True)
    check(r.returncode == 2 and b"5000 views" in r.stderr, "ccal-calibrate: 5000 views (rc %d %s)" % (r.returncode, r.stderr[:100]))
    path = write("nan.csv", "view,corner,u,v\na,0,nan,2\n")
    r = run("ccal-calibrate", *cal, path)
    check(r.returncode == 2 and b"nan.csv:2" in r.stderr, "ccal-calibrate: a NaN pixel (rc %d %s)" % (r.returncode, r.stderr[:100]))
    path = write("empty.csv", "")
    r = run("ccal-calibrate", *cal, path)
    check(r.returncode == 2, "ccal-calibrate: an empty file (rc %d %s)" % (r.returncode, r.stderr[:100]))

if "ccal-plan" in tools:
    full("ccal-plan", "--focal-mm", "8", "--pixel-mm", "0.01", "--width-px", "640", "--grid", "11",
         "--depth-ratio", "1.5", "--sigma-px", "0.1")

if "ccal-capture" in tools:
    # a 22-byte header claiming 65535 x 65535 pixels: refused before any allocation
    path = write("huge.pgm", b"P5\n65535 65535\n255\n", "wb")
    r = run("ccal-capture", "-o", os.path.join(tmp, "o.bin"), path, limit=True)
    check(r.returncode == 2 and b"short file" in r.stderr, "ccal-capture: huge header, no pixels (rc %d %s)" % (r.returncode, r.stderr[:100]))
    # a comment after maxval (allowed by the PGM spec) changes nothing
    W, H = 64, 48
    px = discs.render(W, H, [(20.3, 15.6), (44.7, 30.2)], radius=4.0)
    a = write("a.pgm", b"P5\n%d %d\n255\n" % (W, H) + px, "wb")
    b = write("b.pgm", b"P5 # one\n%d %d # two\n255# three\n" % (W, H) + px, "wb")
    ra = run("ccal-capture", a)
    rb = run("ccal-capture", b)
    check(ra.returncode == 0 and ra.stdout == rb.stdout and len(ra.stdout) > 20,
          "ccal-capture: PGM comments after the numbers (rc %d/%d)" % (ra.returncode, rb.returncode))
    # more runs than the detector holds: no frame (an empty one would mean "no marks")
    W, H = 640, 480
    stripes = bytes(((x // 2) % 2) * 230 + 10 for y in range(H) for x in range(W))
    s = write("stripes.pgm", b"P5\n%d %d\n255\n" % (W, H) + stripes, "wb")
    r = run("ccal-capture", s)
    check(r.returncode != 0 and r.stdout == b"" and b"too busy" in r.stderr,
          "ccal-capture: frame with too many runs sends nothing (rc %d, %d bytes)" % (r.returncode, len(r.stdout)))
    # a device path that does not exist is not created as a file
    dev = "/dev/ttyCCALTEST%d" % os.getpid()
    try:
        r = run("ccal-capture", "-o", dev, a)
        check(r.returncode == 2 and not os.path.exists(dev), "ccal-capture -o %s (missing device): rc %d" % (dev, r.returncode))
    finally:
        if os.path.isfile(dev):
            os.remove(dev)
    full("ccal-capture", a)

if "ccal-serial" in tools:
    good = ("camera 240 180 600 1 0.05 -0.1 0.02 0.05 -0.03 1.5\n" +
            "".join("mark %d %g %g %g\n" % (i, 0.1 * (i % 4) - 0.15, 0.1 * (i // 4) - 0.1, 0.02 * (i % 3)) for i in range(12)))
    empty = write("empty.bin", b"", "wb")
    # a line longer than 511 characters is one line
    long_scene = good.replace("mark 3 ", "mark 3    " + " " * 600, 1) + "# " + "x" * 900 + "\n"
    r = run("ccal-serial", "--scene", write("long.txt", long_scene), "--timeout-ms", "100", empty)
    check(b"not a camera" not in r.stderr and b"long.txt" not in r.stderr, "ccal-serial: long scene lines (%s)" % r.stderr[:120])
    for name, scene, what in (("f", good.replace("240 180 600", "240 180 -600"), "valid camera"),
                              ("id", good.replace("mark 2 ", "mark 2.7 "), "mark id"),
                              ("trail", good.replace("mark 4 ", "mark 4x "), "mark id"),
                              ("num", good + "mark 20 0.1.2 0 0\n", "finite number"),
                              ("inf", good + "mark 21 1e999 0 0\n", "finite number"),
                              ("dup", good.replace("mark 6 ", "mark 5 "), "duplicate mark")):
        path = write(name + ".txt", scene)
        r = run("ccal-serial", "--scene", path, empty)
        check(r.returncode == 2 and (path + ":").encode() in r.stderr and what.encode() in r.stderr,
              "ccal-serial refuses a scene with a bad %s at FILE:LINE (rc %d: %s)" % (name, r.returncode, r.stderr[:100]))

# -- an unsupported baud rate is refused up front (it printed "invalid argument (Success)")
demo = os.path.join(data, "serial-demo")
for name, args in (("ccal-serial", ["--scene", os.path.join(demo, "scene.txt"), "--baud", "12", os.devnull]),
                   ("ccal-capture", ["--baud", "12", os.path.join(demo, "frame00.pgm")])):
    if name in tools:
        r = run(name, *args)
        check(r.returncode == 2 and b"--baud 12: not a rate" in r.stderr and b"Success" not in r.stderr,
              "%s --baud 12 refused (rc %d: %r)" % (name, r.returncode, r.stderr[:100]))
# -- a scene whose camera has f < 0 is refused at its line, before any frame
if "ccal-serial" in tools:
    neg = write("negf.txt", open(os.path.join(demo, "scene.txt")).read().replace("camera 120 90 300", "camera 120 90 -600"))
    r = run("ccal-serial", "--scene", neg, os.devnull)
    check(r.returncode == 2 and (neg + ":3:").encode() in r.stderr, "a scene with f = -600: exit 2 at FILE:LINE (rc %d: %r)"
          % (r.returncode, r.stderr[:100]))

# -- the option conventions every tool shares (tools/args.c)
misspelt = {"ccal-corner": ("--jsn", "--json"), "ccal-project": ("--camrea", "--camera"),
            "ccal-triangulate": ("--cvs", "--csv"), "ccal-plan": ("--focal", "--focal-mm"),
            "ccal-capture": ("--threshhold", "--threshold"), "ccal-serial": ("--baud-rate", "--baud"),
            "ccal-calibrate": ("--corner", "--corners"), "ccal-chessboard": ("--patern", "--pattern")}
for name in sorted(tools):
    r = run(name, "--version")
    check(r.returncode == 0 and r.stdout.decode().strip() == "%s (cornercal) 0.1.0" % name,
          "%s --version (rc %d: %r)" % (name, r.returncode, r.stdout[:60]))
    bad, good = misspelt[name]
    r = run(name, bad, "x")
    err = r.stderr.decode()
    check(r.returncode == 2 and err.count("\n") == 1 and ("did you mean %s?" % good) in err and r.stdout == b"",
          "%s %s: one line with the hint %s, exit 2 (rc %d: %r)" % (name, bad, good, r.returncode, err[:120]))
if "ccal-corner" in tools:
    exp1 = os.path.join(data, "fukada1991", "exp1.corner")
    ref = run("ccal-corner", "--json", exp1).stdout
    check(ref.startswith(b"{"), "ccal-corner --json on exp1")
    with open(exp1, "rb") as f:
        r = run("ccal-corner", "--json", "-", inp=f.read())
    check(r.returncode == 0 and r.stdout == ref, "ccal-corner reads '-' as standard input (rc %d)" % r.returncode)
    svg = os.path.join(tmp, "eq.svg")
    r = run("ccal-corner", "--svg=" + svg, "--json", exp1)
    check(r.returncode == 0 and os.path.getsize(svg) > 1000, "--svg=FILE is --svg FILE (rc %d)" % r.returncode)
    dash = os.path.join(tmp, "-exp1.corner")
    shutil.copy(exp1, dash)
    r = subprocess.run(wrapper + [os.path.abspath(tools["ccal-corner"]), "--json", "--", "-exp1.corner"], cwd=tmp,
                       capture_output=True, timeout=120)
    check(r.returncode == 0 and r.stdout == ref, "after --, '-exp1.corner' is a file (rc %d %r)" % (r.returncode, r.stderr[:80]))
    r = run("ccal-corner", "--json=yes", exp1)
    check(r.returncode == 2 and b"takes no value" in r.stderr, "a value to a flag is refused (rc %d)" % r.returncode)
    r = run("ccal-corner", "--svg")
    check(r.returncode == 2 and b"needs a value" in r.stderr, "an option without its value is refused (rc %d)" % r.returncode)

print("%d failure(s)" % len(failures))
sys.exit(1 if failures else 0)
