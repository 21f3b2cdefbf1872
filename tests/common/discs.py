# SPDX-License-Identifier: MIT
"""Renders 8-bit grey frames of bright discs with known sub-pixel centres:
a soft edge 1.5 px wide, 4 x 4 supersampling, optional Gaussian noise.
Shared by the Python tests of the tools and ports (the C detection test has
its own renderer in tests/unit/test_detect.c)."""
import math

def render(w, h, centres, radius=5.0, bg=20.0, amp=200.0, sigma=0.0, rng=None):
    img = [[bg] * w for _ in range(h)]
    for (cx, cy) in centres:
        for y in range(max(0, int(cy - radius - 2)), min(h, int(cy + radius + 3))):
            for x in range(max(0, int(cx - radius - 2)), min(w, int(cx + radius + 3))):
                c = 0.0
                for sy in range(4):
                    for sx in range(4):
                        d = math.hypot(x - 0.375 + 0.25 * sx - cx, y - 0.375 + 0.25 * sy - cy)
                        c += min(1.0, max(0.0, (radius + 0.75 - d) / 1.5))
                img[y][x] = bg + amp * c / 16.0
    out = bytearray()
    for row in img:
        for v in row:
            if sigma > 0:
                v += rng.gauss(0.0, sigma)
            v = math.floor(v + 0.5)
            out.append(0 if v < 0 else 255 if v > 255 else int(v))
    return bytes(out)
