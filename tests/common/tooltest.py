# SPDX-License-Identifier: MIT
"""What the Python tests of one tool share: the tool and its emulator
(CCAL_TOOL_WRAPPER), the build's precision (CCAL_REAL), a scratch directory
removed on every exit, and failure bookkeeping."""
import atexit, os, shlex, shutil, subprocess, sys, tempfile


class ToolTest:
    def __init__(self, tool, prefix, timeout=120):
        self.tool = tool
        self.wrapper = shlex.split(os.environ.get("CCAL_TOOL_WRAPPER", ""))
        self.flt = os.environ.get("CCAL_REAL", "double") == "float"
        self.tmp = tempfile.mkdtemp(prefix=prefix)
        atexit.register(shutil.rmtree, self.tmp, True)
        self.timeout = timeout
        self.failures = []

    def run(self, *args):
        return subprocess.run(self.wrapper + [self.tool] + list(args), capture_output=True, text=True,
                              timeout=self.timeout)

    def check(self, cond, what):
        if not cond:
            self.failures.append(what)
            print("FAIL:", what)

    def path(self, name):
        return os.path.join(self.tmp, name)

    def finish(self):
        print("%d failure(s)" % len(self.failures))
        sys.exit(1 if self.failures else 0)
