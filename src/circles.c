/* SPDX-License-Identifier: MIT */
/* Circle grids from blobs; see ccal/circles.h. */
#include <string.h>

#include "ccal/circles.h"
#include "ccal_internal.h"

#define NONE_ INT16_MIN

typedef struct grid_ {
    int cols, rows, asym;
    ccal_real gate_ratio; /* the second step at most this many times the first */
} grid_;

/* the lattice member at cell (p, q), or -1 */
static int cell_(const ccal_circles_ws *ws, int m, int p, int q)
{
    int h;
    for (h = 0; h < m; h++) {
        int k = ws->member[h];
        if (ws->gp[k] == p && ws->gq[k] == q) {
            return k;
        }
    }
    return -1;
}

/* areas within a factor 2 of each other (perspective shrinks neighbours little) */
static int alike_(const ccal_blob *a, const ccal_blob *b)
{
    return (uint64_t)a->area <= 2u * (uint64_t)b->area && (uint64_t)b->area <= 2u * (uint64_t)a->area;
}

/* The alike blob nearest seed s (not s, not skip; -1 none), its squared
 * distance in *dd. With e (a step, |e|^2 = d1): only those off e's line
 * (sin^2 of the angle >= 1/4) and within gate |e|. */
static int nearest_(const ccal_circles_ws *ws, int n, int s, int skip, const ccal_real *e, ccal_real d1,
                    ccal_real gate, ccal_real *dd)
{
    const ccal_blob *b = ws->blob;
    int k, bk = -1;
    *dd = CCAL_REAL_MAX_;
    for (k = 0; k < n; k++) {
        const ccal_real du = b[k].cx - b[s].cx, dv = b[k].cy - b[s].cy, d = du * du + dv * dv;
        int ok = k != s && k != skip && alike_(&b[k], &b[s]) && d < *dd;
        if (ok && e != NULL) {
            const ccal_real cr = e[0] * dv - e[1] * du;
            ok = CCAL_R(4) * cr * cr >= d1 * d && d <= gate * gate * d1;
        }
        if (ok) {
            *dd = d;
            bk = k;
        }
    }
    return bk;
}

/* The seed's steps: e1 to its nearest alike blob, e2 to the nearest alike
 * blob at least 30 deg off e1's line and at most gate_ratio |e1| away,
 * turned so that e1 x e2 > 0 (u right, v down: e2 clockwise of e1). */
static int basis_(const ccal_circles_ws *ws, int n, int s, const grid_ *g, ccal_real e[4])
{
    const ccal_blob *b = ws->blob;
    ccal_real d1, d2;
    const int n1 = nearest_(ws, n, s, -1, NULL, 0, 0, &d1);
    int n2;
    if (n1 < 0) {
        return 0;
    }
    e[0] = b[n1].cx - b[s].cx;
    e[1] = b[n1].cy - b[s].cy;
    n2 = nearest_(ws, n, s, n1, e, d1, g->gate_ratio, &d2);
    if (n2 < 0) {
        return 0;
    }
    e[2] = b[n2].cx - b[s].cx;
    e[3] = b[n2].cy - b[s].cy;
    if (e[0] * e[3] - e[1] * e[2] < CCAL_R(0)) {
        e[2] = -e[2];
        e[3] = -e[3];
    }
    return 1;
}

/* Grows the lattice from seed s with steps e; returns its size. Each
 * cell's empty neighbour is predicted one step on, the step being the
 * one from the cell behind (or e), and taken when exactly one alike blob
 * outside the lattice lies within a third of the step. */
static int grow_(ccal_circles_ws *ws, int n, int s, const ccal_real e[4])
{
    static const int dir[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    const ccal_blob *b = ws->blob;
    int m = 1, head, k;
    for (k = 0; k < n; k++) {
        ws->gp[k] = ws->gq[k] = NONE_;
    }
    ws->member[0] = (int16_t)s;
    ws->gp[s] = ws->gq[s] = 0;
    for (head = 0; head < m; head++) {
        int i = ws->member[head], d;
        for (d = 0; d < 4; d++) {
            int tp = ws->gp[i] + dir[d][0], tq = ws->gq[i] + dir[d][1], back, best = -1, cnt = 0;
            ccal_real su, sv, pu, pv, g2;
            if (tp <= -CCAL_DETECT_MAX_BLOBS || tp >= CCAL_DETECT_MAX_BLOBS || tq <= -CCAL_DETECT_MAX_BLOBS ||
                tq >= CCAL_DETECT_MAX_BLOBS || cell_(ws, m, tp, tq) >= 0) {
                continue;
            }
            back = cell_(ws, m, ws->gp[i] - dir[d][0], ws->gq[i] - dir[d][1]);
            if (back >= 0) {
                su = b[i].cx - b[back].cx;
                sv = b[i].cy - b[back].cy;
            } else {
                su = (ccal_real)dir[d][0] * e[0] + (ccal_real)dir[d][1] * e[2];
                sv = (ccal_real)dir[d][0] * e[1] + (ccal_real)dir[d][1] * e[3];
            }
            pu = b[i].cx + su;
            pv = b[i].cy + sv;
            g2 = (su * su + sv * sv) / CCAL_R(9);
            for (k = 0; k < n; k++) {
                ccal_real du = b[k].cx - pu, dv = b[k].cy - pv;
                if (ws->gp[k] == NONE_ && du * du + dv * dv <= g2 && alike_(&b[k], &b[i])) {
                    best = k;
                    cnt++;
                }
            }
            if (cnt == 1) {
                ws->gp[best] = (int16_t)tp;
                ws->gq[best] = (int16_t)tq;
                ws->member[m++] = (int16_t)best;
            }
        }
    }
    return m;
}

/* the pattern's cell (j, i) of member k in reading r (0..3: the lattice
 * turned r quarters); the asymmetric grid is read in its diagonals
 * a = p - q, b = p + q (an orientation-preserving map) */
static void turn_(const ccal_circles_ws *ws, int k, int r, int asym, int *x, int *y)
{
    int p = ws->gp[k], q = ws->gq[k], a, b;
    a = asym ? p - q : p;
    b = asym ? p + q : q;
    switch (r) {
    case 0:
        *x = a;
        *y = b;
        break;
    case 1:
        *x = -b;
        *y = a;
        break;
    case 2:
        *x = -a;
        *y = -b;
        break;
    default:
        *x = b;
        *y = -a;
        break;
    }
}

/* Reads the m-member lattice as the pattern in reading r: idx[h] is
 * member h's index in the row-major order; 0 when it is not the pattern. */
static int read_(const ccal_circles_ws *ws, int m, int r, const grid_ *g, int16_t *idx)
{
    int h, x, y, y0 = INT16_MAX, x0 = INT16_MAX;
    for (h = 0; h < m; h++) {
        turn_(ws, ws->member[h], r, g->asym, &x, &y);
        y0 = y < y0 ? y : y0;
    }
    for (h = 0; h < m; h++) {
        turn_(ws, ws->member[h], r, g->asym, &x, &y);
        if (y == y0) {
            x0 = x < x0 ? x : x0;
        }
    }
    for (h = 0; h < m; h++) {
        int i, j;
        turn_(ws, ws->member[h], r, g->asym, &x, &y);
        i = y - y0;
        j = x - x0;
        if (g->asym) {
            /* row i starts at x0 + i % 2, a step of 2 along it; x - x0 has
             * the parity of i (a + b = 2 p), so j is even */
            j -= i & 1;
            if (j < 0) {
                return 0;
            }
            j /= 2;
        }
        if (i >= g->rows || j < 0 || j >= g->cols) {
            return 0;
        }
        idx[h] = (int16_t)(i * g->cols + j);
    }
    return 1; /* m == cols rows distinct cells, each in range: every cell once */
}

/* how nearly the rows of reading idx run to the right: the u part of
 * sum (j - mean j) x over the members, normalised */
static ccal_real rightward_(const ccal_circles_ws *ws, int m, const int16_t *idx, int cols)
{
    ccal_real du = CCAL_R(0), dv = CCAL_R(0), jm = CCAL_R(0.5) * (ccal_real)(cols - 1), nn;
    int h;
    for (h = 0; h < m; h++) {
        const ccal_blob *b = &ws->blob[ws->member[h]];
        ccal_real wj = (ccal_real)(idx[h] % cols) - jm;
        du += wj * b->cx;
        dv += wj * b->cy;
    }
    nn = ccal_sqrt_(du * du + dv * dv);
    return nn > CCAL_R(0) ? du / nn : CCAL_R(-2);
}

/* The lattice as the pattern: the readings that fit, the most rightward
 * chosen (the first of equals); uv filled. Returns the number that fit. */
static int order_(ccal_circles_ws *ws, int m, const grid_ *g, ccal_real *uv)
{
    int16_t *idx = ws->idx, *pick = ws->pick;
    ccal_real best = CCAL_R(-3);
    int r, h, fits = 0;
    for (r = 0; r < 4; r++) {
        ccal_real sc;
        if (!read_(ws, m, r, g, idx)) {
            continue;
        }
        fits++;
        sc = rightward_(ws, m, idx, g->cols);
        if (sc > best) {
            best = sc;
            memcpy(pick, idx, sizeof(int16_t) * (size_t)m);
        }
    }
    for (h = 0; fits > 0 && h < m; h++) {
        const ccal_blob *b = &ws->blob[ws->member[h]];
        uv[2 * pick[h]] = b->cx;
        uv[2 * pick[h] + 1] = b->cy;
    }
    return fits;
}

/* the median blob area (the lower middle one) */
static uint32_t median_area_(const ccal_blob *b, int n)
{
    int i, k;
    for (i = 0; i < n; i++) {
        int below = 0, same = 0;
        for (k = 0; k < n; k++) {
            below += b[k].area < b[i].area;
            same += b[k].area == b[i].area;
        }
        if (2 * below <= n - 1 && 2 * (below + same) >= n - 1) {
            return b[i].area;
        }
    }
    return n > 0 ? b[0].area : 1u;
}

/* One level: seeds by nearness of area to the median, each grown and read.
 * Returns the number of readings that fit (0: none). */
static int level_(ccal_real *uv, ccal_circles_result *res, ccal_circles_ws *ws, int n, const grid_ *g,
                  int max_seeds)
{
    uint32_t med = median_area_(ws->blob, n);
    int tries;
    memset(ws->used, 0, sizeof ws->used);
    for (tries = 0; tries < max_seeds; tries++) {
        ccal_real e[4], bestr = CCAL_REAL_MAX_;
        int k, s = -1, m, fits;
        for (k = 0; k < n; k++) {
            ccal_real a = (ccal_real)ws->blob[k].area, md = (ccal_real)med, rr;
            rr = a > md ? a / md : md / a;
            if (!ws->used[k] && rr < bestr) {
                bestr = rr;
                s = k;
            }
        }
        if (s < 0) {
            break;
        }
        ws->used[s] = 1;
        res->seeds++;
        if (!basis_(ws, n, s, g, e)) {
            continue;
        }
        m = grow_(ws, n, s, e);
        res->found = m > res->found ? m : res->found;
        if (m != g->cols * g->rows) {
            continue;
        }
        fits = order_(ws, m, g, uv);
        if (fits > 0) {
            return fits;
        }
    }
    return 0;
}

/* blobs at level T (0: Otsu's), none within 2 px of the frame's edge; a
 * full blob buffer raises the smallest area (up to 4 doublings); *T
 * receives the level used */
static ccal_status blobs_(ccal_circles_ws *ws, int *n, int *T, const uint8_t *img, int w, int h, size_t stride,
                          const ccal_circles_cfg *c)
{
    ccal_detect_cfg d;
    int dbl;
    memset(&d, 0, sizeof d);
    d.threshold = *T;
    d.dark = !c->bright;
    d.min_area = c->min_area;
    d.min_roundness = c->min_roundness;
    d.reject_border = 1;
    for (dbl = 0; dbl <= 4; dbl++) {
        ccal_status s = ccal_detect(ws->blob, CCAL_DETECT_MAX_BLOBS, n, T, &ws->det, img, w, h, stride, &d);
        if (s == CCAL_OK) {
            /* a circle cut by the edge can leave a blob a pixel inside it */
            int k, m = 0;
            for (k = 0; k < *n; k++) {
                const ccal_blob *b = &ws->blob[k];
                if (b->x0 >= 2 && b->y0 >= 2 && (int)b->x1 + 2 < w && (int)b->y1 + 2 < h) {
                    ws->blob[m++] = *b;
                }
            }
            *n = m;
            return s;
        }
        if (*n == 0) {
            return s; /* runs beyond CCAL_DETECT_MAX_RUNS: no blobs */
        }
        /* no wrap: more than 64 blobs of min_area fit in 2^32 px, so min_area
         * < 2^26 and 4 doublings stay below 2^30 */
        d.min_area *= 2u;
    }
    return CCAL_E_RANGE;
}

ccal_status ccal_circles_find(ccal_real *uv, ccal_circles_result *res, ccal_circles_ws *ws, const uint8_t *img,
                              int width, int height, size_t stride, int cols, int rows,
                              const ccal_circles_cfg *cfg)
{
    ccal_circles_result r0;
    ccal_circles_cfg c;
    grid_ g;
    int lo = -1, hi = -1, levels, t, ntried = 0;
    uint8_t tried[32]; /* the levels tried (1..255) */
    ccal_status st;
    if (res == NULL) {
        res = &r0;
    }
    memset(res, 0, sizeof *res);
    memset(&c, 0, sizeof c);
    if (cfg != NULL) {
        c = *cfg;
    }
    if (uv == NULL || ws == NULL || img == NULL || width < 1 || height < 1 || width > 65535 || height > 65535 ||
        stride < (size_t)width || cols < 3 || rows < 3 || cols > CCAL_DETECT_MAX_BLOBS / 3 || rows > CCAL_DETECT_MAX_BLOBS / 3 ||
        cols * rows > CCAL_DETECT_MAX_BLOBS || (c.asymmetric != 0 && c.asymmetric != 1) ||
        (c.bright != 0 && c.bright != 1) || c.threshold < 0 || c.threshold > 255 || c.max_thresholds < 0 ||
        c.max_thresholds > 32 || c.max_seeds < 0 || c.max_seeds > CCAL_DETECT_MAX_BLOBS ||
        !isfinite(c.min_roundness) || c.min_roundness < CCAL_R(0) || c.min_roundness > CCAL_R(1)) {
        res->status = CCAL_E_INVALID;
        return CCAL_E_INVALID;
    }
    levels = c.threshold > 0 ? 1 : (c.max_thresholds > 0 ? c.max_thresholds : 8);
    c.max_seeds = c.max_seeds > 0 ? c.max_seeds : 16;
    c.min_area = c.min_area > 0 ? c.min_area : 9u;
    c.min_roundness = c.min_roundness > CCAL_R(0) ? c.min_roundness : CCAL_R(0.3);
    g.cols = cols;
    g.rows = rows;
    g.asym = c.asymmetric;
    /* symmetric: the orthogonal neighbour (a diagonal one is sqrt 2 further);
     * asymmetric: the other diagonal, not the row's step (sqrt 2 further) */
    g.gate_ratio = c.asymmetric ? CCAL_R(1.3) : CCAL_R(2);
    for (t = 0; t < levels; t++) {
        int T = c.threshold, n = 0, k, dup = 0, fits;
        if (t > 0) {
            /* level t of levels - 1 spread over the 1..99 % grey range, from
             * the middle outwards */
            int step = (t + 1) / 2, side = (t & 1) ? 1 : -1;
            T = (lo + hi) / 2 + side * step * (hi - lo) / levels; /* lo..hi */
            T = T < 1 ? 1 : T;
        }
        for (k = 0; k < ntried; k++) {
            dup |= tried[k] == T; /* a narrow grey range repeats levels */
        }
        if (dup) {
            continue;
        }
        /* a level with more runs or blobs than fit is passed over */
        st = blobs_(ws, &n, &T, img, width, height, stride, &c);
        tried[ntried++] = (uint8_t)T;
        res->levels++;
        res->threshold = T;
        res->blobs = n;
        fits = st == CCAL_OK ? level_(uv, res, ws, n, &g, c.max_seeds) : 0;
        if (fits > 0) {
            res->symmetric = fits > 1;
            res->status = CCAL_OK;
            return CCAL_OK;
        }
        if (t == 0 && c.threshold == 0) {
            /* the grey range from Otsu's histogram (ccal_detect filled it) */
            uint64_t total = 0, acc = 0;
            int v;
            for (v = 0; v < 256; v++) {
                total += ws->det.hist[v];
            }
            for (v = 0; v < 256; v++) {
                acc += ws->det.hist[v];
                if (lo < 0 && acc * 100u > total) {
                    lo = v;
                }
                if (hi < 0 && acc * 100u >= total * 99u) {
                    hi = v;
                }
            }
            if (hi <= lo) {
                break; /* no contrast: no other level (lo is set: total > 0) */
            }
        }
    }
    res->status = CCAL_E_NO_SOLUTION;
    return CCAL_E_NO_SOLUTION;
}
