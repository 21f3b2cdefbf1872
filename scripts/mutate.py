#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Mutation testing of src/ against the host-double test suite.

Two catalogues: tests/mutation/mutants.jsonl, written by hand (a term
dropped, arguments swapped, a constant moved by 1 %, the survivor classes
found by review), and tests/mutation/operators.jsonl, the operator sweep that
scripts/gen-mutants.py writes (relational, logical and arithmetic swaps, sign
flips, constants x 1.01, index offsets +1). A mutant replaces one exact,
unique piece of a source file, or one line when it names its "line". The
runner copies the tracked files to a scratch directory, builds host-double
(with ASan and UBSan) once, then per mutant: applies it, rebuilds, runs the unit suite and, if that
passes, the tool suite (ports and benchmarks left out), restores the file. A
mutant is killed when the build or any test fails; a mutant marked
"expect": "equivalent" carries the argument ("why") that it cannot change
any output; one marked "expect": "survives" is a known survivor, not
equivalent, with the reason no test kills it yet ("why"): it counts against
the score but does not fail --strict. Prints the score per module and lists the survivors.

Usage: python3 scripts/mutate.py [--catalogue hand|operators|all] [--sample N]
                                 [--seed S] [--ids a,b] [--strict] [--lazy]
  --sample N   only N mutants, chosen by the seed (the test command's subset)
  --strict     exit 1 if a mutant survives that is marked neither equivalent
               nor a known survivor, a mutant marked equivalent is killed, or
               a kill is not confirmed
  --lazy       no run of both suites unmutated first: each test that kills a
               mutant is run again unmutated (the same timeouts) and counts
               only if it passes there; a kill no test confirms is
               "unconfirmed" (the test command's sample: the other
               configurations have run the same suites on the same tree)
Linux host, meson and ninja; the scratch build lives in build/mutation."""
import argparse, json, os, random, shutil, subprocess, sys, time

top = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument("--sample", type=int, default=0)
ap.add_argument("--seed", type=int, default=1)
ap.add_argument("--ids", default="")
ap.add_argument("--strict", action="store_true")
ap.add_argument("--catalogue", choices=["hand", "operators", "all"], default="all")
ap.add_argument("--lazy", action="store_true")
args = ap.parse_args()

mutants = []
for cat in (["mutants", "operators"] if args.catalogue == "all" else
            ["mutants" if args.catalogue == "hand" else "operators"]):
    path = os.path.join(top, "tests", "mutation", cat + ".jsonl")
    mutants += [json.loads(l) for l in open(path) if l.strip()]
# every entry of the catalogues must still apply, sampled or not (a stale
# entry would otherwise fail only on the day it is drawn)
stale = []
for m in mutants:
    text = open(os.path.join(top, m["file"])).read()
    if ("line" in m and m["find"] not in text.split("\n")) or ("line" not in m and text.count(m["find"]) != 1):
        stale.append(m["id"])
if stale:
    sys.exit("mutate: %d catalogue entries no longer apply (%s): update them (scripts/gen-mutants.py for the "
             "operator sweep)" % (len(stale), ", ".join(stale)))
if args.ids:
    want = set(args.ids.split(","))
    mutants = [m for m in mutants if m["id"] in want]
if args.sample:
    mutants = random.Random(args.seed).sample(mutants, min(args.sample, len(mutants)))

scratch = os.path.join(top, "build", "mutation")
src = os.path.join(scratch, "src-tree")
bld = os.path.join(scratch, "build")
shutil.rmtree(scratch, ignore_errors=True)
os.makedirs(src)
files = subprocess.run(["git", "ls-files"], cwd=top, capture_output=True, text=True, check=True).stdout.split()
for f in files:
    os.makedirs(os.path.dirname(os.path.join(src, f)) or src, exist_ok=True)
    shutil.copy2(os.path.join(top, f), os.path.join(src, f))

def sh(cmd, **kw):
    return subprocess.run(cmd, cwd=src, capture_output=True, text=True, **kw)

# AddressSanitizer and UBSan (no recovery): an out-of-bounds index or an
# undefined operation is a kill, not a silent pass
os.environ["UBSAN_OPTIONS"] = "halt_on_error=1:print_stacktrace=1"
r = sh(["meson", "setup", bld, "-Dreal=double", "-Dbuildtype=debugoptimized", "-Dtests=enabled",
        "-Db_sanitize=address,undefined", "-Dc_args=-fno-sanitize-recover=all"])
if r.returncode != 0:
    sys.exit("mutate: meson setup failed:\n" + r.stdout[-2000:] + r.stderr[-2000:])
SUITES = ["--suite", "unit", "--suite", "tools"]  # the unmutated check
if sh(["ninja", "-C", bld]).returncode != 0 or \
        (not args.lazy and sh(["meson", "test", "-C", bld, "--num-processes", "2"] + SUITES).returncode != 0):
    sys.exit("mutate: the unmutated suite does not pass; nothing to measure")
MUT_TEST = ["meson", "test", "-C", bld, "--num-processes", "2", "--timeout-multiplier", "0.2"]


def failing(t):
    """the tests a meson test run reports failed or timed out"""
    return [l.split("/")[-1].split()[0] for l in t.stdout.splitlines() if " FAIL " in l or "TIMEOUT" in l]

results = []
for m in mutants:
    path = os.path.join(src, m["file"])
    text = open(path).read()
    if "line" in m:
        lines = text.split("\n")
        at = m["line"] - 1
        if at >= len(lines) or lines[at] != m["find"]:
            # the line moved: the nearest copy of its text
            hits = sorted((i for i, l in enumerate(lines) if l == m["find"]), key=lambda h: abs(h - at))
            if not hits or (len(hits) > 1 and abs(hits[0] - at) == abs(hits[1] - at)):
                sys.exit("mutate: %s: the line of %s is gone or ambiguous; run scripts/gen-mutants.py" %
                         (m["id"], m["file"]))
            at = hits[0]
        lines[at] = m["replace"]
        mutated = "\n".join(lines)
    elif text.count(m["find"]) != 1:
        sys.exit("mutate: %s: the text to replace occurs %d times in %s" % (m["id"], text.count(m["find"]), m["file"]))
    else:
        mutated = text.replace(m["find"], m["replace"])
    t0 = time.time()
    open(path, "w").write(mutated)
    try:
        b = sh(["ninja", "-C", bld])
        if b.returncode != 0:
            outcome, by = "killed", "build"
        else:
            t = sh(MUT_TEST + ["--suite", "unit"])
            if t.returncode == 0:
                t = sh(MUT_TEST + ["--suite", "tools"])
            failed = failing(t)
            outcome, by = ("killed", ",".join(failed)) if t.returncode != 0 else ("survived", "")
    finally:
        open(path, "w").write(text)
    if args.lazy and outcome == "killed" and by != "build":
        # the killing tests again, unmutated: a kill counts only by a test
        # that passes there (not one that fails or times out anyway)
        still = failing(sh(MUT_TEST + failed)) if sh(["ninja", "-C", bld]).returncode == 0 else failed
        failed = [f for f in failed if f not in still]
        outcome, by = ("killed", ",".join(failed)) if failed else ("unconfirmed", ",".join(still))
    results.append((m, outcome, by))
    print("%-24s %-8s %-40s %5.1f s  %s" % (m["id"], outcome, by[:40], time.time() - t0, m["what"]), flush=True)
sh(["ninja", "-C", bld])  # leave the scratch build unmutated

mods = {}
for m, outcome, _ in results:
    mod = os.path.basename(m["file"])
    k, n = mods.get(mod, (0, 0))
    mods[mod] = (k + (outcome == "killed" or m.get("expect") == "equivalent"), n + 1)
print("\nscore per module (killed or argued equivalent / mutants):")
for mod in sorted(mods):
    k, n = mods[mod]
    print("  %-28s %d / %d" % (mod, k, n))
killed = sum(k for k, _ in mods.values())
print("total: %d / %d (%.0f %%)" % (killed, len(results), 100.0 * killed / max(1, len(results))))
surv = [m for m, o, _ in results if o == "survived" and m.get("expect") not in ("equivalent", "survives")]
known = [m for m, o, _ in results if o == "survived" and m.get("expect") == "survives"]
for m in known:
    print("known survivor %s: %s" % (m["id"], m.get("why", "")))
# an "equivalent" mutant that a test kills was not equivalent: the argument is wrong
wrong = [m for m, o, _ in results if o == "killed" and m.get("expect") == "equivalent"]
for m in wrong:
    print("KILLED BUT MARKED EQUIVALENT %s: %s" % (m["id"], m.get("why", "")))
surv += wrong
for m in surv:
    print("SURVIVOR %s (%s): %s" % (m["id"], m["file"], m["what"]))
unconf = [(m, by) for m, o, by in results if o == "unconfirmed"]
for m, by in unconf:
    print("UNCONFIRMED %s (%s): killed only by tests that fail unmutated too (%s)" % (m["id"], m["file"], by))
eq = [m for m, o, _ in results if o == "survived" and m.get("expect") == "equivalent"]
for m in eq:
    print("equivalent %s: %s" % (m["id"], m.get("why", "")))
sys.exit(1 if (args.strict and (surv or unconf)) else 0)
