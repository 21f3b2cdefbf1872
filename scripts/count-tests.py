#!/usr/bin/env python3
"""Counts test cases in a Meson build's meson-logs/testlog.json.

A CMocka executable counts its own cases ("[  PASSED  ] N test(s)." and
"[  FAILED  ] N test(s)"); any other test (scripts) counts as one case. A
CMocka test that failed without printing a summary (a crash, a timeout)
counts as one failure. Prints "PASSED FAILED" on one line."""
import json
import re
import sys

passed = failed = 0
try:
    with open(sys.argv[1], encoding="utf-8") as f:
        lines = [l for l in f if l.strip()]
except OSError as e:
    print(f"count-tests: {e}", file=sys.stderr)
    print("0 1")
    sys.exit(0)
for line in lines:
    t = json.loads(line)
    out = (t.get("stdout") or "") + (t.get("stderr") or "")
    ok = t.get("result") in ("OK", "EXPECTEDFAIL")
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
print(passed, failed)
