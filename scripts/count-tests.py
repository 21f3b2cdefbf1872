#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Counts test cases in a Meson build's meson-logs/testlog.json.

A CMocka executable counts its own cases ("[  PASSED  ] N test(s)." and
"[  FAILED  ] N test(s)"); any other test (scripts) counts as one case. A
CMocka test that failed without printing a summary (a crash, a timeout)
counts as one failure; so does a skipped test, a log line that is not JSON,
a missing log, and (with --expect N) every registered test that has no entry
in the log, and (with --min M) a configuration that registers fewer than M
tests (a dependency silently missing). Prints "PASSED FAILED" on one line;
the reasons for such failures go to stderr.
Usage: count-tests.py TESTLOG [--expect N] [--min M]"""
import json
import re
import sys

args = sys.argv[1:]
path = args[0] if args else ""
expect = int(args[args.index("--expect") + 1]) if "--expect" in args else None
minimum = int(args[args.index("--min") + 1]) if "--min" in args else None
passed = failed = 0
entries = 0
try:
    with open(path, encoding="utf-8") as f:
        lines = [l for l in f if l.strip()]
except OSError as e:
    print(f"count-tests: {e}", file=sys.stderr)
    print("0 1")
    sys.exit(0)
for line in lines:
    try:
        t = json.loads(line)
    except ValueError:
        print(f"count-tests: {path}: a line that is not JSON", file=sys.stderr)
        failed += 1
        continue
    entries += 1
    out = (t.get("stdout") or "") + (t.get("stderr") or "")
    ok = t.get("result") in ("OK", "EXPECTEDFAIL")
    if t.get("result") == "SKIP":
        print(f"count-tests: {t.get('name')} was skipped (a dependency is missing?)", file=sys.stderr)
    p = [int(n) for n in re.findall(r"\[  PASSED  \] (\d+) test", out)]
    q = [int(n) for n in re.findall(r"\[  FAILED  \] (\d+) test", out)]
    if p or q:
        passed += sum(p)
        failed += sum(q)
        if not ok and not q:
            failed += 1
    elif ok:
        passed += 1
    else:
        failed += 1
if expect is not None and entries < expect:
    print(f"count-tests: {expect} tests registered, {entries} in the log", file=sys.stderr)
    failed += expect - entries
if minimum is not None and (expect if expect is not None else entries) < minimum:
    print(f"count-tests: fewer tests than this configuration must have ({minimum})", file=sys.stderr)
    failed += 1
print(passed, failed)
