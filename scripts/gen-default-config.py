#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes include/ccal/config.h, the configuration header of builds without
Meson: include/ccal/config.h.in with the defaults of meson_options.txt and
the version of meson.build, and the first comment replaced. With --check,
compares instead and exits 1 when the committed file differs.
Usage: python3 scripts/gen-default-config.py [--check]"""
import os
import re
import sys

top = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
tmpl = open(os.path.join(top, "include", "ccal", "config.h.in")).read()
opts = open(os.path.join(top, "meson_options.txt")).read()
proj = open(os.path.join(top, "meson.build")).read()


def default(name):
    m = re.search(r"option\('%s',[^)]*?value: '?([\w.]+)'?" % name, opts, re.S)
    if m is None:
        sys.exit("gen-default-config: no default for option %s" % name)
    return m.group(1)


version = re.search(r"version: '(\d+)\.(\d+)\.(\d+)'", proj).groups()
values = {
    "CCAL_REAL_IS_FLOAT": "1" if default("real") == "float" else "0",
    "CCAL_MAX_POINTS": default("max_points"),
    "CCAL_MAX_CAMERAS": default("max_cameras"),
    "CCAL_MAX_VIEWS": default("max_views"),
    "CCAL_MAX_UNKNOWN_POINTS": default("max_unknown_points"),
    "CCAL_VERSION_MAJOR_": version[0],
    "CCAL_VERSION_MINOR_": version[1],
    "CCAL_VERSION_PATCH_": version[2],
    "CCAL_VERSION_STRING": '"%s.%s.%s"' % version,
}
head = """/* cornercal build configuration for builds without Meson: the defaults
 * (double precision, the limits of meson_options.txt), written from
 * config.h.in by scripts/gen-default-config.py (the test command checks it).
 * A Meson build generates its own ccal/config.h, which comes first on the
 * include path and is the one installed. Firmware sets other values with a
 * header of its own (CCAL_USER_CONFIG_FILE) or -D flags: README, "Building
 * without Meson". */"""
spdx = ""
if tmpl.startswith("/* SPDX-"):
    spdx, _, tmpl = tmpl.partition("\n")
    spdx += "\n"
out = spdx + re.sub(r"\A/\*.*?\*/", lambda m: head, tmpl, count=1, flags=re.S)
for k, v in values.items():
    out = out.replace("@%s@" % k, v)
if "@" in out:
    sys.exit("gen-default-config: an unreplaced @...@ in config.h.in")
path = os.path.join(top, "include", "ccal", "config.h")
if "--check" in sys.argv:
    if not os.path.exists(path) or open(path).read() != out:
        print("gen-default-config: include/ccal/config.h differs from config.h.in with the defaults "
              "(run python3 scripts/gen-default-config.py)")
        sys.exit(1)
    print("gen-default-config: include/ccal/config.h matches config.h.in with the defaults")
else:
    with open(path, "w") as f:
        f.write(out)
