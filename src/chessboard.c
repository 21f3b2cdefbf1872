/* SPDX-License-Identifier: MIT */
/* Chessboard corners: saddle response, sub-pixel refinement, the lattice
 * and its order; see ccal/chessboard.h. */
#include <string.h>

#include "ccal/chessboard.h"
#include "ccal_chessboard_internal.h"
#include "ccal_internal.h"
#include "ccal_linalg.h"

#define R_ CCAL_CHESSBOARD_RADIUS
#define NC_ CCAL_CHESSBOARD_MAX_CAND
#define NONE_ INT16_MIN

/* the 16 samples on the circle of radius 5, a sixteenth of a turn apart */
static const int8_t ring_[16][2] = {{5, 0},  {5, 2},   {4, 4},   {2, 5},  {0, 5},  {-2, 5}, {-4, 4}, {-5, 2},
                                    {-5, 0}, {-5, -2}, {-4, -4}, {-2, -5}, {0, -5}, {2, -5}, {4, -4}, {5, -2}};

/* 5 times the ChESS response along row y, at x in [R_, width - R_) (0 at
 * the ends): 5 SR - 5 DR - |5 sum ring - 16 sum of the 5-pixel cross| (the
 * local-mean term without a division). Each ring sample is one row pointer
 * stepped along x, so the loop is the same integer arithmetic for every x
 * (an optimising compiler runs it in vector registers). */
static CCAL_NOINLINE_ void response_row_(int32_t *restrict out, const uint8_t *img, int stride, int width, int y)
{
    const uint8_t *r[16], *c = img + (size_t)y * (size_t)stride;
    const uint8_t *cu = c - stride, *cd = c + stride;
    int n, x;
    for (n = 0; n < 16; n++) {
        r[n] = c + (ptrdiff_t)ring_[n][1] * stride + ring_[n][0];
    }
    for (x = 0; x < R_; x++) {
        out[x] = 0;
        out[width - 1 - x] = 0;
    }
    for (x = R_; x < width - R_; x++) {
        const int32_t i0 = r[0][x], i1 = r[1][x], i2 = r[2][x], i3 = r[3][x], i4 = r[4][x], i5 = r[5][x];
        const int32_t i6 = r[6][x], i7 = r[7][x], i8 = r[8][x], i9 = r[9][x], i10 = r[10][x], i11 = r[11][x];
        const int32_t i12 = r[12][x], i13 = r[13][x], i14 = r[14][x], i15 = r[15][x];
        const int32_t sum = i0 + i1 + i2 + i3 + i4 + i5 + i6 + i7 + i8 + i9 + i10 + i11 + i12 + i13 + i14 + i15;
        const int32_t s0 = i0 + i8 - i4 - i12, s1 = i1 + i9 - i5 - i13, s2 = i2 + i10 - i6 - i14,
                      s3 = i3 + i11 - i7 - i15;
        const int32_t d0 = i0 - i8, d1 = i1 - i9, d2 = i2 - i10, d3 = i3 - i11, d4 = i4 - i12, d5 = i5 - i13,
                      d6 = i6 - i14, d7 = i7 - i15;
        const int32_t sr = (s0 < 0 ? -s0 : s0) + (s1 < 0 ? -s1 : s1) + (s2 < 0 ? -s2 : s2) + (s3 < 0 ? -s3 : s3);
        const int32_t dr = (d0 < 0 ? -d0 : d0) + (d1 < 0 ? -d1 : d1) + (d2 < 0 ? -d2 : d2) + (d3 < 0 ? -d3 : d3) +
                           (d4 < 0 ? -d4 : d4) + (d5 < 0 ? -d5 : d5) + (d6 < 0 ? -d6 : d6) + (d7 < 0 ? -d7 : d7);
        const int32_t cross = (int32_t)c[x] + c[x - 1] + c[x + 1] + cu[x] + cd[x];
        const int32_t mr = 5 * sum - 16 * cross;
        out[x] = 5 * sr - 5 * dr - (mr < 0 ? -mr : mr);
    }
}

/* keeps the candidate when there is room or it beats the weakest kept */
static void keep_(ccal_chessboard_ws *ws, int x, int y, int32_t score)
{
    int k, weakest = 0;
    if (ws->n < NC_) {
        k = ws->n++;
    } else {
        for (k = 1; k < NC_; k++) {
            weakest = ws->cand[k].score < ws->cand[weakest].score ? k : weakest;
        }
        if (score <= ws->cand[weakest].score) {
            return;
        }
        k = weakest;
    }
    ws->cand[k].u = (ccal_real)x;
    ws->cand[k].v = (ccal_real)y;
    ws->cand[k].score = score;
    ws->cand[k].gi = NONE_;
    ws->cand[k].gj = NONE_;
}

/* the response row by row (three kept) and its strict 3 x 3 maxima */
static CCAL_NOINLINE_ void candidates_(ccal_chessboard_ws *ws, const uint8_t *img, int width, int height,
                                       int stride, int32_t min_response)
{
    int x, y;
    ws->n = 0;
    for (y = R_; y < height - R_; y++) {
        int32_t *row = ws->resp[y % 3];
        response_row_(row, img, stride, width, y);
        if (y >= R_ + 2) { /* row y - 1 has both neighbours now */
            const int32_t *up = ws->resp[(y - 2) % 3], *mid = ws->resp[(y - 1) % 3], *dn = row;
            for (x = R_ + 1; x < width - R_ - 1; x++) {
                const int32_t c = mid[x];
                if (c >= min_response && c > mid[x - 1] && c >= mid[x + 1] && c > up[x - 1] && c > up[x] &&
                    c > up[x + 1] && c >= dn[x - 1] && c >= dn[x] && c >= dn[x + 1]) {
                    keep_(ws, x, y - 1, c);
                }
            }
        }
    }
}

/* gradient-orthogonality refinement of (u, v) (cv::cornerSubPix's
 * condition on the window resampled about the estimate by bilinear
 * interpolation, Gaussian weights exp(-d^2 / win^2), each term over |g|);
 * 0 when it leaves the window or the frame, or the system is singular */
static CCAL_NOINLINE_ int refine_(ccal_real *u, ccal_real *v, ccal_real *P, const uint8_t *img, int width,
                                  int height, int stride, int win)
{
    const ccal_real u0 = *u, v0 = *v;
    const int n = 2 * win + 3; /* the patch: the window and a ring for the gradients */
    ccal_real qu = u0, qv = v0, wg[33];
    int it, k;
    for (k = -win; k <= win; k++) {
        wg[k + win] = ccal_exp_(-(ccal_real)(k * k) / (ccal_real)(win * win));
    }
    for (it = 0; it < 20; it++) {
        int x0, y0, x, y;
        ccal_real fx, fy, a = CCAL_R(0), b = CCAL_R(0), c = CCAL_R(0), bu = CCAL_R(0), bv = CCAL_R(0), rb[2], dq[2], du, dv;
        /* the patch inside the frame: q at least win + 1 from its edges
         * (q >= 0 there, so the truncation is the floor) */
        if (!(qu >= (ccal_real)(win + 1) && qv >= (ccal_real)(win + 1) && qu < (ccal_real)(width - win - 2) &&
              qv < (ccal_real)(height - win - 2))) {
            return 0;
        }
        x0 = (int)qu;
        y0 = (int)qv;
        fx = qu - (ccal_real)x0;
        fy = qv - (ccal_real)y0;
        /* P(x, y) = I(q + (x - win - 1, y - win - 1)), bilinear */
        for (y = 0; y < n; y++) {
            const uint8_t *r0 = img + (size_t)(y0 + y - win - 1) * (size_t)stride + (size_t)(x0 - win - 1);
            const uint8_t *r1 = r0 + stride;
            for (x = 0; x < n; x++) {
                P[n * y + x] = (CCAL_R(1) - fy) * ((CCAL_R(1) - fx) * (ccal_real)r0[x] + fx * (ccal_real)r0[x + 1]) +
                               fy * ((CCAL_R(1) - fx) * (ccal_real)r1[x] + fx * (ccal_real)r1[x + 1]);
            }
        }
        for (y = 1; y < n - 1; y++) {
            const ccal_real py = (ccal_real)(y - win - 1);
            for (x = 1; x < n - 1; x++) {
                const ccal_real gx = CCAL_R(0.5) * (P[n * y + x + 1] - P[n * y + x - 1]);
                const ccal_real gy = CCAL_R(0.5) * (P[n * (y + 1) + x] - P[n * (y - 1) + x]);
                const ccal_real gn = ccal_sqrt_(gx * gx + gy * gy);
                /* each term over |g|: along an edge the estimate is then the
                 * |g|-weighted centre of the gradient profile, exact for a
                 * symmetric blur; cornerSubPix's g^2 weights put it up to
                 * 0.06 px off an edge a quarter-pixel from the pixel grid */
                const ccal_real w = gn > CCAL_R(0) ? wg[x - 1] * wg[y - 1] / gn : CCAL_R(0);
                const ccal_real px = (ccal_real)(x - win - 1);
                const ccal_real gxx = w * gx * gx, gxy = w * gx * gy, gyy = w * gy * gy;
                a += gxx;
                b += gxy;
                c += gyy;
                bu += gxx * px + gxy * py;
                bv += gxy * px + gyy * py;
            }
        }
        rb[0] = bu;
        rb[1] = bv;
        if (!ccal_solve_sym2_(a, b, c, rb, dq, CCAL_R(1))) {
            return 0;
        }
        du = dq[0]; /* the step from q */
        dv = dq[1];
        qu += du;
        qv += dv;
        if (!(ccal_fabs_(qu - u0) <= (ccal_real)win && ccal_fabs_(qv - v0) <= (ccal_real)win)) {
            return 0;
        }
        if (ccal_fabs_(du) < CCAL_R(0.01) && ccal_fabs_(dv) < CCAL_R(0.01)) {
            break;
        }
    }
    *u = qu;
    *v = qv;
    return 1;
}

/* the candidates strongest first (insertion sort: at most NC_) */
static void sort_(ccal_chessboard_ws *ws)
{
    int i, j;
    for (i = 1; i < ws->n; i++) {
        const ccal_chessboard_cand_ c = ws->cand[i];
        for (j = i; j > 0 && ws->cand[j - 1].score < c.score; j--) {
            ws->cand[j] = ws->cand[j - 1];
        }
        ws->cand[j] = c;
    }
}

static ccal_real dist2_(const ccal_chessboard_cand_ *a, ccal_real u, ccal_real v)
{
    return (a->u - u) * (a->u - u) + (a->v - v) * (a->v - v);
}

/* the candidate at lattice cell (i, j), or -1 */
static int at_(const ccal_chessboard_ws *ws, int i, int j)
{
    int k;
    for (k = 0; k < ws->n; k++) {
        if (ws->cand[k].gi == i && ws->cand[k].gj == j) {
            return k;
        }
    }
    return -1;
}

/* the two lattice steps at seed s from its four nearest candidates (two
 * opposite pairs, more than 30 degrees apart, of like length); 0 when
 * they are not */
int ccal_chessboard_seed_steps_(const ccal_chessboard_ws *ws, int s, ccal_real st[2][2])
{
    int near[4] = {-1, -1, -1, -1}, k, q, m, pa = -1;
    ccal_real d[4][2];
    const ccal_chessboard_cand_ *c = &ws->cand[s];
    for (k = 0; k < ws->n; k++) {
        ccal_real dk;
        if (k == s) {
            continue;
        }
        dk = dist2_(&ws->cand[k], c->u, c->v);
        for (q = 0; q < 4; q++) {
            if (near[q] < 0 || dk < dist2_(&ws->cand[near[q]], c->u, c->v)) {
                for (m = 3; m > q; m--) {
                    near[m] = near[m - 1];
                }
                near[q] = k;
                break;
            }
        }
    }
    if (near[3] < 0) {
        return 0;
    }
    for (k = 0; k < 4; k++) {
        d[k][0] = ws->cand[near[k]].u - c->u;
        d[k][1] = ws->cand[near[k]].v - c->v;
    }
    /* the partner of d0: the most nearly opposite */
    for (k = 1; k < 4; k++) {
        const ccal_real e0 = d[0][0] + d[k][0], e1 = d[0][1] + d[k][1];
        if (pa < 0 || e0 * e0 + e1 * e1 < (d[0][0] + d[pa][0]) * (d[0][0] + d[pa][0]) +
                                                (d[0][1] + d[pa][1]) * (d[0][1] + d[pa][1])) {
            pa = k;
        }
    }
    {
        const int o1 = pa == 1 ? 2 : 1, o2 = 6 - pa - o1;
        const ccal_real l0 = d[0][0] * d[0][0] + d[0][1] * d[0][1], l1 = d[o1][0] * d[o1][0] + d[o1][1] * d[o1][1];
        const ccal_real e0 = d[0][0] + d[pa][0], e1 = d[0][1] + d[pa][1];
        const ccal_real f0 = d[o1][0] + d[o2][0], f1 = d[o1][1] + d[o2][1];
        ccal_real cr;
        if (!(e0 * e0 + e1 * e1 < CCAL_R(0.1) * l0) || !(f0 * f0 + f1 * f1 < CCAL_R(0.1) * l1)) {
            return 0;
        }
        st[0][0] = CCAL_R(0.5) * (d[0][0] - d[pa][0]);
        st[0][1] = CCAL_R(0.5) * (d[0][1] - d[pa][1]);
        st[1][0] = CCAL_R(0.5) * (d[o1][0] - d[o2][0]);
        st[1][1] = CCAL_R(0.5) * (d[o1][1] - d[o2][1]);
        cr = st[0][0] * st[1][1] - st[0][1] * st[1][0];
        return cr * cr > CCAL_R(0.25) * l0 * l1 && l1 < CCAL_R(9) * l0 &&
               l0 < CCAL_R(9) * l1;
    }
}

/* the step from cell (i, j) towards (i + di, j + dj): from the node behind,
 * else from a neighbour across that has its own step, else the seed's */
static void step_of_(const ccal_chessboard_ws *ws, int n, int di, int dj, ccal_real st[2][2], ccal_real s[2])
{
    const ccal_chessboard_cand_ *c = &ws->cand[n];
    const int i = c->gi, j = c->gj;
    int m = at_(ws, i - di, j - dj), q;
    if (m >= 0) {
        s[0] = c->u - ws->cand[m].u;
        s[1] = c->v - ws->cand[m].v;
        return;
    }
    for (q = -1; q <= 1; q += 2) {
        const int a = at_(ws, i + (di == 0 ? q : 0), j + (dj == 0 ? q : 0));
        const int b = a >= 0 ? at_(ws, ws->cand[a].gi + di, ws->cand[a].gj + dj) : -1;
        if (b >= 0) {
            s[0] = ws->cand[b].u - ws->cand[a].u;
            s[1] = ws->cand[b].v - ws->cand[a].v;
            return;
        }
    }
    s[0] = (ccal_real)(di + dj) * st[di != 0 ? 0 : 1][0];
    s[1] = (ccal_real)(di + dj) * st[di != 0 ? 0 : 1][1];
}

/* grows the lattice from seed s, at most lim cells each way; each cell
 * takes the nearest free candidate within 0.4 steps of its prediction (of
 * two at the same distance the earlier, i.e. the stronger); returns the
 * cells taken */
CCAL_NOINLINE_ int ccal_chessboard_grow_(ccal_chessboard_ws *ws, int s, ccal_real st[2][2], int lim)
{
    static const int dirs[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    int head = 0, tail = 0, count = 1, k;
    for (k = 0; k < ws->n; k++) {
        ws->cand[k].gi = NONE_;
        ws->cand[k].gj = NONE_;
    }
    ws->cand[s].gi = 0;
    ws->cand[s].gj = 0;
    ws->queue[tail++] = (int16_t)s;
    while (head < tail) {
        const int n = ws->queue[head++];
        int d;
        for (d = 0; d < 4; d++) {
            const int di = dirs[d][0], dj = dirs[d][1];
            const int ti = ws->cand[n].gi + di, tj = ws->cand[n].gj + dj;
            ccal_real sv[2], pu, pv, r2, best = CCAL_R(0);
            int b = -1;
            if (ti < -lim || ti > lim || tj < -lim || tj > lim || at_(ws, ti, tj) >= 0) {
                continue;
            }
            step_of_(ws, n, di, dj, st, sv);
            pu = ws->cand[n].u + sv[0];
            pv = ws->cand[n].v + sv[1];
            r2 = CCAL_R(0.16) * (sv[0] * sv[0] + sv[1] * sv[1]);
            for (k = 0; k < ws->n; k++) {
                const ccal_real e = dist2_(&ws->cand[k], pu, pv);
                if (ws->cand[k].gi == NONE_ && e < r2 && (b < 0 || e < best)) {
                    b = k;
                    best = e;
                }
            }
            if (b >= 0) {
                ws->cand[b].gi = (int16_t)ti;
                ws->cand[b].gj = (int16_t)tj;
                ws->queue[tail++] = (int16_t)b;
                count++;
            }
        }
    }
    return count;
}

/* mean grey level of the 3 x 3 pixels about (u, v), -1 outside */
static int grey_(const uint8_t *img, int width, int height, int stride, ccal_real u, ccal_real v)
{
    const int x = (int)(u + CCAL_R(0.5)), y = (int)(v + CCAL_R(0.5));
    int s = 0, dx, dy;
    if (!(u >= CCAL_R(1)) || !(v >= CCAL_R(1)) || x + 1 >= width || y + 1 >= height) {
        return -1;
    }
    for (dy = -1; dy <= 1; dy++) {
        for (dx = -1; dx <= 1; dx++) {
            s += img[(size_t)(y + dy) * (size_t)stride + (size_t)(x + dx)];
        }
    }
    return s / 9;
}

/* the candidate at board corner (c, r) under layout o of order_ (bit 2:
 * columns along j; bits 0, 1: i, j counted down), or -1 */
static int cell_(const ccal_chessboard_ws *ws, int o, int c, int r, int i0, int j0, int ni, int nj)
{
    const int swap = o >> 2, a = swap ? r : c, b = swap ? c : r;
    const int i = (o & 1) ? i0 + ni - 1 - a : i0 + a, j = (o & 2) ? j0 + nj - 1 - b : j0 + b;
    return at_(ws, i, j);
}

/* uv in the stated order from the lattice (i0 .. i0 + ni - 1, j0 ..);
 * returns 0 when no ordering fits */
static CCAL_NOINLINE_ int order_(ccal_real *uv, int *symmetric, const ccal_chessboard_ws *ws, const uint8_t *img,
                                 int width, int height, int stride, int cols, int rows, int i0, int j0, int ni,
                                 int nj)
{
    int o, best = -1, nbest = 0, c, r;
    ccal_real bestd = CCAL_R(0);
    /* the 8 ways to lay (col, row) on (i, j): swap, and a sign for each */
    for (o = 0; o < 8; o++) {
        const int swap = o >> 2;
        int p00, p10, p01, p20, p11, p21, g1, g2;
        ccal_real cr, d;
        if ((swap ? nj : ni) != cols || (swap ? ni : nj) != rows) {
            continue;
        }
        p00 = cell_(ws, o, 0, 0, i0, j0, ni, nj);
        p10 = cell_(ws, o, 1, 0, i0, j0, ni, nj);
        p01 = cell_(ws, o, 0, 1, i0, j0, ni, nj);
        p20 = cell_(ws, o, 2, 0, i0, j0, ni, nj);
        p11 = cell_(ws, o, 1, 1, i0, j0, ni, nj);
        p21 = cell_(ws, o, 2, 1, i0, j0, ni, nj);
        if (p00 < 0 || p10 < 0 || p01 < 0 || p20 < 0 || p11 < 0 || p21 < 0) {
            return 0;
        }
        /* the row direction a quarter-turn clockwise from the column's on the screen */
        cr = (ws->cand[p10].u - ws->cand[p00].u) * (ws->cand[p01].v - ws->cand[p00].v) -
             (ws->cand[p10].v - ws->cand[p00].v) * (ws->cand[p01].u - ws->cand[p00].u);
        if (!(cr > CCAL_R(0))) {
            continue;
        }
        /* the square inside from corner 0 dark, its neighbour along the row light */
        g1 = grey_(img, width, height, stride, CCAL_R(0.25) * (ws->cand[p00].u + ws->cand[p10].u + ws->cand[p01].u + ws->cand[p11].u),
                   CCAL_R(0.25) * (ws->cand[p00].v + ws->cand[p10].v + ws->cand[p01].v + ws->cand[p11].v));
        g2 = grey_(img, width, height, stride, CCAL_R(0.25) * (ws->cand[p10].u + ws->cand[p20].u + ws->cand[p11].u + ws->cand[p21].u),
                   CCAL_R(0.25) * (ws->cand[p10].v + ws->cand[p20].v + ws->cand[p11].v + ws->cand[p21].v));
        if (!(g1 >= 0 && g2 >= 0 && g1 < g2)) {
            continue;
        }
        d = ws->cand[p00].u * ws->cand[p00].u + ws->cand[p00].v * ws->cand[p00].v;
        nbest++;
        if (best < 0 || d < bestd) {
            best = o;
            bestd = d;
        }
    }
    if (best < 0) {
        return 0;
    }
    *symmetric = nbest > 1;
    {
        for (r = 0; r < rows; r++) {
            for (c = 0; c < cols; c++) {
                const int k = cell_(ws, best, c, r, i0, j0, ni, nj);
                uv[2 * (c + cols * r)] = ws->cand[k].u;
                uv[2 * (c + cols * r) + 1] = ws->cand[k].v;
            }
        }
    }
    return 1;
}

/* the fully taken window of cols x rows (either way round) in the lattice
 * [i0, i1] x [j0, j1] whose weakest corner is strongest, provided that
 * corner is twice as strong as every other window's weakest (a lattice
 * grown over a line of other structure); 0 when none is, e.g. a board
 * larger than the one asked for, whose windows are alike */
static CCAL_NOINLINE_ int window_(const ccal_chessboard_ws *ws, int *i0, int *j0, int *i1, int *j1, int cols,
                                  int rows)
{
    int sw, a, b, best = 0, bi = 0, bj = 0, bw = 0, bh = 0;
    int32_t bmin = -1, second = -1;
    for (sw = 0; sw < 2; sw++) {
        const int w = sw ? rows : cols, h = sw ? cols : rows;
        for (a = *i0; a + w - 1 <= *i1; a++) {
            for (b = *j0; b + h - 1 <= *j1; b++) {
                int32_t mn = INT32_MAX;
                int x, y, full = 1;
                for (x = 0; x < w && full; x++) {
                    for (y = 0; y < h && full; y++) {
                        const int k = at_(ws, a + x, b + y);
                        full = k >= 0;
                        mn = (full && ws->cand[k].score < mn) ? ws->cand[k].score : mn;
                    }
                }
                if (full && mn <= bmin) {
                    second = mn > second ? mn : second;
                }
                if (full && mn > bmin) {
                    second = bmin;
                    best = 1;
                    bmin = mn;
                    bi = a;
                    bj = b;
                    bw = w;
                    bh = h;
                }
            }
        }
    }
    *i0 = bi;
    *j0 = bj;
    *i1 = bi + bw - 1;
    *j1 = bj + bh - 1;
    return best && bmin > 2 * second;
}

static ccal_status done_(ccal_chessboard_result *res, ccal_status s)
{
    if (res != NULL) {
        res->status = s;
    }
    return s;
}

ccal_status ccal_chessboard_find(ccal_real *uv, ccal_chessboard_result *res, ccal_chessboard_ws *ws,
                                 const uint8_t *img, int width, int height, int stride, int cols, int rows,
                                 const ccal_chessboard_cfg *cfg)
{
    const int32_t min_resp = (cfg != NULL && cfg->min_response > 0) ? cfg->min_response : 64;
    const int win = (cfg != NULL && cfg->win > 0) ? cfg->win : 5;
    int k, m, s, tries = 0, lim;
    ccal_chessboard_result local;
    if (res == NULL) {
        res = &local;
    }
    memset(res, 0, sizeof *res);
    res->status = CCAL_E_INVALID;
    CCAL_CHECK_(uv != NULL && ws != NULL && img != NULL && cols >= 3 && rows >= 3 &&
                cols * rows <= NC_ / 2 && width >= 4 * R_ && height >= 4 * R_ &&
                width <= CCAL_CHESSBOARD_MAX_WIDTH && stride >= width);
    CCAL_CHECK_(cfg == NULL || (cfg->min_response >= 0 && cfg->win >= 0 && cfg->win <= 15));
    candidates_(ws, img, width, height, stride, min_resp);
    sort_(ws);
    /* refined; the weaker of two within 2 px dropped. Once the middle of the
     * strongest cols x rows is kept, the bar below is known (the candidates
     * come strongest first): those under it are not refined, as the bar
     * would drop them anyway */
    for (k = 0, m = 0; k < ws->n; k++) {
        ccal_chessboard_cand_ c = ws->cand[k];
        int q, dup = 0;
        if (m > cols * rows / 2 && c.score < ws->cand[cols * rows / 2].score / 10) {
            break;
        }
        if (!refine_(&c.u, &c.v, ws->patch, img, width, height, stride, win)) {
            continue;
        }
        for (q = 0; q < m && !dup; q++) {
            dup = dist2_(&ws->cand[q], c.u, c.v) < CCAL_R(4);
        }
        if (!dup) {
            ws->cand[m++] = c;
        }
    }
    ws->n = m;
    /* a board's corners are of like strength: those below a tenth of the
     * middle of the strongest cols x rows are other structure */
    if (m > 0) {
        const int32_t bar = ws->cand[(cols * rows / 2 < m ? cols * rows / 2 : m - 1)].score / 10;
        while (ws->n > 0 && ws->cand[ws->n - 1].score < bar) {
            ws->n--;
        }
    }
    res->candidates = ws->n;
    lim = cols > rows ? cols : rows;
    /* seeds strongest first: the first lattice of cols x rows */
    for (s = 0; s < ws->n && tries < 32; s++) {
        ccal_real st[2][2];
        int count, i0 = 0, i1 = 0, j0 = 0, j1 = 0;
        if (!ccal_chessboard_seed_steps_(ws, s, st)) {
            continue;
        }
        tries++;
        count = ccal_chessboard_grow_(ws, s, st, lim);
        res->found = count > res->found ? count : res->found;
        for (k = 0; k < ws->n; k++) {
            if (ws->cand[k].gi != NONE_) {
                i0 = ws->cand[k].gi < i0 ? ws->cand[k].gi : i0;
                i1 = ws->cand[k].gi > i1 ? ws->cand[k].gi : i1;
                j0 = ws->cand[k].gj < j0 ? ws->cand[k].gj : j0;
                j1 = ws->cand[k].gj > j1 ? ws->cand[k].gj : j1;
            }
        }
        if (count >= cols * rows && window_(ws, &i0, &j0, &i1, &j1, cols, rows) &&
            order_(uv, &res->symmetric, ws, img, width, height, stride, cols, rows, i0, j0, i1 - i0 + 1, j1 - j0 + 1)) {
            return done_(res, CCAL_OK);
        }
    }
    return done_(res, CCAL_E_NO_SOLUTION);
}
