#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""How much of each closeness check's tolerance the numbers use, per
precision: runs the unit suites of build/host-double and build/host-float
with CCAL_TOL_LOG set (tests/unit/test_util.h logs every assert_near) and
prints, per check (file:line), the largest error in units of the
precision's epsilon (relative to max(1, |expected|)) and the largest
fraction of its tolerance used.

Usage: python3 scripts/tol-audit.py [--loose F] [--tight F]
  --loose F  list checks whose float run uses less than F of the tolerance
             (default 1e-3: a float bound 1000x wider than the error)
  --tight F  list checks that use more than F (default 0.5) in either run
The builds must exist (bash scripts/test-all.sh or meson setup them).
"""
import argparse
import os
import subprocess
import sys
import tempfile

EPS = {"host-double": 2.220446049250313e-16, "host-float": 1.1920929e-07}


def run(build, log):
    env = dict(os.environ, CCAL_TOL_LOG=log)
    p = subprocess.run(["meson", "test", "-C", os.path.join("build", build), "--suite", "unit"],
                       env=env, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("tol-audit: the %s unit suite failed:\n%s" % (build, p.stdout[-2000:]))


def load(log, eps):
    sites = {}
    with open(log) as fh:
        for line in fh:
            f, ln, diff, tol, b = line.split()
            key = "%s:%s" % (os.path.basename(f), ln)
            diff, tol, b = float(diff), float(tol), float(b)
            use = diff / tol if tol > 0 else (0.0 if diff == 0 else float("inf"))
            k = diff / (eps * max(1.0, b))
            s = sites.setdefault(key, [0.0, 0.0, 0])
            s[0], s[1], s[2] = max(s[0], k), max(s[1], use), s[2] + 1
    return sites


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--loose", type=float, default=1e-3)
    ap.add_argument("--tight", type=float, default=0.5)
    a = ap.parse_args()
    top = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    os.chdir(top)
    res = {}
    with tempfile.TemporaryDirectory() as tmp:
        for build in EPS:
            log = os.path.join(tmp, build + ".log")
            run(build, log)
            res[build] = load(log, EPS[build])
    d, f = res["host-double"], res["host-float"]
    keys = sorted(set(d) | set(f))
    loose = [k for k in keys if k in f and 0 < f[k][1] < a.loose]  # exact results (error 0) are not loose
    tight = [k for k in keys if max(d.get(k, [0, 0])[1], f.get(k, [0, 0])[1]) > a.tight]
    print("%d checks; float uses (0, %g) of its tolerance at %d, more than %g (either precision) at %d"
          % (len(keys), a.loose, len(loose), a.tight, len(tight)))
    for title, ks in (("loose in float", loose), ("tight", tight)):
        for k in ks:
            dd, ff = d.get(k, [0, 0, 0]), f.get(k, [0, 0, 0])
            print("%-14s %-26s double %8.2g eps, uses %6.1e | float %8.2g eps, uses %6.1e"
                  % (title, k, dd[0], dd[1], ff[0], ff[1]))


if __name__ == "__main__":
    main()
