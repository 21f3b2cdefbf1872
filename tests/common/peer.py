# SPDX-License-Identifier: MIT
"""The peer for the host tests: OpenCV and numpy from Debian's python3-opencv
(and python3-yaml), which live in the system's /usr/bin/python3. A test
imports require() first: with another python3 first on PATH it re-runs the
test under /usr/bin/python3; with neither it exits 77 (SKIP, which the test
command counts as a failure) naming the packages."""
import os, sys


def require(*modules):
    try:
        return [__import__(m) for m in modules]
    except ImportError:
        if os.path.exists("/usr/bin/python3") and sys.executable != "/usr/bin/python3":
            os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
        print("SKIP: %s not importable (scripts/deps.sh test installs python3-opencv, python3-numpy, "
              "python3-yaml)" % ", ".join(modules))
        sys.exit(77)
