# SPDX-License-Identifier: MIT
"""Shared by the Python tests and seed writers that handle ccal-corner
observation files (docs/corner-file.md)."""

def without_image3(text):
    """The same file with every 8-field point row cut to its first 6 fields
    (id, X, Y, Z, u4, v4): a file without image 3."""
    rows, inpts = [], False
    for line in text.splitlines(True):
        tok = line.split("#")[0].split()
        if tok[:1] == ["points"]:
            inpts = True
        elif tok[:1] == ["end"]:
            inpts = False
        elif inpts and len(tok) == 8:
            line = " ".join(tok[:6]) + "\n"
        rows.append(line)
    return "".join(rows)
