#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""ccal-triangulate's track error bars against a Monte Carlo of the whole
pipeline: three cameras estimated jointly (DLT starts, then the Kaneko
estimate) from noisy observations (0.3 px) of ten known and six unknown
points, then a track seen by all three triangulated. Over 150 trials the
sample sd of each track coordinate must lie within 0.8 .. 1.25 of the mean
reported sigma (3.5 standard errors of a sample sd at 150 trials, plus the
linearisation). In this scene the track's own pixel noise dominates, so the
cameras' cross-covariance (used since the joint-covariance change) moves the
sigmas by only 1-5 %; that the cross terms are right where they dominate is
test_triangulate.c's test_joint_camera_covariance.
Usage: test-triangulate-montecarlo.py CCAL_TRIANGULATE CCAL_PROJECT"""
import json, math, os, random, shlex, subprocess, sys, tempfile

tri, proj = sys.argv[1], sys.argv[2]
wrap = shlex.split(os.environ.get("CCAL_TOOL_WRAPPER", ""))
trials = int(os.environ.get("CCAL_MC_TRIALS", "150"))
tmp = tempfile.mkdtemp()
SIG = 0.3
cams = [("A", 1.46, 9.72, 1.84, -3.11, -0.133, 0.08, 790), ("B", 5.64, 9.44, 1.78, 2.46, -0.126, 0.018, 735),
        ("C", 3.6, 10.6, 2.1, 2.85, -0.13, 0.05, 760)]
known = [(1, 0, 0, 1.09), (2, -0.5, -0.5, 0), (3, 0, 4, 2.5), (4, 3, 4, 0), (5, 1.5, 2.5, 2.5), (6, 2.5, 2.5, 0),
         (7, 0.5, 5.5, 0), (8, 3, 2.5, 1.25), (9, 1.5, 5.5, 2.5), (10, 1, -0.5, 2.5)]
unknown = [(101, 2.0625, 5.75781, 0.96875), (102, 2.58333, 5.82292, 0.70833), (103, 1.0, 2.0, 1.5),
           (104, 2.5, 4.0, 1.0), (105, 1.5, 1.0, 0.5), (106, 1.2, 5.0, 1.8)]
track = [(201, 1.2, 2.4, 1.1), (202, 1.6, 3.0, 1.2), (203, 2.0, 3.6, 1.3)]

def project_all():
    with open(os.path.join(tmp, "c.csv"), "w") as f:
        f.write("camera,Ox,Oy,Oz,theta,phi,alpha,B\n")
        for c in cams:
            f.write(",".join(str(v) for v in c) + "\n")
    with open(os.path.join(tmp, "p.csv"), "w") as f:
        f.write("id,x,y,z\n")
        for p in known + unknown + track:
            f.write(",".join(str(v) for v in p) + "\n")
    r = subprocess.run(wrap + [proj, "--json", "--kaneko", os.path.join(tmp, "c.csv"), os.path.join(tmp, "p.csv")],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit("ccal-project: " + r.stderr)
    return {(p["id"], p["camera"]): (p["xgb"], p["zgb"]) for p in json.loads(r.stdout)["projections"]}

uv = project_all()
for k, (u, v) in uv.items():
    assert 0 < u < 511 and 0 < v < 511, ("outside the board", k, u, v)
rng = random.Random(20261216)
res = {t[0]: [] for t in track}
sig = {t[0]: [] for t in track}
for n in range(trials):
    lines = ["ccal-triangulate 1", "board_centre 255.5", "sigma_px %g" % SIG]
    lines += ["camera %s dlt" % c[0] for c in cams]
    lines += ["known %d %g %g %g" % p for p in known]
    lines += ["unknown %d %g %g %g" % (p[0], p[1] + 0.05, p[2] - 0.05, p[3] + 0.05) for p in unknown]
    for p in known + unknown:
        for c in cams:
            u, v = uv[(p[0], c[0])]
            lines.append("obs %s %d %.6f %.6f" % (c[0], p[0], u + rng.gauss(0, SIG), v + rng.gauss(0, SIG)))
    for i, p in enumerate(track):
        for c in cams:
            u, v = uv[(p[0], c[0])]
            lines.append("track T %s %d %.6f %.6f" % (c[0], i, u + rng.gauss(0, SIG), v + rng.gauss(0, SIG)))
    lines.append("end")
    path = os.path.join(tmp, "t.tri")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    r = subprocess.run(wrap + [tri, "--json", path], capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit("trial %d: ccal-triangulate exit %d: %s" % (n, r.returncode, r.stderr))
    j = json.loads(r.stdout)
    assert j["status"] == "ok", j["status"]
    for fr in j["tracks"][0]["points"]:
        pid = track[fr["frame"]][0]
        res[pid].append(fr["xyz"])
        sig[pid].append(fr["sigma"])
worst = 0.0
fails = []
for pid in res:
    xs = res[pid]
    for a in range(3):
        vals = [x[a] for x in xs]
        m = sum(vals) / len(vals)
        sd = math.sqrt(sum((x - m) ** 2 for x in vals) / (len(vals) - 1))
        rep = sum(s[a] for s in sig[pid]) / len(sig[pid])
        ratio = sd / rep
        worst = max(worst, abs(math.log(ratio)))
        print("track point %d axis %d: Monte Carlo sd %.3e, reported sigma %.3e, ratio %.3f" % (pid, a, sd, rep, ratio))
        if not 0.8 <= ratio <= 1.25:
            fails.append((pid, a, ratio))
print("%d trials; %d coordinates outside 0.8 .. 1.25" % (trials, len(fails)))
import shutil
shutil.rmtree(tmp, ignore_errors=True)
sys.exit(1 if fails else 0)
