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
/* the coarse pass: its grid (points GX_ apart along a row, rows GY_ apart,
 * each other row offset by GX_ / 2: no pixel further than 4.02 px from a
 * point), the bar of its candidates (1 / COARSE_BAR_ of the middle of the
 * strongest cols x rows), the climb's steps at most, and the histogram's
 * bins of score / 64 (5 (SR - DR) <= 5 SR <= 5 * 8 * 255) */
#define GX_ 7
#define GY_ 6
#define COARSE_BAR_ 3
#define CLIMB_ 4
#define NHIST_ (5 * 8 * 255 / 64 + 1)

/* ws->strip holds a grid row */
typedef char ccal_chessboard_strip_fits_[(int)sizeof(((ccal_chessboard_ws *)0)->strip[0]) >=
                                                 (CCAL_CHESSBOARD_MAX_WIDTH - 4 * CCAL_CHESSBOARD_RADIUS - 1) / GX_ + 1
                                             ? 1
                                             : -1];
typedef char ccal_chessboard_hist_fits_[(int)(sizeof(((ccal_chessboard_ws *)0)->hist) / sizeof(uint16_t)) >= NHIST_ ? 1 : -1];

/* the 16 samples on the circle of radius 5, a sixteenth of a turn apart */
static const int8_t ring_[16][2] = {{5, 0},  {5, 2},   {4, 4},   {2, 5},  {0, 5},  {-2, 5}, {-4, 4}, {-5, 2},
                                    {-5, 0}, {-5, -2}, {-4, -4}, {-2, -5}, {0, -5}, {2, -5}, {4, -4}, {5, -2}};

/* SR - DR of the 16 ring samples i: SR = sum_{n<4} |(i_n + i_{n+8}) -
 * (i_{n+4} + i_{n+12})| (opposite samples alike, quarter-turned ones
 * unlike: large at an X corner), DR = sum_{n<8} |i_n - i_{n+8}| (large on
 * an edge) */
static inline int32_t sr_dr_(const int32_t i[16])
{
    int32_t sr = 0, dr = 0;
    int n;
    for (n = 0; n < 4; n++) {
        const int32_t s = i[n] + i[n + 8] - i[n + 4] - i[n + 12];
        sr += s < 0 ? -s : s;
    }
    for (n = 0; n < 8; n++) {
        const int32_t d = i[n] - i[n + 8];
        dr += d < 0 ? -d : d;
    }
    return sr - dr;
}

/* 5 times the ChESS response at the pixel p from its ring samples i:
 * 5 (SR - DR) - |5 sum ring - 16 sum of the 5-pixel cross| (the local-mean
 * term without a division) */
static inline int32_t chess_(const int32_t i[16], const uint8_t *p, int stride)
{
    int32_t sum = 0, mr;
    int n;
    for (n = 0; n < 16; n++) {
        sum += i[n];
    }
    mr = 5 * sum - 16 * ((int32_t)p[0] + p[-1] + p[1] + p[-stride] + p[stride]);
    return 5 * sr_dr_(i) - (mr < 0 ? -mr : mr);
}

/* chess_ along row y at x0 .. x0 + n - 1 into out[0 .. n) (the ring inside
 * the frame). Each ring sample is one row pointer stepped along x, so the
 * loop is the same integer arithmetic for every x (an optimising compiler
 * runs it in vector registers). */
static CCAL_NOINLINE_ void response_span_(int32_t *restrict out, const uint8_t *img, int stride, int y, int x0,
                                          int n)
{
    const uint8_t *r[16], *c = img + (size_t)y * (size_t)stride + (size_t)x0;
    int k, x;
    for (k = 0; k < 16; k++) {
        r[k] = c + (ptrdiff_t)ring_[k][1] * stride + ring_[k][0];
    }
    for (x = 0; x < n; x++) {
        int32_t i[16];
        for (k = 0; k < 16; k++) {
            i[k] = r[k][x];
        }
        out[x] = chess_(i, c + x, stride);
    }
}

/* chess_ at pixel (x, y), the ring's offsets in off */
static int32_t response_at_(const uint8_t *img, int stride, const ptrdiff_t off[16], int x, int y)
{
    const uint8_t *p = img + (size_t)y * (size_t)stride + (size_t)x;
    int32_t i[16];
    int k;
    for (k = 0; k < 16; k++) {
        i[k] = p[off[k]];
    }
    return chess_(i, p, stride);
}

/* the frame and what the passes read of it: the ring's offsets from a
 * pixel (ring_ at the frame's stride), min_response */
typedef struct frame_ {
    const uint8_t *img;
    int width, height, stride;
    int32_t min_response;
    ptrdiff_t off[16];
} frame_;

static void frame_init_(frame_ *f, const uint8_t *img, int width, int height, int stride, int32_t min_response)
{
    int k;
    f->img = img;
    f->width = width;
    f->height = height;
    f->stride = stride;
    f->min_response = min_response;
    for (k = 0; k < 16; k++) {
        f->off[k] = (ptrdiff_t)ring_[k][1] * stride + ring_[k][0];
    }
}

/* the candidate climbed up chess_ from its place rounded: moved to its
 * largest neighbour while there is a larger one, at most CLIMB_ times, in
 * the full pass's domain (x in (R_, width - R_ - 1)); its score the
 * response where it stops. The 3 x 3 values are kept across a move
 * (INT32_MIN: outside the domain) */
static void climb_(ccal_chessboard_cand_ *cand, const frame_ *f)
{
    const int width = f->width, height = f->height;
    int32_t nb[9], old[9];
    int x = (int)(cand->u + CCAL_R(0.5)), y = (int)(cand->v + CCAL_R(0.5)), t, k, mx = 0, my = 0;
    for (k = 0; k < 9; k++) {
        nb[k] = INT32_MIN;
    }
    x = x < R_ + 1 ? R_ + 1 : x > width - R_ - 2 ? width - R_ - 2 : x;
    y = y < R_ + 1 ? R_ + 1 : y > height - R_ - 2 ? height - R_ - 2 : y;
    for (t = 0;; t++) { /* left at a maximum or at step CLIMB_ */
        int b = 4, dx, dy;
        for (k = 0; k < 9; k++) {
            old[k] = nb[k];
        }
        for (dy = -1; dy <= 1; dy++) {
            for (dx = -1; dx <= 1; dx++) {
                const int xx = x + dx, yy = y + dy, ox = dx + mx, oy = dy + my;
                int32_t *r = &nb[3 * (dy + 1) + dx + 1];
                if (t > 0 && ox >= -1 && ox <= 1 && oy >= -1 && oy <= 1) {
                    *r = old[3 * (oy + 1) + ox + 1]; /* seen from the last place */
                } else if (xx <= R_ || yy <= R_ || xx >= width - R_ - 1 || yy >= height - R_ - 1) {
                    *r = INT32_MIN;
                } else {
                    *r = response_at_(f->img, f->stride, f->off, xx, yy);
                }
            }
        }
        for (k = 0; k < 9; k++) {
            b = nb[k] > nb[b] ? k : b;
        }
        if (b == 4 || t == CLIMB_) {
            break;
        }
        mx = b % 3 - 1;
        my = b / 3 - 1;
        x += mx;
        y += my;
    }
    cand->u = (ccal_real)x;
    cand->v = (ccal_real)y;
    cand->score = nb[4];
}

/* keeps the candidate when there is room or it beats the weakest kept */
static void keep_(ccal_chessboard_ws *ws, ccal_real u, ccal_real v, int32_t score)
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
    ws->cand[k].u = u;
    ws->cand[k].v = v;
    ws->cand[k].score = score;
    ws->cand[k].gi = NONE_;
    ws->cand[k].gj = NONE_;
}

/* a comes after b: weaker, or as strong and later in raster order */
static int after_(const ccal_chessboard_cand_ *a, const ccal_chessboard_cand_ *b)
{
    return a->score != b->score ? a->score < b->score : a->v != b->v ? a->v > b->v : a->u > b->u;
}

/* the candidates strongest first (heapsort on after_, a total order) */
static void sort_(ccal_chessboard_ws *ws)
{
    ccal_chessboard_cand_ *c = ws->cand, t;
    int n = ws->n, k;
    for (k = n / 2 - 1; k >= -n + 1; k--) {
        /* first the heap (the last-ranked at the root), then the root
         * swapped to the end, one by one */
        int root = k, end = n, j;
        if (k < 0) {
            end = n + k;
            root = 0;
            t = c[0];
            c[0] = c[end];
            c[end] = t;
        }
        for (j = 2 * root + 1; j < end; root = j, j = 2 * j + 1) {
            if (j + 1 < end && after_(&c[j + 1], &c[j])) {
                j++;
            }
            if (!after_(&c[j], &c[root])) {
                break;
            }
            t = c[root];
            c[root] = c[j];
            c[j] = t;
        }
    }
}

/* c is a strict 3 x 3 maximum of the rows up, mid, dn at x (the ties
 * broken towards the top left, so a plateau gives one) */
static int peak_(const int32_t *up, const int32_t *mid, const int32_t *dn, int x, int32_t c)
{
    return c > mid[x - 1] && c >= mid[x + 1] && c > up[x - 1] && c > up[x] && c > up[x + 1] && c >= dn[x - 1] &&
           c >= dn[x] && c >= dn[x + 1];
}

/* full pass: the response at every pixel, row by row (three kept), and its
 * strict 3 x 3 maxima */
static CCAL_NOINLINE_ void candidates_(ccal_chessboard_ws *ws, const uint8_t *img, int width, int height,
                                       int stride, int32_t min_response)
{
    int x, y;
    ws->n = 0;
    for (y = R_; y < height - R_; y++) {
        int32_t *row = ws->resp[y % 3];
        for (x = 0; x < R_; x++) {
            row[x] = 0;
            row[width - 1 - x] = 0;
        }
        response_span_(row + R_, img, stride, y, R_, width - 2 * R_);
        if (y >= R_ + 2) { /* row y - 1 has both neighbours now */
            const int32_t *up = ws->resp[(y - 2) % 3], *mid = ws->resp[(y - 1) % 3], *dn = row;
            for (x = R_ + 1; x < width - R_ - 1; x++) {
                if (mid[x] >= min_response && peak_(up, mid, dn, x, mid[x])) {
                    keep_(ws, (ccal_real)x, (ccal_real)(y - 1), mid[x]);
                }
            }
        }
    }
}

/* the offset (in grid steps, within half a step) of the parabola's vertex
 * through l, c, r about c, a maximum */
static ccal_real vertex_(int32_t l, int32_t c, int32_t r)
{
    const int32_t den = l - 2 * c + r;
    const ccal_real d = den < 0 ? CCAL_R(0.5) * (ccal_real)(l - r) / (ccal_real)den : CCAL_R(0);
    return d < CCAL_R(-0.5) ? CCAL_R(-0.5) : d > CCAL_R(0.5) ? CCAL_R(0.5) : d;
}

/* coarse pass: SR - DR on a ring of radius 2 R_ (broad about a corner,
 * where chess_ is a narrow peak) on the grid above, three grid rows kept;
 * its maxima of at least min_response over their six neighbours are the
 * candidates, each placed at the parabolas' vertex through its neighbours
 * and scored by SR - DR (board_ climbs those of the lattice to chess_) */
static CCAL_NOINLINE_ void coarse_candidates_(ccal_chessboard_ws *ws, const uint8_t *img, int width, int height,
                                              int stride, int32_t min_response, int half)
{
    const int ny = (height - 4 * R_ - 1) / GY_ + 1, nmax = (width - 4 * R_ - 1) / GX_ + 1;
    /* the ring's rows: dy = -2 R_, -8, -4, 0, 4, 8, 2 R_ (twice ring_'s) */
    static const int8_t row_of[16] = {3, 4, 5, 6, 6, 6, 5, 4, 3, 2, 1, 0, 0, 0, 1, 2};
    const uint8_t *rw[7];
    int gx, gy, n;
    ws->n = 0;
    for (gx = 0; gx < nmax + 2; gx++) {
        ws->resp[2][gx] = -1;
    }
    for (gy = 0; gy < ny + 1; gy++) {
        int32_t *row = ws->resp[gy % 3];
        for (gx = 0; gx < nmax + 2; gx++) {
            row[gx] = -1;
        }
        if (gy < ny) {
            /* the row's points: x = 2 R_ + its offset + GX_ k, to width - 2 R_ - 1
             * (none when the offset passes it) */
            const int x0 = 2 * R_ + (gy & 1) * (GX_ / 2), span = width - 2 * R_ - 1 - x0;
            const int nx = span >= 0 ? span / GX_ + 1 : 0;
            const uint8_t *c = img + (size_t)(2 * R_ + GY_ * gy) * (size_t)stride + (size_t)x0;
            for (n = 0; n < 16; n++) {
                rw[row_of[n]] = c + (ptrdiff_t)(2 * ring_[n][1]) * stride;
            }
            /* the samples gathered into one strip each, then SR - DR along
             * the strips (a loop a compiler runs in vector registers) */
            for (n = 0; n < 16; n++) {
                const uint8_t *p = rw[row_of[n]] + 2 * ring_[n][0];
                for (gx = 0; gx < nx; gx++) {
                    ws->strip[n][gx] = p[GX_ * gx];
                }
            }
            for (gx = 0; gx < nx; gx++) {
                int32_t i[16];
                for (n = 0; n < 16; n++) {
                    i[n] = ws->strip[n][gx];
                }
                row[gx + 1] = 5 * sr_dr_(i);
            }
        }
        if (gy == 0) {
            continue;
        }
        {
            /* row gy - 1's maxima; the rows above and below are offset by
             * half a step, their points nearest at indices a and a + 1 */
            const int32_t *up = ws->resp[(gy + 1) % 3], *mid = ws->resp[(gy - 1) % 3], *dn = row;
            const int odd = (gy - 1) & 1, x0 = 2 * R_ + odd * (GX_ / 2);
            for (gx = 1; gx <= nmax; gx++) {
                const int a = gx - 1 + odd;
                const int32_t c = mid[gx];
                /* a strict maximum of its six neighbours (ties broken
                 * towards the top left) */
                if (c >= min_response && c > mid[gx - 1] && c >= mid[gx + 1] && c > up[a] && c > up[a + 1] &&
                    c >= dn[a] && c >= dn[a + 1]) {
                    keep_(ws, (ccal_real)(x0 + GX_ * (gx - 1)) + (ccal_real)GX_ * vertex_(mid[gx - 1], mid[gx], mid[gx + 1]),
                          (ccal_real)(2 * R_ + GY_ * (gy - 1)) +
                              (ccal_real)GY_ * vertex_(up[a] + up[a + 1], 2 * mid[gx], dn[a] + dn[a + 1]),
                          mid[gx]);
                }
            }
        }
    }
    if (ws->n > half) {
        /* those under 1 / COARSE_BAR_ of the (half + 1)-th strongest cannot
         * pass board_'s bar: dropped before its sort, the strongest taken
         * from a histogram of score / 64 (so a bar at or under board_'s) */
        int k, m, b, above = 0;
        for (b = 0; b < NHIST_; b++) {
            ws->hist[b] = 0;
        }
        for (k = 0; k < ws->n; k++) {
            ws->hist[ws->cand[k].score / 64]++;
        }
        for (b = NHIST_ - 1; above + ws->hist[b] <= half; b--) { /* ends by b = 0: ws->n > half */
            above += ws->hist[b];
        }
        for (k = 0, m = 0; k < ws->n; k++) {
            if (ws->cand[k].score >= 64 * b / COARSE_BAR_) {
                ws->cand[m++] = ws->cand[k];
            }
        }
        ws->n = m;
    }
}

/* gradient-orthogonality refinement of (u, v) (cv::cornerSubPix's
 * condition on the window resampled about the estimate by bilinear
 * interpolation, Gaussian weights exp(-d^2 / win^2) from ws->gauss, each
 * term over |g|), at most 20 steps, stopped under 0.01 px and the steps
 * left extrapolated; 0 when it leaves the window or the frame, or the
 * system is singular */
static CCAL_NOINLINE_ int refine_(ccal_real *u, ccal_real *v, ccal_chessboard_ws *ws, const uint8_t *img, int width,
                                  int height, int stride, int win)
{
    const ccal_real u0 = *u, v0 = *v, *wg = ws->gauss;
    const int n = 2 * win + 3; /* the patch: the window and a ring for the gradients */
    ccal_real qu = u0, qv = v0, pu = CCAL_R(0), pv = CCAL_R(0), *P = ws->patch;
    int it;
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
        /* P(x, y) = I(q + (x - win - 1, y - win - 1)), bilinear: first along
         * the n + 1 rows, then in place down the columns */
        for (y = 0; y <= n; y++) {
            const uint8_t *r0 = img + (size_t)(y0 + y - win - 1) * (size_t)stride + (size_t)(x0 - win - 1);
            ccal_real left = (ccal_real)r0[0];
            for (x = 0; x < n; x++) {
                const ccal_real right = (ccal_real)r0[x + 1];
                P[n * y + x] = fx == CCAL_R(0) ? left : (CCAL_R(1) - fx) * left + fx * right;
                left = right;
            }
        }
        for (y = 0; y < n * n && fy != CCAL_R(0); y++) { /* (at fy = 0 the same values) */
            P[y] = (CCAL_R(1) - fy) * P[y] + fy * P[y + n];
        }
        /* g_i by central differences, unhalved: each term w_i g_i g_i^T / |g_i|
         * scales by 2 alike, so q does not change; p_i's x part summed per
         * row, its y part py times the row's sums */
        for (y = 1; y < n - 1; y++) {
            const ccal_real py = (ccal_real)(y - win - 1), wy = wg[y - 1];
            ccal_real px = (ccal_real)(-win), ra = CCAL_R(0), rbb = CCAL_R(0), rc = CCAL_R(0), ru = CCAL_R(0),
                      rv = CCAL_R(0);
            for (x = 1; x < n - 1; x++, px += CCAL_R(1)) {
                const ccal_real gx = P[n * y + x + 1] - P[n * y + x - 1];
                const ccal_real gy = P[n * (y + 1) + x] - P[n * (y - 1) + x];
                const ccal_real gn = ccal_sqrt_(gx * gx + gy * gy);
                /* each term over |g|: along an edge the estimate is then the
                 * |g|-weighted centre of the gradient profile, exact for a
                 * symmetric blur; cornerSubPix's g^2 weights put it up to
                 * 0.06 px off an edge a quarter-pixel from the pixel grid */
                const ccal_real w = gn > CCAL_R(0) ? wg[x - 1] * wy / gn : CCAL_R(0);
                const ccal_real wx = w * gx, gxx = wx * gx, gxy = wx * gy, gyy = w * gy * gy;
                ra += gxx;
                rbb += gxy;
                rc += gyy;
                ru += gxx * px;
                rv += gxy * px;
            }
            a += ra;
            b += rbb;
            c += rc;
            bu += ru + rbb * py;
            bv += rv + rc * py;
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
            /* the steps left, were they to shrink on by the last ratio r
             * along the last step (Aitken's extrapolation): r / (1 - r) of it */
            const ccal_real l2 = pu * pu + pv * pv;
            ccal_real r = l2 > CCAL_R(0) ? (du * pu + dv * pv) / l2 : CCAL_R(0);
            r = r < CCAL_R(-0.9) ? CCAL_R(-0.9) : r > CCAL_R(0.9) ? CCAL_R(0.9) : r;
            qu += du * r / (CCAL_R(1) - r);
            qv += dv * r / (CCAL_R(1) - r);
            break;
        }
        pu = du;
        pv = dv;
    }
    *u = qu;
    *v = qv;
    return 1;
}

static ccal_real dist2_(const ccal_chessboard_cand_ *a, ccal_real u, ccal_real v)
{
    return (a->u - u) * (a->u - u) + (a->v - v) * (a->v - v);
}

#define NCELL_ (2 * NC_)
#define NBUCKET_ 256

static unsigned cell_hash_(int i, int j)
{
    return ((unsigned)i * 181u + (unsigned)j) & (unsigned)(NCELL_ - 1);
}

/* the candidate at lattice cell (i, j), or -1 (linear probing: the table
 * is at most half full) */
static int at_(const ccal_chessboard_ws *ws, int i, int j)
{
    unsigned h = cell_hash_(i, j);
    while (ws->cell[h] >= 0) {
        const ccal_chessboard_cand_ *c = &ws->cand[ws->cell[h]];
        if (c->gi == i && c->gj == j) {
            return ws->cell[h];
        }
        h = (h + 1) & (unsigned)(NCELL_ - 1);
    }
    return -1;
}

/* candidate k takes lattice cell (i, j) */
static void take_(ccal_chessboard_ws *ws, int k, int i, int j)
{
    unsigned h = cell_hash_(i, j);
    while (ws->cell[h] >= 0) {
        h = (h + 1) & (unsigned)(NCELL_ - 1);
    }
    ws->cell[h] = (int16_t)k;
    ws->cand[k].gi = (int16_t)i;
    ws->cand[k].gj = (int16_t)j;
}

/* floor(x / side) within +-2^20 */
static int bucket_of_(ccal_real x, ccal_real side)
{
    const ccal_real y = x / side, c = y < CCAL_R(-1048576) ? CCAL_R(-1048576) : y > CCAL_R(1048576) ? CCAL_R(1048576) : y;
    const int f = (int)c;
    return f - ((ccal_real)f > c);
}

static unsigned bucket_hash_(int bx, int by)
{
    return ((unsigned)bx * 37u + (unsigned)by * 1009u) & (unsigned)(NBUCKET_ - 1);
}

/* the candidates into buckets of the given side (a bucket is a list in
 * ws->next: candidates of places that hash alike share it) */
static void buckets_(ccal_chessboard_ws *ws, ccal_real side)
{
    int k;
    ws->side = side;
    for (k = 0; k < NBUCKET_; k++) {
        ws->bucket[k] = -1;
    }
    for (k = ws->n - 1; k >= 0; k--) {
        const unsigned h = bucket_hash_(bucket_of_(ws->cand[k].u, side), bucket_of_(ws->cand[k].v, side));
        ws->next[k] = ws->bucket[h];
        ws->bucket[h] = (int16_t)k;
    }
}

/* the free candidate nearest (pu, pv), nearer than sqrt(r2) (of two at the
 * same distance the earlier), or -1 */
static CCAL_NOINLINE_ int nearest_free_(const ccal_chessboard_ws *ws, ccal_real pu, ccal_real pv, ccal_real r2)
{
    const ccal_real r = ccal_sqrt_(r2);
    const int x0 = bucket_of_(pu - r, ws->side), x1 = bucket_of_(pu + r, ws->side);
    const int y0 = bucket_of_(pv - r, ws->side), y1 = bucket_of_(pv + r, ws->side);
    const int all = r > CCAL_R(3.5) * ws->side; /* over 8 buckets a side: every candidate */
    int bx, by, b = -1;
    ccal_real best = CCAL_R(0);
    for (by = all ? 0 : y0; by <= (all ? 0 : y1); by++) {
        for (bx = all ? 0 : x0; bx <= (all ? 0 : x1); bx++) {
            int k = all ? 0 : ws->bucket[bucket_hash_(bx, by)];
            for (; k >= 0 && k < ws->n; k = all ? k + 1 : ws->next[k]) {
                const ccal_real e = dist2_(&ws->cand[k], pu, pv);
                if (ws->cand[k].gi == NONE_ && e < r2 && (b < 0 || e < best || (e == best && k < b))) {
                    b = k;
                    best = e;
                }
            }
        }
    }
    return b;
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
/* a candidate of chess_ for a cell without one: its largest value within
 * sqrt(r2) of the prediction (pu, pv) (searched to 2 R_ px at most, in
 * the full pass's domain), taken when at or above min_response, not on
 * the search's rim and over 3 px from every taken candidate (a free one
 * within 3 px is moved there); its index, or -1 (also when the candidates
 * are full) */
static int fill_(ccal_chessboard_ws *ws, const frame_ *f, ccal_real pu, ccal_real pv, ccal_real r2)
{
    const ccal_real rr = r2 < CCAL_R(4 * R_ * R_) ? r2 : CCAL_R(4 * R_ * R_), r = ccal_sqrt_(rr);
    ccal_chessboard_cand_ c;
    int k, x, y, bx = -1, by = -1, x0, x1, y0, y1;
    int32_t best = INT32_MIN;
    if (ws->n >= NC_ || !(pu - r > (ccal_real)R_ && pv - r > (ccal_real)R_ &&
                          pu + r < (ccal_real)(f->width - R_ - 1) && pv + r < (ccal_real)(f->height - R_ - 1))) {
        return -1;
    }
    x0 = (int)(pu - r) + 1; /* positive: the truncation is the floor */
    x1 = (int)(pu + r);
    y0 = (int)(pv - r) + 1;
    y1 = (int)(pv + r);
    for (y = y0; y <= y1; y++) {
        for (x = x0; x <= x1; x++) {
            c.u = (ccal_real)x;
            c.v = (ccal_real)y;
            if (dist2_(&c, pu, pv) < rr) {
                const int32_t e = response_at_(f->img, f->stride, f->off, x, y);
                if (e > best) {
                    best = e;
                    bx = x;
                    by = y;
                }
            }
        }
    }
    if (best < f->min_response || bx <= x0 || bx >= x1 || by <= y0 || by >= y1) {
        return -1;
    }
    c.u = (ccal_real)bx;
    c.v = (ccal_real)by;
    if (!(dist2_(&c, pu, pv) < (r - CCAL_R(1)) * (r - CCAL_R(1)))) {
        return -1; /* on the rim */
    }
    c.score = best;
    c.gi = NONE_;
    c.gj = NONE_;
    for (k = 0; k < ws->n; k++) {
        if (dist2_(&ws->cand[k], c.u, c.v) < CCAL_R(9)) {
            if (ws->cand[k].gi != NONE_) {
                return -1;
            }
            ws->cand[k] = c; /* a free one there, placed too far from the prediction */
            return k;
        }
    }
    k = ws->n++;
    ws->cand[k] = c;
    return k;
}

/* ccal_chessboard_grow_; with f, a cell without a candidate is filled
 * by fill_ */
static int grow_(ccal_chessboard_ws *ws, int s, ccal_real st[2][2], int lim, const frame_ *f)
{
    static const int dirs[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    int head = 0, tail = 0, count = 1, k;
    for (k = 0; k < ws->n; k++) {
        ws->cand[k].gi = NONE_;
        ws->cand[k].gj = NONE_;
    }
    for (k = 0; k < NCELL_; k++) {
        ws->cell[k] = -1;
    }
    {
        const ccal_real l0 = st[0][0] * st[0][0] + st[0][1] * st[0][1], l1 = st[1][0] * st[1][0] + st[1][1] * st[1][1];
        const ccal_real side = ccal_sqrt_(l0 > l1 ? l0 : l1);
        buckets_(ws, side > CCAL_R(1) ? side : CCAL_R(1));
    }
    take_(ws, s, 0, 0);
    ws->queue[tail++] = (int16_t)s;
    while (head < tail) {
        const int n = ws->queue[head++];
        int d;
        for (d = 0; d < 4; d++) {
            const int di = dirs[d][0], dj = dirs[d][1];
            const int ti = ws->cand[n].gi + di, tj = ws->cand[n].gj + dj;
            ccal_real sv[2], pu, pv, r2;
            int b;
            if (ti < -lim || ti > lim || tj < -lim || tj > lim || at_(ws, ti, tj) >= 0) {
                continue;
            }
            step_of_(ws, n, di, dj, st, sv);
            pu = ws->cand[n].u + sv[0];
            pv = ws->cand[n].v + sv[1];
            r2 = CCAL_R(0.16) * (sv[0] * sv[0] + sv[1] * sv[1]);
            b = nearest_free_(ws, pu, pv, r2);
            if (b < 0 && f != NULL) {
                b = fill_(ws, f, pu, pv, r2);
            }
            if (b >= 0) {
                take_(ws, b, ti, tj);
                ws->queue[tail++] = (int16_t)b;
                count++;
            }
        }
    }
    return count;
}

CCAL_NOINLINE_ int ccal_chessboard_grow_(ccal_chessboard_ws *ws, int s, ccal_real st[2][2], int lim)
{
    return grow_(ws, s, st, lim, NULL);
}

int ccal_chessboard_grow_fill_(ccal_chessboard_ws *ws, int s, ccal_real st[2][2], int lim, const uint8_t *img,
                               int width, int height, int stride, int32_t min_response)
{
    frame_ f;
    frame_init_(&f, img, width, height, stride, min_response);
    return grow_(ws, s, st, lim, &f);
}

int ccal_chessboard_at_(const ccal_chessboard_ws *ws, int i, int j)
{
    return at_(ws, i, j);
}

void ccal_chessboard_take_(ccal_chessboard_ws *ws, int k, int i, int j)
{
    take_(ws, k, i, j);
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
 * grown over a line of other structure) and as every corner of the
 * lattice beside the window; 0 when none is, e.g. a board larger than the
 * one asked for, whose windows are alike */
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
    if (!(best && bmin > 2 * second)) {
        return 0;
    }
    /* and no corner of the lattice next to the window (sharing a side with
     * it) half as strong as its weakest: a larger board, seen with a hole */
    for (a = bi - 1; a <= bi + bw; a++) {
        for (b = bj - 1; b <= bj + bh; b++) {
            const int inside = a >= bi && a < bi + bw && b >= bj && b < bj + bh;
            const int corner = (a < bi || a >= bi + bw) && (b < bj || b >= bj + bh);
            const int k = inside || corner ? -1 : at_(ws, a, b);
            if (k >= 0 && ws->cand[k].score > bmin / 2) {
                return 0;
            }
        }
    }
    return 1;
}

static ccal_status done_(ccal_chessboard_result *res, ccal_status s)
{
    if (res != NULL) {
        res->status = s;
    }
    return s;
}

/* one lattice from seed s (steps st; with fill, its holes filled by
 * fill_): the board's corners in uv, each refined to sub-pixel. Returns 1
 * found; -1 when a window of the board was taken but a corner failed its
 * refinement or two met; 0 when no window was. In the coarse pass the
 * lattice's corners are first climbed to chess_, and those under
 * min_response leave it. */
static int lattice_(ccal_real *uv, ccal_chessboard_result *res, ccal_chessboard_ws *ws, const frame_ *f, int s,
                    ccal_real st[2][2], int lim, int cols, int rows, int win, int coarse, int fill)
{
    int count = grow_(ws, s, st, lim, fill ? f : NULL), i0 = 0, i1 = 0, j0 = 0, j1 = 0, ok = 1, k;
    res->found = count > res->found ? count : res->found;
    for (k = 0; k < ws->n; k++) {
        if (ws->cand[k].gi != NONE_ && coarse) {
            climb_(&ws->cand[k], f);
            if (ws->cand[k].score < f->min_response) {
                ws->cand[k].gi = NONE_;
                ws->cand[k].gj = NONE_;
                count--;
            }
        }
        if (ws->cand[k].gi != NONE_) {
            i0 = ws->cand[k].gi < i0 ? ws->cand[k].gi : i0;
            i1 = ws->cand[k].gi > i1 ? ws->cand[k].gi : i1;
            j0 = ws->cand[k].gj < j0 ? ws->cand[k].gj : j0;
            j1 = ws->cand[k].gj > j1 ? ws->cand[k].gj : j1;
        }
    }
    if (count < cols * rows || !window_(ws, &i0, &j0, &i1, &j1, cols, rows) ||
        !order_(uv, &res->symmetric, ws, f->img, f->width, f->height, f->stride, cols, rows, i0, j0, i1 - i0 + 1,
                j1 - j0 + 1)) {
        return 0;
    }
    for (k = 0; k < cols * rows && ok; k++) {
        int q;
        ok = refine_(&uv[2 * k], &uv[2 * k + 1], ws, f->img, f->width, f->height, f->stride, win);
        for (q = 0; q < k && ok; q++) { /* two corners refined to one */
            const ccal_real du = uv[2 * k] - uv[2 * q], dv = uv[2 * k + 1] - uv[2 * q + 1];
            ok = du * du + dv * dv >= CCAL_R(4);
        }
    }
    return ok ? 1 : -1;
}

/* the candidates sorted, in the full pass the weaker of two within 3 px
 * dropped, and those under a tenth (the full pass) or a third (the coarse)
 * of the middle of the strongest cols x rows (a board's corners are of
 * like strength: the rest is other structure); then the first seed,
 * strongest first (at most 32 tried), whose lattice_ holds the board
 * (the coarse pass's a second time with its holes filled). Returns 1 when
 * found, the corners in uv. */
static int board_(ccal_real *uv, ccal_chessboard_result *res, ccal_chessboard_ws *ws, const frame_ *f, int cols,
                  int rows, int win, int coarse)
{
    const int half = cols * rows / 2, lim = cols > rows ? cols : rows, bar_div = coarse ? COARSE_BAR_ : 10;
    int k, m, s, tries = 0;
    sort_(ws);
    for (k = 0, m = 0; k < ws->n; k++) {
        const ccal_chessboard_cand_ c = ws->cand[k];
        int q, dup = 0;
        if (m > half && c.score < ws->cand[half].score / bar_div) {
            break;
        }
        for (q = 0; q < m && !dup && !coarse; q++) { /* the coarse maxima are 6 px apart or more */
            dup = dist2_(&ws->cand[q], c.u, c.v) < CCAL_R(9);
        }
        if (!dup) {
            ws->cand[m++] = c;
        }
    }
    ws->n = m;
    if (m > 0) {
        const int32_t bar = ws->cand[(half < m ? half : m - 1)].score / bar_div;
        while (ws->n > 0 && ws->cand[ws->n - 1].score < bar) {
            ws->n--;
        }
    }
    res->candidates = ws->n > res->candidates ? ws->n : res->candidates;
    for (s = 0; s < ws->n && tries < 32; s++) {
        ccal_real st[2][2];
        int fill;
        if (!ccal_chessboard_seed_steps_(ws, s, st)) {
            continue;
        }
        tries++;
        /* the coarse pass grows again with its cells' holes filled from the
         * full response when its lattice holds no board */
        for (fill = 0; fill <= coarse; fill++) {
            const int r = lattice_(uv, res, ws, f, s, st, lim, cols, rows, win, coarse, fill);
            if (r != 0) {
                if (r > 0) {
                    return 1;
                }
                break;
            }
        }
    }
    return 0;
}

/* the refinement's Gaussian weights, exp(-k^2 / win^2) for |k| <= win */
static void gauss_(ccal_chessboard_ws *ws, int win)
{
    int k;
    for (k = -win; k <= win; k++) {
        ws->gauss[k + win] = ccal_exp_(-(ccal_real)(k * k) / (ccal_real)(win * win));
    }
}

int ccal_chessboard_refine_(ccal_real *u, ccal_real *v, ccal_chessboard_ws *ws, const uint8_t *img, int width,
                            int height, int stride, int win)
{
    gauss_(ws, win);
    return refine_(u, v, ws, img, width, height, stride, win);
}

ccal_status ccal_chessboard_find_passes_(ccal_real *uv, ccal_chessboard_result *res, ccal_chessboard_ws *ws,
                                         const uint8_t *img, int width, int height, int stride, int cols, int rows,
                                         const ccal_chessboard_cfg *cfg, int passes)
{
    const int32_t min_resp = (cfg != NULL && cfg->min_response > 0) ? cfg->min_response : 64;
    const int win = (cfg != NULL && cfg->win > 0) ? cfg->win : 5;
    ccal_chessboard_result local;
    frame_ f;
    if (res == NULL) {
        res = &local;
    }
    memset(res, 0, sizeof *res);
    res->status = CCAL_E_INVALID;
    CCAL_CHECK_(uv != NULL && ws != NULL && img != NULL && cols >= 3 && rows >= 3 &&
                cols * rows <= NC_ / 2 && width >= 4 * R_ && height >= 4 * R_ &&
                width <= CCAL_CHESSBOARD_MAX_WIDTH && stride >= width);
    CCAL_CHECK_(cfg == NULL || (cfg->min_response >= 0 && cfg->win >= 0 && cfg->win <= 15));
    gauss_(ws, win);
    frame_init_(&f, img, width, height, stride, min_resp);
    /* the coarse pass first; the full one when it finds no board (squares
     * under about 18 px, corners within 2 R_ of the frame's edge) */
    if ((passes & 1) && width > 4 * R_ && height > 4 * R_) {
        coarse_candidates_(ws, img, width, height, stride, min_resp, cols * rows / 2);
        if (board_(uv, res, ws, &f, cols, rows, win, 1)) {
            res->pass = 1;
            return done_(res, CCAL_OK);
        }
    }
    if (passes & 2) {
        candidates_(ws, img, width, height, stride, min_resp);
        if (board_(uv, res, ws, &f, cols, rows, win, 0)) {
            res->pass = 2;
            return done_(res, CCAL_OK);
        }
    }
    return done_(res, CCAL_E_NO_SOLUTION);
}

ccal_status ccal_chessboard_find(ccal_real *uv, ccal_chessboard_result *res, ccal_chessboard_ws *ws,
                                 const uint8_t *img, int width, int height, int stride, int cols, int rows,
                                 const ccal_chessboard_cfg *cfg)
{
    return ccal_chessboard_find_passes_(uv, res, ws, img, width, height, stride, cols, rows, cfg, 3);
}
