# SPDX-License-Identifier: MIT
"""A pinhole camera in plain Python for scenes rendered by the tests and the
bundled demo data: Rodrigues' formula, the projection u = cu + f x/z, and
the same through OpenCV's radial-tangential lens (k1 k2 p1 p2 k3)."""
import math


def rodrigues(r):
    th = math.sqrt(sum(x * x for x in r))
    if th < 1e-15:
        return [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    k = [x / th for x in r]
    c, s = math.cos(th), math.sin(th)
    K = [[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]]
    return [[c * (i == j) + s * K[i][j] + (1 - c) * k[i] * k[j] for j in range(3)] for i in range(3)]


def project(cu, cv, f, r, t, X):
    R = rodrigues(r)
    x = [sum(R[i][j] * X[j] for j in range(3)) + t[i] for i in range(3)]
    return cu + f * x[0] / x[2], cv + f * x[1] / x[2]


def project_radtan(fx, fy, cx, cy, dist, r, t, X):
    R = rodrigues(r)
    x = [sum(R[i][j] * X[j] for j in range(3)) + t[i] for i in range(3)]
    a, b = x[0] / x[2], x[1] / x[2]
    k1, k2, p1, p2, k3 = dist
    r2 = a * a + b * b
    rad = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2
    xd = a * rad + 2 * p1 * a * b + p2 * (r2 + 2 * a * a)
    yd = b * rad + p1 * (r2 + 2 * b * b) + 2 * p2 * a * b
    return cx + fx * xd, cy + fy * yd
