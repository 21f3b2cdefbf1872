#!/usr/bin/env python3
"""Every source, header, script and build file of the repository carries the
licence line: "SPDX-License-Identifier: MIT" in its first comment (after a
#! line). Lists the files without it and exits 1; --fix adds it.
Usage: python3 scripts/check-spdx.py [--fix]"""
import os
import subprocess
import sys

TAG = "SPDX-License-Identifier: MIT"
C_LIKE = (".c", ".h", ".h.in")
HASH = (".py", ".sh", ".ini", "meson.build", "meson_options.txt")

top = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
files = subprocess.run(["git", "-C", top, "ls-files"], capture_output=True, text=True, check=True).stdout.split()
missing = []
for f in files:
    if f.startswith("tests/fuzz/corpus/"):
        continue
    c = f.endswith(C_LIKE)
    h = f.endswith(HASH)
    if not (c or h):
        continue
    path = os.path.join(top, f)
    text = open(path).read()
    if TAG in "\n".join(text.splitlines()[:3]):
        continue
    missing.append(f)
    if "--fix" in sys.argv:
        if c:
            text = "/* %s */\n" % TAG + text
        elif text.startswith("#!"):
            first, _, rest = text.partition("\n")
            text = first + "\n# %s\n" % TAG + rest
        else:
            text = "# %s\n" % TAG + text
        with open(path, "w") as fh:
            fh.write(text)
if missing and "--fix" not in sys.argv:
    print("check-spdx: %d files without '%s':" % (len(missing), TAG))
    for f in missing:
        print("  " + f)
    sys.exit(1)
print("check-spdx: %s" % ("added the licence line to %d files" % len(missing) if missing else
                           "every source, header, script and build file has the licence line"))
