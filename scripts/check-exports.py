#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The public API is what include/ccal/*.h declares: every function whose
name starts with ccal_ and does not end in '_' (the trailing underscore marks
the library's internals, src/ccal_internal.h).

  check-exports.py --map      write src/cornercal.map, the version script that
                              makes the shared library export exactly those
  check-exports.py --check    exit 1 when src/cornercal.map is not up to date
  check-exports.py LIB.so     exit 1 unless the functions LIB.so exports
                              (nm -D) are exactly the public API
"""
import os
import re
import subprocess
import sys

top = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
inc = os.path.join(top, "include", "ccal")
names = set()
for h in sorted(os.listdir(inc)):
    if h.endswith(".h"):
        text = re.sub(r"/\*.*?\*/", " ", open(os.path.join(inc, h)).read(), flags=re.S)
        text = re.sub(r"^\s*#.*$", " ", text, flags=re.M)  # macros are not functions
        for m in re.finditer(r"\b(ccal_\w+)\s*\(", text):
            if not m.group(1).endswith("_"):
                names.add(m.group(1))
names = sorted(names)
mapfile = os.path.join(top, "src", "cornercal.map")
body = ("/* SPDX-License-Identifier: MIT */\n"
        "/* The shared library's exports: the public API of include/ccal/*.h\n"
        " * (written by scripts/check-exports.py --map; the test command checks it). */\n"
        "CORNERCAL_0 {\n  global:\n" + "".join("    %s;\n" % n for n in names) + "  local:\n    *;\n};\n")
arg = sys.argv[1] if len(sys.argv) > 1 else ""
if arg == "--map":
    open(mapfile, "w").write(body)
    print("check-exports: %d functions -> src/cornercal.map" % len(names))
elif arg == "--check":
    if not os.path.exists(mapfile) or open(mapfile).read() != body:
        sys.exit("check-exports: src/cornercal.map is not the headers' API (run scripts/check-exports.py --map)")
    print("check-exports: src/cornercal.map lists the %d public functions" % len(names))
elif arg:
    out = subprocess.run(["nm", "-D", "--defined-only", arg], capture_output=True, text=True, check=True).stdout
    exported = sorted({l.split()[-1].split("@")[0] for l in out.splitlines() if len(l.split()) >= 3
                       and l.split()[1] in "TtWi"})
    extra = [n for n in exported if n not in names]
    missing = [n for n in names if n not in exported]
    if extra or missing:
        print("check-exports: %s exports %d functions not in the API: %s" % (arg, len(extra), " ".join(extra[:20])))
        print("check-exports: and lacks %d of the API: %s" % (len(missing), " ".join(missing[:20])))
        sys.exit(1)
    print("check-exports: %s exports exactly the %d public functions" % (os.path.basename(arg), len(names)))
else:
    sys.exit(__doc__)
