#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""ccal-corner on files without image 3 and on random exact scenes (regression
tests for a crash, rounding-noise pairs, undetected axis mix-ups and file-check
messages). Usage: test-ccal-corner-scenes.py TOOL DATA_DIR; CCAL_TOOL_WRAPPER
runs the tool under an emulator, CCAL_REAL is the build's precision."""
import atexit, json, math, os, random, shlex, shutil, subprocess, sys, tempfile
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import cornerfile

tool, data = sys.argv[1], sys.argv[2]
wrapper = shlex.split(os.environ.get("CCAL_TOOL_WRAPPER", ""))
flt = os.environ.get("CCAL_REAL", "double") == "float"
EPS = 2.0 ** -23 if flt else 2.0 ** -52
tmp = tempfile.mkdtemp()
atexit.register(shutil.rmtree, tmp, True)  # also on sys.exit
failures = []

def run(*args, stdout=subprocess.PIPE):
    return subprocess.run(wrapper + [tool] + list(args), stdout=stdout,
                          stderr=subprocess.PIPE, text=True, timeout=120)

def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)

def write(name, text):
    path = os.path.join(tmp, name)
    with open(path, "w") as f:
        f.write(text)
    return path

# -- exp. 1 without its image-3 columns: text, --json and --svg all work
no3 = write("exp1-no3.corner", cornerfile.without_image3(open(os.path.join(data, "exp1.corner")).read()))
r = run(no3)
check(r.returncode == 0 and "Solution from pair (14,17)" in r.stdout, "exp1 without image 3, text: rc %d %s" % (r.returncode, r.stderr))
r = run("--json", "--svg", os.path.join(tmp, "no3.svg"), no3)
check(r.returncode == 0, "exp1 without image 3, --json --svg: rc %d %s" % (r.returncode, r.stderr))
if r.returncode == 0:
    j = json.loads(r.stdout)
    b = j["best"]
    # frame 4 does not use image 3: Table 3's pair (14,17) as with it
    check(abs(b["f4"] - 4150.030025) <= 5e-4 * 4150 if flt else abs(b["f4"] - 4150.030025) < 1e-2, "f4 %r" % b["f4"])
    check(b["T3"] is None and j["rotation3_deg"] is None, "image-3 keys are null")
    s = j["accepted_summary"]
    check(s is not None and s["most_near"] is None and s["naccepted"] > 0, "summary without image 3: %r" % s)
    check(os.path.getsize(os.path.join(tmp, "no3.svg")) > 500, "svg written")

# -- random exact scenes, image 4 only: frame 4 puts the world origin on the
# optical axis, so every pair through it is degenerate (rank 3 in exact
# arithmetic); the others recover the truth.
def scene(seed, digits):
    rng = random.Random(seed)
    d = [rng.uniform(0.5, 1) for _ in range(3)]
    n = math.sqrt(sum(x * x for x in d)); d = [x / n for x in d]
    r3 = [-x for x in d]
    r1 = [r3[1], -r3[0], 0.0]
    n = math.hypot(r1[0], r1[1]); r1 = [x / n for x in r1]
    r2 = [r3[1] * r1[2] - r3[2] * r1[1], r3[2] * r1[0] - r3[0] * r1[2], r3[0] * r1[1] - r3[1] * r1[0]]
    roll = rng.uniform(-0.5, 0.5); c, s_ = math.cos(roll), math.sin(roll)
    r1, r2 = [c * a + s_ * b for a, b in zip(r1, r2)], [-s_ * a + c * b for a, b in zip(r1, r2)]
    D, f, rat = rng.uniform(1500, 4000), rng.uniform(500, 3000), rng.uniform(0.9, 1.1)
    T = [D * x for x in d]
    pts = [(0, 0, 0), (150, 0, 0), (0, 150, 0), (0, 0, 150)]
    for _ in range(8):
        w = rng.randrange(3); p = [rng.uniform(20, 300) for _ in range(3)]; p[w] = 0.0; pts.append(tuple(p))
    fmt = "%%.%df" % digits if digits else "%.17g"
    out = ["ccal-corner 1", "rat %.17g" % rat, "psi_deg 0", "phi_deg 0", "axes 1 2 1 3 1 4", "origin 1", "points"]
    for i, X in enumerate(pts):
        x = [a - b for a, b in zip(X, T)]
        xc = [sum(a * b for a, b in zip(rr, x)) for rr in (r1, r2, r3)]
        out.append("%d %.17g %.17g %.17g %s %s" % (i + 1, X[0], X[1], X[2], fmt % (f * xc[0] / xc[2]), fmt % (f * xc[1] / (rat * xc[2]))))
    out.append("end")
    return "\n".join(out) + "\n", f, T

worst = 0.0
for seed in range(20):
    for digits in (0, 6):
        text, f, T = scene(seed, digits)
        path = write("s%d-%d.corner" % (seed, digits), text)
        r = run("--json", path)
        check(r.returncode == 0, "scene %d/%d: rc %d %s" % (seed, digits, r.returncode, r.stderr))
        if r.returncode != 0:
            continue
        j = json.loads(r.stdout)
        for p in j["pairs"]:
            if 1 in (p["i"], p["j"]):
                check(p["status"] == "degenerate geometry" and not p["accepted"],
                      "scene %d/%d pair (%d,%d) through the origin: %s f4 %r" % (seed, digits, p["i"], p["j"], p["status"], p["f4"]))
            elif p["accepted"]:
                check(max(abs(v) for v in p["T4"]) < 1e5, "scene %d/%d pair (%d,%d) T4 %r" % (seed, digits, p["i"], p["j"], p["T4"]))
        b = j["best"]
        check(j["consistency"]["consistent"], "scene %d/%d consistent" % (seed, digits))
        if digits == 0:
            # data exact to the last digit: the error is rounding amplified by
            # 1/rcond; the bound 1e-9 in double
            tol = 1e-9 if not flt else 200 * EPS / b["conditioning"]["rcond4"]
            e = max(abs(b["f4"] - f) / f, max(abs(a - t) for a, t in zip(b["T4"], T)) / math.sqrt(sum(t * t for t in T)))
            worst = max(worst, e)
            check(e <= tol, "scene %d exact: relative error %.3g > %.3g" % (seed, e, tol))
print("exact scenes: worst relative error %.3g" % worst)

# -- a swapped or a reversed axis is fitted (sign margin 1) but does not fit
# the points: exit 1 and consistent = false
text, f, T = scene(3, 6)
for name, axes in (("reversed", "axes 2 1 1 3 1 4"), ("swapped", "axes 1 3 1 2 1 4")):
    path = write(name + ".corner", text.replace("axes 1 2 1 3 1 4", axes))
    r = run("--json", path)
    check(r.returncode == 1 and "do not fit" in r.stderr, "%s axes: rc %d %s" % (name, r.returncode, r.stderr))
    if r.stdout:
        check(json.loads(r.stdout)["consistency"]["consistent"] is False, "%s axes: consistent false" % name)

# -- naming a degenerate pair says so (not "no pair passed the screening")
path = write("named.corner", text.replace("origin 1", "origin 1\npair 1 5"))
r = run(path)
check(r.returncode == 1 and "named pair (1,5): degenerate geometry" in r.stderr and "no pair" not in r.stderr,
      "named degenerate pair: rc %d %r" % (r.returncode, r.stderr))

# -- whole-file checks name the line of the key at fault
lines = text.splitlines()
for key, bad, expect in (("axes", "axes 1 2 1 3 1 99", "'axes' names a point"),
                         ("candidates", "candidates 2 3 77", "'candidates' names a point"),
                         ("pair", "pair 2 99", "'pair' must name")):
    t2 = list(lines)
    k = next((i for i, l in enumerate(t2) if l.startswith(key + " ")), None)
    if k is None:
        t2.insert(5, bad); k = 5
    else:
        t2[k] = bad
    path = write("bad-%s.corner" % key, "\n".join(t2) + "\n")
    r = run(path)
    check(r.returncode == 2 and r.stdout == "" and ("%s:%d: %s" % (path, k + 1, expect)) in r.stderr,
          "%s error names line %d: %r" % (key, k + 1, r.stderr))

# -- more than 256 candidates: a message, exit 2
path = write("manycand.corner", text.replace("origin 1", "origin 1\ncandidates " + " ".join(str(i) for i in range(1, 300))))
r = run(path)
check(r.returncode == 2 and "more than 256 candidates" in r.stderr, "300 candidates: rc %d %r" % (r.returncode, r.stderr))

# -- point id 0 is an ordinary id for origin and pair
t0 = text.replace("\n1 0 0 0 ", "\n0 0 0 0 ").replace("axes 1 2 1 3 1 4", "axes 0 2 0 3 0 4").replace("origin 1", "origin 0\npair 2 0")
path = write("id0.corner", t0)
r = run("--json", path)
check(r.returncode == 1 and "named pair (2,0): degenerate geometry" in r.stderr, "id 0 as a named pair: rc %d %r" % (r.returncode, r.stderr))
path = write("id0b.corner", t0.replace("pair 2 0", "pair 2 5"))
r = run("--json", path)
check(r.returncode == 0 and json.loads(r.stdout)["best"]["i"] == 2, "id 0 as origin: rc %d %r" % (r.returncode, r.stderr))

# -- a failed write of the report is an error
if os.path.exists("/dev/full"):
    with open("/dev/full", "w") as full:
        r = run(os.path.join(data, "exp1.corner"), stdout=full)
    check(r.returncode != 0 and "standard output" in r.stderr, ">/dev/full: rc %d" % r.returncode)

print("%d failure(s)" % len(failures))
sys.exit(1 if failures else 0)
