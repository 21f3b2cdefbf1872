#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The worst-case stack depth of every public entry point of the library,
from gcc's call graph with frame sizes (-fcallgraph-info=su, written next to
each object when the build has -Dstack_usage=N): depth(f) = frame(f) + the
deepest depth of what f calls. The library has no recursion and no calls
through pointers, so the graph is a DAG and the depth exact for what it
contains; calls into the C library (sqrtf, atan2f, logf, ...) and the
compiler's helpers are listed as external with the frame gcc cannot see.

Code: the bytes of library code reachable from the entry point (its call
graph's closure, sizes from nm on the archive built with
-ffunction-sections), which is what a firmware linking only that entry point
with --gc-sections keeps of the library (C library code not included).

Usage: stack-depth.py BUILD_DIR [--map src/cornercal.map] [--nm NM]
                      [--bound B] [--top N] [--markdown]
  --top N     print only the N deepest
  --bound B   exit 1 when an entry point's depth (without the external
              calls) exceeds B bytes
  --markdown  print the table as Markdown (docs/embedded.md)"""
import argparse, glob, os, re, subprocess, sys

top = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument("build")
ap.add_argument("--map", default=os.path.join(top, "src", "cornercal.map"))
ap.add_argument("--bound", type=int, default=0)
ap.add_argument("--nm", default="arm-none-eabi-nm")
ap.add_argument("--top", type=int, default=0)
ap.add_argument("--markdown", action="store_true")
args = ap.parse_args()

frame, edges, external = {}, {}, set()


def short(title):
    """a static function's title is 'path/file.c:name': keep 'file.c:name'
    (two modules may have statics of the same name)"""
    return os.path.basename(title)
node_rx = re.compile(r'node: \{ title: "([^"]+)" label: "[^\\"]*\\n([^"\\]*)(?:\\n(\d+) bytes \(([^)]*)\))?')
edge_rx = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
files = glob.glob(os.path.join(args.build, "src", "libcornercal.a.p", "*.ci"))
if not files:
    sys.exit("stack-depth: no .ci files under %s/src (build with -Dstack_usage=N and gcc >= 10)" % args.build)
for path in files:
    for line in open(path):
        m = node_rx.search(line)
        if m:
            name, where, size, kind = m.groups()
            name = short(name)
            if size is not None:
                frame[name] = (int(size), kind)
            elif name not in frame:
                external.add(name)
            continue
        m = edge_rx.search(line)
        if m:
            edges.setdefault(short(m.group(1)), set()).add(short(m.group(2)))
external -= set(frame)

public = [l.strip().rstrip(";") for l in open(args.map) if re.match(r"\s+ccal_\w+;", l)]
code = {}
try:
    out = subprocess.run([args.nm, "-S", os.path.join(args.build, "src", "libcornercal.a")], capture_output=True,
                         text=True, check=True).stdout
    for l in out.split("\n"):
        f = l.split()
        if len(f) == 4 and f[2] in "tT":
            code[f[3]] = code.get(f[3], 0) + int(f[1], 16)
except (OSError, subprocess.CalledProcessError):
    pass


def closure_code(f):
    seen, st, total = set(), [f], 0
    while st:
        g = st.pop()
        if g in seen:
            continue
        seen.add(g)
        total += code.get(g.split(":")[-1], 0)
        st.extend(h for h in edges.get(g, ()) if h in frame)
    return total
memo = {}


def depth(f):
    """(bytes, external callees reached, path) without recursion: an explicit stack"""
    order, seen, st = [], set(), [f]
    while st:  # post-order of the DAG below f
        g = st[-1]
        if g in seen:
            st.pop()
            if g not in memo:
                order.append(g)
                best = (0, set(), [])
                ext = set()
                for h in edges.get(g, ()):
                    if h in frame:
                        d = memo[h]
                        ext |= d[1]
                        if d[0] > best[0]:
                            best = d
                    else:
                        ext.add(h)
                memo[g] = (frame[g][0] + best[0], ext | best[1], [g] + best[2])
            continue
        seen.add(g)
        for h in edges.get(g, ()):
            if h in frame and h not in memo:
                st.append(h)
    return memo[f]


rows, worst = [], 0
for f in sorted(public):
    if f not in frame:
        continue
    d, ext, path = depth(f)
    lib = sorted(e for e in ext if not e.startswith("__aeabi") and not e.startswith("__"))
    rows.append((f, d, frame[f][0], " > ".join(path[1:4]) + (" ..." if len(path) > 4 else ""), lib,
                 closure_code(f)))
    worst = max(worst, d)
if args.markdown:
    print("| entry point | stack (B) | own frame (B) | code (B) | deepest path | C library calls |")
    print("|---|---|---|---|---|---|")
    for f, d, own, path, lib, c in rows:
        print("| `%s` | %d | %d | %d | %s | %s |" % (f, d, own, c, path or "—", ", ".join(lib) or "—"))
else:
    for f, d, own, path, lib, c in sorted(rows, key=lambda r: -r[1])[:args.top or None]:
        print("%-34s %5d B stack (own %3d) %6d B code  %s%s" % (f, d, own, c, path,
                                                               ("  + " + ",".join(lib)) if lib else ""))
print("stack-depth: %d public entry points, deepest %d B (C library frames not included)" % (len(rows), worst),
      file=sys.stderr)
if args.bound and worst > args.bound:
    sys.exit("stack-depth: %d B exceeds the bound of %d B" % (worst, args.bound))
