#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes the operator sweep of the mutation catalogue,
tests/mutation/operators.jsonl, from the sources in src/.

Every code line (comments and preprocessor lines left out) is scanned for
these operator sites; each site gives one mutant that changes only it:
  rel    <  <=  >  >=  ==  !=   (each to its neighbour: < to <=, == to != ...)
  logic  && to ||, || to &&
  arith  binary + - * / and += -= to the opposite operator
  sign   a unary minus removed
  const  CCAL_R(c) to CCAL_R(c x 1.01) (c not 0), an index [.. + k] to k + 1
A fixed-seed sample of at most --per-module sites per file is kept, so the
catalogue is reproducible; ids name the file, line and column at generation.
An existing catalogue is updated, not redrawn: a mutant whose line text is
still at its line, or elsewhere in its file (the nearest copy of a repeated
line), keeps its id and annotations ("expect":
"equivalent" and its "why") with the line number moved; one whose line is
gone is dropped; a module with fewer than --per-module mutants (a new file,
or after drops) gets new sites from the same seeded draw.

Usage: python3 scripts/gen-mutants.py [--per-module N] [--seed S] [--redraw]
  --redraw   ignore the existing catalogue and draw every module afresh"""
import argparse, json, os, random, re

top = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument("--per-module", type=int, default=20)
ap.add_argument("--seed", type=int, default=2026)
ap.add_argument("--redraw", action="store_true")
args = ap.parse_args()
out = os.path.join(top, "tests", "mutation", "operators.jsonl")

old = []
if os.path.exists(out) and not args.redraw:
    old = [json.loads(l) for l in open(out) if l.strip()]

REL = {"<=": "<", ">=": ">", "==": "!=", "!=": "=="}


def code_part(line, in_comment):
    """The line with comments blanked (same length), and the comment state."""
    s = list(line)
    i = 0
    while i < len(s):
        if in_comment:
            j = line.find("*/", i)
            end = len(s) if j < 0 else j + 2
            for k in range(i, end):
                s[k] = " "
            if j < 0:
                return "".join(s), True
            in_comment, i = False, end
        elif line.startswith("/*", i):
            in_comment = True
        elif line.startswith("//", i):
            for k in range(i, len(s)):
                s[k] = " "
            break
        elif s[i] == '"':
            j = i + 1
            while j < len(s) and s[j] != '"':
                j += 2 if s[j] == "\\" else 1
            for k in range(i, min(j + 1, len(s))):
                s[k] = " "
            i = j + 1
        else:
            i += 1
    return "".join(s), in_comment


def sites(code):
    """(column, length, replacement, operator) for each site in a code line."""
    res = []
    for m in re.finditer(r"<=|>=|==|!=", code):
        res.append((m.start(), 2, REL[m.group()], "rel"))
    for m in re.finditer(r"(?<![<>\-=])([<>])(?![<>=])", code):
        c = m.start()
        if code[c] == ">" and c > 0 and code[c - 1] == "-":
            continue
        res.append((c, 1, code[c] + "=", "rel"))
    for m in re.finditer(r"&&|\|\|", code):
        res.append((m.start(), 2, "||" if m.group() == "&&" else "&&", "logic"))
    for m in re.finditer(r"(?<=[\w\)\]]) ([-+*/]) (?=[\w(\-])", code):
        op = m.group(1)
        res.append((m.start(1), 1, {"+": "-", "-": "+", "*": "/", "/": "*"}[op], "arith"))
    for m in re.finditer(r" ([-+])= ", code):
        res.append((m.start(1), 1, "-" if m.group(1) == "+" else "+", "arith"))
    for m in re.finditer(r"(?:[(=,]|return) ?(-)(?=[A-Za-z_(])", code):
        res.append((m.start(1), 1, "", "sign"))
    for m in re.finditer(r"CCAL_R\(([0-9.eE+-]+)\)", code):
        v = float(m.group(1))
        if v != 0:
            res.append((m.start(), len(m.group()), "CCAL_R(%.17g)" % (v * 1.01), "const"))
    for m in re.finditer(r"(\[[^\[\]]*[+-] )([0-9]+)\]", code):
        c = m.start(2)
        res.append((c, len(m.group(2)), str(int(m.group(2)) + 1), "const"))
    return res


cat = []
for name in sorted(os.listdir(os.path.join(top, "src"))):
    if not name.endswith(".c") or name == "status.c":
        continue
    rel = "src/" + name
    lines = open(os.path.join(top, rel)).read().split("\n")
    kept = []
    for m in old:
        if m["file"] != rel:
            continue
        hits = [i for i, l in enumerate(lines, 1) if l == m["find"]]
        near = sorted(hits, key=lambda h: abs(h - m["line"]))
        if m["line"] in hits:
            kept.append(m)  # where it was
        elif len(hits) == 1 or (len(near) > 1 and abs(near[0] - m["line"]) < abs(near[1] - m["line"])):
            m["line"] = near[0]  # moved: the nearest copy of its text
            kept.append(m)
        else:
            print("gen-mutants: dropped %s (its line is %s)" % (m["id"], "gone" if not hits else "repeated"))
    found, in_c = [], False
    for ln, line in enumerate(lines, 1):
        code, in_c = code_part(line, in_c)
        if not code.strip() or code.lstrip().startswith("#"):
            continue
        for col, n, rep, op in sites(code):
            found.append((ln, col, line, line[:col] + rep + line[col + n:], op))
    random.Random("%s:%d" % (name, args.seed)).shuffle(found)
    have = {(m["find"], m["replace"]) for m in kept}
    ids = {m["id"] for m in kept}
    for ln, col, line, mut, op in found:
        if len(kept) >= args.per_module:
            break
        if (line, mut) in have:
            continue
        mid = "%s:%d:%d" % (name[:-2], ln, col + 1)
        while mid in ids:
            mid += "+"
        kept.append({"id": mid, "file": rel, "line": ln, "find": line, "replace": mut,
                     "what": "%s at line %d col %d" % (op, ln, col + 1)})
        have.add((line, mut))
        ids.add(mid)
    cat += sorted(kept, key=lambda m: m["line"])
with open(out, "w") as f:
    for m in cat:
        f.write(json.dumps(m) + "\n")
print("gen-mutants: %d mutants in %d modules -> %s" % (len(cat), len({m["file"] for m in cat}), out))
