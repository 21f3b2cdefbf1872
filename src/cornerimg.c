/* SPDX-License-Identifier: MIT */
/* A photographed corner: vertex, edges and marks; see ccal/cornerimg.h. */
#include <string.h>

#include "ccal/corner.h"
#include "ccal/cornerimg.h"
#include "ccal_internal.h"

#define MIN_LINE_ 24 /* edge points for a line, and for a ray */
#define NONE_ 255

typedef ccal_cornerimg_line_ line_;
typedef ccal_cornerimg_cand_ cand_;
#define MAX_CAND_ (2 * CCAL_CORNERIMG_MAX_JUNCTIONS) /* as ws->cand */

static uint32_t rng_(uint32_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 17;
    *s ^= *s << 5;
    return *s;
}

/* the gradient is normal to direction (du, dv): within about 18 deg */
static int normal_(const ccal_cornerimg_pt_ *p, ccal_real du, ccal_real dv)
{
    const ccal_real gx = (ccal_real)p->gx, gy = (ccal_real)p->gy, a = gx * du + gy * dv;
    return a * a <= CCAL_R(0.1) * (gx * gx + gy * gy);
}

/* ---- marks ---- */

/* Point q (0..8 row by row, 4 the centre) of the 3 x 3 around blob b's
 * box, half its size out (3 px at least): its grey, clamped into the
 * frame, and whether it lay inside */
static int ring_(const ccal_blob *b, int q, const uint8_t *img, int w, int h, size_t stride, int *inside)
{
    const int mx = 3 + ((int)b->x1 - (int)b->x0) / 2, my = 3 + ((int)b->y1 - (int)b->y0) / 2;
    const int xs[3] = {(int)b->x0 - mx, ((int)b->x0 + (int)b->x1) / 2, (int)b->x1 + mx};
    const int ys[3] = {(int)b->y0 - my, ((int)b->y0 + (int)b->y1) / 2, (int)b->y1 + my};
    int x = xs[q % 3], y = ys[q / 3];
    *inside = x >= 0 && y >= 0 && x < w && y < h;
    x = x < 0 ? 0 : x >= w ? w - 1 : x;
    y = y < 0 ? 0 : y >= h ? h - 1 : y;
    return img[stride * (size_t)y + (size_t)x];
}

static int detect_at_(ccal_cornerimg_ws *ws, int *nb, int T, const uint8_t *img, int w, int h, size_t stride,
                      const ccal_cornerimg_cfg *c)
{
    ccal_detect_cfg d;
    memset(&d, 0, sizeof d);
    d.threshold = T;
    d.dark = 1;
    d.min_area = c->mark_min_area;
    d.max_area = c->mark_max_area;
    d.min_roundness = c->mark_min_roundness;
    d.reject_border = 1;
    if (ccal_detect(ws->blob, CCAL_DETECT_MAX_BLOBS, nb, NULL, &ws->scratch.det, img, w, h, stride, &d) !=
        CCAL_OK) {
        return 0;
    }
    /* a mark stands out from the face around it: the 8 points around its
     * box (ring_) in the frame each at least 12 grey levels above the
     * level (a darker patch of the face's texture does not) */
    {
        int k, m = 0, q;
        for (k = 0; k < *nb; k++) {
            const ccal_blob *b = &ws->blob[k];
            int ok = 1;
            for (q = 0; q < 9 && ok; q++) {
                int inside;
                const int g = ring_(b, q, img, w, h, stride, &inside);
                if (q != 4 && inside) {
                    ok = g >= T + 12;
                }
            }
            if (ok) {
                ws->blob[m++] = *b;
            }
        }
        *nb = m;
    }
    return 1;
}

/* A mark's centre at its own level: in its box grown by half its size
 * (3 px at least), the pixels darker than halfway between its darkest
 * pixel and the darkest of the 8 points around the box (ring_), weighted
 * by how much darker (the blob's centroid when that is empty) */
static void recentre_(const ccal_blob *b, ccal_real c[2], const uint8_t *img, int w, int h, size_t stride)
{
    const int mx = 3 + ((int)b->x1 - (int)b->x0) / 2, my = 3 + ((int)b->y1 - (int)b->y0) / 2;
    const int x0 = (int)b->x0 - mx < 0 ? 0 : (int)b->x0 - mx, x1 = (int)b->x1 + mx >= w ? w - 1 : (int)b->x1 + mx;
    const int y0 = (int)b->y0 - my < 0 ? 0 : (int)b->y0 - my, y1 = (int)b->y1 + my >= h ? h - 1 : (int)b->y1 + my;
    int x, y, lo = 255, bg = 255, mid;
    ccal_real sw = 0, sx = 0, sy = 0;
    for (y = (int)b->y0; y <= (int)b->y1; y++) {
        for (x = (int)b->x0; x <= (int)b->x1; x++) {
            const int g = img[stride * (size_t)y + (size_t)x];
            lo = g < lo ? g : lo;
        }
    }
    for (x = 0; x < 9; x++) {
        int inside;
        const int g = ring_(b, x, img, w, h, stride, &inside);
        if (x != 4) {
            bg = g < bg ? g : bg;
        }
    }
    mid = (lo + bg) / 2;
    for (y = y0; y <= y1; y++) {
        for (x = x0; x <= x1; x++) {
            const int g = img[stride * (size_t)y + (size_t)x];
            if (g < mid) {
                const ccal_real wt = (ccal_real)(mid - g);
                sw += wt;
                sx += wt * (ccal_real)x;
                sy += wt * (ccal_real)y;
            }
        }
    }
    c[0] = sw > CCAL_R(0) ? sx / sw : b->cx;
    c[1] = sw > CCAL_R(0) ? sy / sw : b->cy;
}

/* the levels below which 0.25, 0.5, 1, 2, 4 % of the pixels lie; the one
 * with the most blobs (the highest of equals: the fullest discs) is kept:
 * its largest CCAL_CORNERIMG_MAX_MARKS blobs in ws->mark, the marks in res */
static int marks_(ccal_cornerimg_result *res, ccal_cornerimg_ws *ws, const uint8_t *img, int w, int h,
                  size_t stride, const ccal_cornerimg_cfg *c)
{
    static const uint32_t frac[5] = {25, 50, 100, 200, 400}; /* per 10000 */
    uint64_t total = (uint64_t)w * (uint64_t)h, acc;
    int x, y, k, g, best = -1, bestT = 0, last = -1, nb = 0, i, j, kept = 0;
    memset(ws->hist, 0, sizeof ws->hist);
    for (y = 0; y < h; y++) {
        const uint8_t *row = img + stride * (size_t)y;
        for (x = 0; x < w; x++) {
            ws->hist[row[x]]++;
        }
    }
    for (k = 0; k < 5; k++) {
        int T;
        acc = 0;
        for (g = 0; g < 255; g++) {
            acc += ws->hist[g];
            if (acc * 10000u >= total * frac[k]) {
                break;
            }
        }
        T = g + 1 > 255 ? 255 : g + 1; /* pixels <= g */
        if (T == last) {
            continue;
        }
        last = T;
        if (detect_at_(ws, &nb, T, img, w, h, stride, c) && nb >= best && nb > 0) {
            best = nb;
            bestT = T;
            for (i = 0; i < nb; i++) { /* largest first */
                for (j = i + 1; j < nb; j++) {
                    if (ws->blob[j].area > ws->blob[i].area) {
                        const ccal_blob t = ws->blob[i];
                        ws->blob[i] = ws->blob[j];
                        ws->blob[j] = t;
                    }
                }
            }
            kept = nb < CCAL_CORNERIMG_MAX_MARKS ? nb : CCAL_CORNERIMG_MAX_MARKS;
            memcpy(ws->mark, ws->blob, sizeof(ccal_blob) * (size_t)kept);
        }
    }
    res->mark_level = bestT;
    for (i = 0; i < kept; i++) {
        recentre_(&ws->mark[i], res->mark[i], img, w, h, stride);
        res->mark_area[i] = ws->mark[i].area;
    }
    res->nmarks = kept;
    return kept;
}

/* ---- edge points ---- */

/* Sobel gx, gy of row y (1..h-2) into slot s; 0 at the row's ends */
static void sobel_(ccal_cornerimg_ws *ws, const uint8_t *img, int w, size_t stride, int y, int s)
{
    const uint8_t *a = img + stride * (size_t)(y - 1), *b = a + stride, *c = b + stride;
    int16_t *gx = ws->scratch.grad[s][0], *gy = ws->scratch.grad[s][1];
    int x;
    gx[0] = gy[0] = gx[w - 1] = gy[w - 1] = 0;
    for (x = 1; x < w - 1; x++) {
        gx[x] = (int16_t)((a[x + 1] + 2 * b[x + 1] + c[x + 1]) - (a[x - 1] + 2 * b[x - 1] + c[x - 1]));
        gy[x] = (int16_t)((c[x - 1] + 2 * c[x] + c[x + 1]) - (a[x - 1] + 2 * a[x] + a[x + 1]));
    }
}

/* |gx| + |gy| */
static int l1_(int gx, int gy)
{
    return (gx < 0 ? -gx : gx) + (gy < 0 ? -gy : gy);
}

static int mag_(const ccal_cornerimg_ws *ws, int s, int x)
{
    return l1_(ws->scratch.grad[s][0][x], ws->scratch.grad[s][1][x]);
}

/* a point on or within 3 px of a mark's box */
static int on_mark_(const ccal_cornerimg_ws *ws, int nb, int x, int y)
{
    int k;
    for (k = 0; k < nb; k++) {
        const ccal_blob *b = &ws->mark[k];
        if (x + 3 >= (int)b->x0 && x <= (int)b->x1 + 3 && y + 3 >= (int)b->y0 && y <= (int)b->y1 + 3) {
            return 1;
        }
    }
    return 0;
}

static int absg_(const ccal_cornerimg_pt_ *p)
{
    return l1_(p->gx, p->gy);
}

/* When ws->pt is full: the level raised to keep at most half the points
 * held (by |g| / 4; at least 4 above t), those below it dropped; returns
 * the new level */
static int raise_(ccal_cornerimg_ws *ws, int *n, int t)
{
    int k, b, acc = 0, m = 0, nt = t + 4;
    memset(ws->hist, 0, sizeof ws->hist);
    for (k = 0; k < *n; k++) {
        const int g = absg_(&ws->pt[k]);
        ws->hist[g / 4 > 255 ? 255 : g / 4]++;
    }
    b = 256;
    do { /* ends by b = 0: the bins hold all *n = CCAL_CORNERIMG_MAX_POINTS */
        acc += (int)ws->hist[--b];
    } while (2 * acc <= CCAL_CORNERIMG_MAX_POINTS);
    nt = 4 * (b + 1) > nt ? 4 * (b + 1) : nt;
    for (k = 0; k < *n; k++) {
        if (absg_(&ws->pt[k]) >= nt) {
            ws->pt[m++] = ws->pt[k];
        }
    }
    *n = m;
    return nt;
}

/* One sweep of the frame: the gradient maxima across the edge of at
 * least *t, not beside a mark, into ws->pt (*t raised when it is full).
 * Returns the number stored. */
static int sweep_(ccal_cornerimg_ws *ws, const uint8_t *img, int w, int h, size_t stride, int *t, int nb)
{
    int y, x, n = 0;
    sobel_(ws, img, w, stride, 1, 1);
    sobel_(ws, img, w, stride, 2, 2);
    for (y = 2; y < h - 2; y++) {
        const int s0 = (y - 1) % 3, s1 = y % 3, s2 = (y + 1) % 3;
        sobel_(ws, img, w, stride, y + 1, s2);
        for (x = 2; x < w - 2; x++) {
            const int gx = ws->scratch.grad[s1][0][x], gy = ws->scratch.grad[s1][1][x];
            const int ax = gx < 0 ? -gx : gx, ay = gy < 0 ? -gy : gy, m = ax + ay;
            int m1, m2;
            if (m < *t) {
                continue;
            }
            /* the neighbours across the edge: the gradient's direction
             * to the nearest 45 deg (tan 22.5 = 0.414 ~ 5 / 12) */
            if (12 * ay <= 5 * ax) {
                m1 = mag_(ws, s1, x - 1);
                m2 = mag_(ws, s1, x + 1);
            } else if (12 * ax <= 5 * ay) {
                m1 = mag_(ws, s0, x);
                m2 = mag_(ws, s2, x);
            } else if ((gx > 0) == (gy > 0)) {
                m1 = mag_(ws, s0, x - 1);
                m2 = mag_(ws, s2, x + 1);
            } else {
                m1 = mag_(ws, s0, x + 1);
                m2 = mag_(ws, s2, x - 1);
            }
            if (!(m > m1 && m >= m2)) {
                continue;
            }
            if (on_mark_(ws, nb, x, y)) {
                continue;
            }
            if (n == CCAL_CORNERIMG_MAX_POINTS) {
                *t = raise_(ws, &n, *t);
                if (m < *t) {
                    continue;
                }
            }
            {
                ws->pt[n].x = (int16_t)x;
                ws->pt[n].y = (int16_t)y;
                ws->pt[n].gx = (int16_t)gx;
                ws->pt[n].gy = (int16_t)gy;
                n++;
            }
        }
    }
    return n;
}

/* ---- lines ---- */

/* total least squares over the free points within gate px of line l with
 * normal gradients: l moved to their centroid and principal direction;
 * returns their number */
static int fit_(const ccal_cornerimg_ws *ws, int n, line_ *l, ccal_real gate)
{
    ccal_real su = 0, sv = 0, suu = 0, svv = 0, suv = 0, mu, mv, cuu, cvv, cuv, a;
    int k, m = 0;
    for (k = 0; k < n; k++) {
        const ccal_cornerimg_pt_ *p = &ws->pt[k];
        const ccal_real du = (ccal_real)p->x - l->cu, dv = (ccal_real)p->y - l->cv;
        const ccal_real d = -du * l->dv + dv * l->du;
        if (ws->line[k] == NONE_ && d * d <= gate * gate && normal_(p, l->du, l->dv)) {
            su += du;
            sv += dv;
            suu += du * du;
            svv += dv * dv;
            suv += du * dv;
            m++;
        }
    }
    if (m < 2) {
        return m;
    }
    mu = su / (ccal_real)m;
    mv = sv / (ccal_real)m;
    cuu = suu / (ccal_real)m - mu * mu;
    cvv = svv / (ccal_real)m - mv * mv;
    cuv = suv / (ccal_real)m - mu * mv;
    a = CCAL_R(0.5) * ccal_atan2_(CCAL_R(2) * cuv, cuu - cvv);
    l->cu += mu;
    l->cv += mv;
    l->du = ccal_cos_(a);
    l->dv = ccal_sin_(a);
    return m;
}

/* up to CCAL_CORNERIMG_MAX_LINES lines, one after another */
static int lines_(ccal_cornerimg_result *res, ccal_cornerimg_ws *ws, int n, line_ *L, int max_iter)
{
    const int st = 1 + n / 512; /* the samples' inliers counted on every st-th point */
    uint32_t seed = 0x9e3779b9u;
    int nl = 0, it, k;
    memset(ws->line, NONE_, sizeof ws->line);
    while (nl < CCAL_CORNERIMG_MAX_LINES && n >= 2) {
        line_ best;
        int bn = 0, m;
        memset(&best, 0, sizeof best);
        for (it = 0; it < max_iter; it++) {
            const int i = (int)(rng_(&seed) % (uint32_t)n), j = (int)(rng_(&seed) % (uint32_t)n);
            const ccal_cornerimg_pt_ *a = &ws->pt[i], *b = &ws->pt[j];
            ccal_real du = (ccal_real)(b->x - a->x), dv = (ccal_real)(b->y - a->y), len;
            int cnt = 0;
            res->iterations++;
            if (ws->line[i] != NONE_ || ws->line[j] != NONE_ || du * du + dv * dv < CCAL_R(100)) {
                continue;
            }
            len = ccal_sqrt_(du * du + dv * dv);
            du /= len;
            dv /= len;
            if (!normal_(a, du, dv) || !normal_(b, du, dv)) {
                continue;
            }
            for (k = 0; k < n; k += st) {
                const ccal_cornerimg_pt_ *p = &ws->pt[k];
                const ccal_real d = -(ccal_real)(p->x - a->x) * dv + (ccal_real)(p->y - a->y) * du;
                cnt += ws->line[k] == NONE_ && d * d <= CCAL_R(2.25) && normal_(p, du, dv);
            }
            if (cnt > bn) {
                bn = cnt;
                best.cu = (ccal_real)a->x;
                best.cv = (ccal_real)a->y;
                best.du = du;
                best.dv = dv;
            }
        }
        if (bn * st < MIN_LINE_) {
            break;
        }
        (void)fit_(ws, n, &best, CCAL_R(2));
        m = fit_(ws, n, &best, CCAL_R(1.5));
        if (m < MIN_LINE_) {
            break;
        }
        best.n = 0;
        for (k = 0; k < n; k++) { /* the line's points */
            const ccal_cornerimg_pt_ *p = &ws->pt[k];
            const ccal_real d = -((ccal_real)p->x - best.cu) * best.dv + ((ccal_real)p->y - best.cv) * best.du;
            if (ws->line[k] == NONE_ && d * d <= CCAL_R(2.25) && normal_(p, best.du, best.dv)) {
                ws->line[k] = (uint8_t)nl;
                best.n++;
            }
        }
        L[nl++] = best;
    }
    return nl;
}

/* the least-squares point of lines a, b, c: 0 when they are near parallel */
static int meet_(const line_ *l3[3], ccal_real v[2])
{
    ccal_real A = 0, B = 0, C = 0, bu = 0, bv = 0, det;
    int k;
    for (k = 0; k < 3; k++) {
        const ccal_real nu = -l3[k]->dv, nv = l3[k]->du, c = nu * l3[k]->cu + nv * l3[k]->cv;
        A += nu * nu;
        B += nu * nv;
        C += nv * nv;
        bu += nu * c;
        bv += nv * c;
    }
    det = A * C - B * B;
    if (!(det > CCAL_R(1e-3))) {
        return 0;
    }
    v[0] = (C * bu - B * bv) / det;
    v[1] = (A * bv - B * bu) / det;
    return 1;
}

/* Line l's points seen from v: the side most lie on (+1 / -1) and the
 * score (their number) when they are a ray from v -- 85 % on one side,
 * the nearest within 30 px of v -- else 0. */
static int ray_(const ccal_cornerimg_ws *ws, int n, int li, const line_ *l, const ccal_real v[2], int *side)
{
    ccal_real near_pos = CCAL_REAL_MAX_, near_neg = CCAL_REAL_MAX_;
    int k, pos = 0, neg = 0;
    for (k = 0; k < n; k++) {
        if (ws->line[k] == li) {
            const ccal_real t = ((ccal_real)ws->pt[k].x - v[0]) * l->du + ((ccal_real)ws->pt[k].y - v[1]) * l->dv;
            if (t >= 0) {
                pos++;
                near_pos = t < near_pos ? t : near_pos;
            } else {
                neg++;
                near_neg = -t < near_neg ? -t : near_neg;
            }
        }
    }
    *side = pos >= neg ? 1 : -1;
    if (100 * (pos >= neg ? pos : neg) < 85 * (pos + neg) || (pos >= neg ? near_pos : near_neg) > CCAL_R(30)) {
        return 0;
    }
    return pos >= neg ? pos : neg;
}

/* ---- the corner ---- */

/* The three rays refined with the vertex: each ray's direction from its
 * points (within 2 px, beyond 4 px of the vertex, normal gradients) by
 * ccal_corner_edge_direction, then the vertex as the least-squares point
 * of the rays' lines over all their points. */
static int refine_(ccal_cornerimg_junction *J, ccal_cornerimg_ws *ws, int n, ccal_real v[2],
                   ccal_real d[3][2], int iters)
{
    int it, k, r;
    for (it = 0; it < iters; it++) {
        ccal_real A = 0, B = 0, C = 0, bu = 0, bv = 0, det;
        for (r = 0; r < 3; r++) {
            ccal_real su = 0, sv = 0, ss = 0, nu, nv, c;
            int cnt = 0, m = 0, stride;
            for (k = 0; k < n; k++) {
                const ccal_cornerimg_pt_ *p = &ws->pt[k];
                const ccal_real pu = (ccal_real)p->x - v[0], pv = (ccal_real)p->y - v[1];
                const ccal_real t = pu * d[r][0] + pv * d[r][1], e = -pu * d[r][1] + pv * d[r][0];
                cnt += t > CCAL_R(4) && e * e <= CCAL_R(4) && normal_(p, d[r][0], d[r][1]);
            }
            if (cnt < MIN_LINE_) {
                return 0;
            }
            stride = (cnt + CCAL_CORNERIMG_RAY_SAMPLE - 1) / CCAL_CORNERIMG_RAY_SAMPLE;
            cnt = 0;
            for (k = 0; k < n; k++) {
                const ccal_cornerimg_pt_ *p = &ws->pt[k];
                const ccal_real pu = (ccal_real)p->x - v[0], pv = (ccal_real)p->y - v[1];
                const ccal_real t = pu * d[r][0] + pv * d[r][1], e = -pu * d[r][1] + pv * d[r][0];
                if (t > CCAL_R(4) && e * e <= CCAL_R(4) && normal_(p, d[r][0], d[r][1])) {
                    if (cnt % stride == 0 && m < CCAL_CORNERIMG_RAY_SAMPLE) {
                        ws->ray[2 * m] = pu;
                        ws->ray[2 * m + 1] = pv;
                        m++;
                    }
                    su += (ccal_real)p->x;
                    sv += (ccal_real)p->y;
                    ss += e * e;
                    cnt++;
                }
            }
            if (ccal_corner_edge_direction(d[r], ws->ray, m) != CCAL_OK) {
                return 0; /* not reached: the points are beyond 4 px */
            }
            J->edge_points[r] = cnt;
            J->edge_rms[r] = ccal_sqrt_(ss / (ccal_real)cnt);
            /* the ray's line through its points' centroid: n . x = n . centroid */
            nu = -d[r][1];
            nv = d[r][0];
            c = nu * su + nv * sv; /* times cnt */
            A += (ccal_real)cnt * nu * nu;
            B += (ccal_real)cnt * nu * nv;
            C += (ccal_real)cnt * nv * nv;
            bu += nu * c;
            bv += nv * c;
        }
        det = A * C - B * B;
        if (!(det > CCAL_R(0))) {
            return 0; /* not reached: the rays are 15 deg apart or more */
        }
        v[0] = (C * bu - B * bv) / det;
        v[1] = (A * bv - B * bu) / det;
    }
    return 1;
}

/* J's vertex v and its rays d (with J's counts) by angle from -pi */
static void order_(ccal_cornerimg_junction *J, const ccal_real v[2], ccal_real d[3][2])
{
    int order[3] = {0, 1, 2}, e[3], q, r;
    ccal_real ang[3], tr[3];
    for (q = 0; q < 3; q++) {
        ang[q] = ccal_atan2_(d[q][1], d[q][0]);
    }
    for (q = 0; q < 3; q++) {
        for (r = q + 1; r < 3; r++) {
            if (ang[order[r]] < ang[order[q]]) {
                const int sw = order[q];
                order[q] = order[r];
                order[r] = sw;
            }
        }
    }
    for (q = 0; q < 3; q++) {
        e[q] = J->edge_points[order[q]];
        tr[q] = J->edge_rms[order[q]];
    }
    for (q = 0; q < 3; q++) {
        J->edge[q][0] = d[order[q]][0];
        J->edge[q][1] = d[order[q]][1];
        J->edge_points[q] = e[q];
        J->edge_rms[q] = tr[q];
    }
    J->vertex[0] = v[0];
    J->vertex[1] = v[1];
}

ccal_status ccal_cornerimg_find(ccal_cornerimg_result *res, ccal_cornerimg_ws *ws, const uint8_t *img, int width,
                                int height, size_t stride, const ccal_cornerimg_cfg *cfg)
{
    ccal_cornerimg_cfg c;
    line_ *L;
    cand_ *cand;
    int n, nb, nl, t, i, j, k, nc = 0;
    if (res == NULL) {
        return CCAL_E_INVALID;
    }
    memset(res, 0, sizeof *res);
    memset(&c, 0, sizeof c);
    if (cfg != NULL) {
        c = *cfg;
    }
    if (ws == NULL || img == NULL || width < 16 || width > CCAL_CORNERIMG_MAX_WIDTH || height < 16 ||
        height > 65535 || stride < (size_t)width || c.min_gradient < 0 || c.min_gradient > 2040 || c.max_iter < 0 ||
        c.max_iter > 100000 || c.refine_iter < 0 || c.refine_iter > 50 || !isfinite(c.mark_min_roundness) ||
        c.mark_min_roundness < CCAL_R(0) || c.mark_min_roundness > CCAL_R(1) ||
        (c.mark_max_area > 0 && c.mark_max_area < c.mark_min_area)) {
        res->status = CCAL_E_INVALID;
        return CCAL_E_INVALID;
    }
    c.min_gradient = c.min_gradient > 0 ? c.min_gradient : 40;
    c.max_iter = c.max_iter > 0 ? c.max_iter : 400;
    c.refine_iter = c.refine_iter > 0 ? c.refine_iter : 5;
    c.mark_min_area = c.mark_min_area > 0 ? c.mark_min_area : 12u;
    c.mark_max_area = c.mark_max_area > 0 ? c.mark_max_area : (uint32_t)((uint64_t)width * (uint64_t)height / 100u);
    c.mark_min_roundness = c.mark_min_roundness > CCAL_R(0) ? c.mark_min_roundness : CCAL_R(0.25);
    nb = marks_(res, ws, img, width, height, stride, &c);
    t = c.min_gradient;
    n = sweep_(ws, img, width, height, stride, &t, nb);
    res->gradient = t;
    res->points = n;
    L = ws->lines;
    cand = ws->cand;
    nl = lines_(res, ws, n, L, c.max_iter);
    res->lines = nl;
    /* every three lines that are three rays from one point, the most
     * points first (an insertion into cand) */
    for (i = 0; i < nl; i++) {
        for (j = i + 1; j < nl; j++) {
            for (k = j + 1; k < nl; k++) {
                const line_ *l3[3];
                cand_ cd;
                int q, ok = 1, side;
                l3[0] = &L[i];
                l3[1] = &L[j];
                l3[2] = &L[k];
                if (!meet_(l3, cd.v)) {
                    continue;
                }
                cd.score = 0;
                for (q = 0; q < 3 && ok; q++) {
                    const int li = q == 0 ? i : q == 1 ? j : k;
                    const ccal_real e = -(cd.v[0] - l3[q]->cu) * l3[q]->dv + (cd.v[1] - l3[q]->cv) * l3[q]->du;
                    const int sc = ray_(ws, n, li, l3[q], cd.v, &side);
                    ok = e * e <= CCAL_R(16) && sc > 0;
                    cd.score += sc;
                    cd.d[q][0] = (ccal_real)side * l3[q]->du;
                    cd.d[q][1] = (ccal_real)side * l3[q]->dv;
                }
                /* rays at least 15 deg apart (cos 15 = 0.966) */
                for (q = 0; q < 3 && ok; q++) {
                    ok = cd.d[q][0] * cd.d[(q + 1) % 3][0] + cd.d[q][1] * cd.d[(q + 1) % 3][1] < CCAL_R(0.966);
                }
                if (ok && (nc < MAX_CAND_ || cd.score > cand[nc - 1].score)) {
                    q = nc < MAX_CAND_ ? nc++ : nc - 1;
                    for (; q > 0 && cand[q - 1].score < cd.score; q--) {
                        cand[q] = cand[q - 1];
                    }
                    cand[q] = cd;
                }
            }
        }
    }
    /* refined, each vertex once (two triples can share two rays) */
    for (i = 0; i < nc && res->njunctions < CCAL_CORNERIMG_MAX_JUNCTIONS; i++) {
        ccal_cornerimg_junction *J = &res->junction[res->njunctions];
        int dup = 0;
        if (!refine_(J, ws, n, cand[i].v, cand[i].d, c.refine_iter)) {
            continue;
        }
        for (j = 0; j < res->njunctions; j++) {
            const ccal_real du = res->junction[j].vertex[0] - cand[i].v[0],
                            dv = res->junction[j].vertex[1] - cand[i].v[1];
            dup |= du * du + dv * dv < CCAL_R(9);
        }
        if (!dup) {
            order_(J, cand[i].v, cand[i].d);
            res->njunctions++;
        }
    }
    if (res->njunctions == 0) {
        res->status = CCAL_E_NO_SOLUTION;
        return CCAL_E_NO_SOLUTION;
    }
    res->status = CCAL_OK;
    return CCAL_OK;
}

/* ---- matching ---- */

/* Gives detections to the predicted marks (ws->calc) nearest first, each
 * once, within gate: det[k] (-1 none) and its distance err[k] (gate when
 * none); the number given. */
static int give_(const ccal_cornerimg_ws *ws, int n, int nd, ccal_real gate, int *det, ccal_real *err)
{
    uint8_t used[CCAL_CORNERIMG_MAX_MARKS];
    int k, d, given = 0;
    memset(used, 0, sizeof used);
    for (k = 0; k < n; k++) {
        det[k] = -1;
        err[k] = gate;
    }
    for (;;) {
        ccal_real bd = gate * gate;
        int bk = -1, bdet = -1;
        for (k = 0; k < n; k++) {
            for (d = 0; det[k] < 0 && d < nd; d++) {
                const ccal_real du = ws->calc[2 * k] - ws->mk[2 * d], dv = ws->calc[2 * k + 1] - ws->mk[2 * d + 1];
                if (!used[d] && du * du + dv * dv <= bd) {
                    bd = du * du + dv * dv;
                    bk = k;
                    bdet = d;
                }
            }
        }
        if (bk < 0) {
            return given;
        }
        det[bk] = bdet;
        err[bk] = ccal_sqrt_(bd);
        used[bdet] = 1;
        given++;
    }
}

/* the pair in ws->pair scored: every known mark predicted, detections
 * given out (give_), the rms of the distances (gate for a mark without
 * one); *within the marks given one, *sig a signature of which; none
 * within when the marks do not project */
static ccal_real score_(ccal_cornerimg_ws *ws, const ccal_corner_setup *s, int nd, ccal_real gate, int *within,
                        uint32_t *sig, int *det, ccal_real *err)
{
    ccal_real sum = 0;
    int k;
    if (ccal_corner_reproject(ws->calc, NULL, NULL, NULL, s, &ws->pair) != CCAL_OK ||
        !ccal_finite_n_(ws->calc, 2u * (size_t)s->n)) {
        *within = 0;
        return gate;
    }
    *within = give_(ws, s->n, nd, gate, det, err);
    *sig = 2166136261u;
    for (k = 0; k < s->n; k++) {
        *sig = (*sig ^ (uint32_t)(det[k] + 1)) * 16777619u;
        sum += err[k] * err[k];
    }
    return ccal_sqrt_(sum / (ccal_real)s->n);
}

/* the search's state: the known pairs, the detections, the best so far */
typedef struct search_ {
    ccal_corner_setup s;
    int kp[8][2], np, nd;
    ccal_real rat, gate;
    int best[5]; /* junction, edge permutation, known pair, its two detections; best[0] -1: none */
} search_;

static const int perm_[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

/* junction J's edges given to the axes by permutation p: its rotation in
 * ws->rot and S's setup (origin4 J's vertex); 0 when it has none */
static int axes_(ccal_cornerimg_ws *ws, search_ *S, const ccal_cornerimg_junction *J, int p, ccal_real cu,
                 ccal_real cv)
{
    ccal_real dirs[6];
    int a;
    for (a = 0; a < 3; a++) {
        dirs[2 * a] = J->edge[perm_[p][a]][0];
        dirs[2 * a + 1] = J->edge[perm_[p][a]][1] * S->rat;
    }
    if (ccal_corner_rotation(&ws->rot, dirs) != CCAL_OK) {
        return 0;
    }
    memcpy(S->s.R4w, ws->rot.R, sizeof S->s.R4w);
    S->s.origin4[0] = J->vertex[0] - cu;
    S->s.origin4[1] = J->vertex[1] - cv;
    return 1;
}

/* known pair q given detections a, b, solved: 0 when it has no camera */
static int pair_(ccal_cornerimg_ws *ws, search_ *S, int q, int a, int b)
{
    ccal_corner_screen_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    ws->uv4[2 * S->kp[q][0]] = ws->mk[2 * a];
    ws->uv4[2 * S->kp[q][0] + 1] = ws->mk[2 * a + 1];
    ws->uv4[2 * S->kp[q][1]] = ws->mk[2 * b];
    ws->uv4[2 * S->kp[q][1] + 1] = ws->mk[2 * b + 1];
    return ccal_corner_pair_solve(&ws->pair, &S->s, S->kp[q][0], S->kp[q][1], &cfg) == CCAL_OK &&
           ws->pair.f4.f > CCAL_R(0);
}

/* every hypothesis with junction jn's edges given to the axes by p: the
 * best cost (*pbest) and the best matching other marks (*pother) */
static void hypotheses_(ccal_cornerimg_match_t *out, ccal_cornerimg_ws *ws, search_ *S, int jn, int p,
                        ccal_real *pbest, ccal_real *pother)
{
    uint32_t psig = 0;
    int q, a, b;
    for (q = 0; q < S->np; q++) {
        for (a = 0; a < S->nd; a++) {
            for (b = 0; b < S->nd; b++) {
                ccal_real c;
                uint32_t sig;
                int within;
                if (a == b) {
                    continue;
                }
                out->hypotheses++;
                if (!pair_(ws, S, q, a, b)) {
                    continue;
                }
                c = score_(ws, &S->s, S->nd, S->gate, &within, &sig, out->det, out->err);
                if (within < 3) { /* the pair itself and one more */
                    continue;
                }
                if (c < *pbest) {
                    if (sig != psig) {
                        *pother = *pbest;
                    }
                    *pbest = c;
                    psig = sig;
                    if (S->best[0] < 0 || c < out->cost) {
                        out->cost = c;
                        S->best[0] = jn;
                        S->best[1] = p;
                        S->best[2] = q;
                        S->best[3] = a;
                        S->best[4] = b;
                    }
                } else if (sig != psig && c < *pother) {
                    *pother = c;
                }
            }
        }
    }
}

ccal_status ccal_cornerimg_match(ccal_cornerimg_match_t *out, ccal_cornerimg_ws *ws,
                                 const ccal_cornerimg_result *res, const ccal_real *X, int n, ccal_real cu,
                                 ccal_real cv, ccal_real rat, ccal_real gate_px, int max_pairs)
{
    search_ S;
    int p, q, k, d, a, b, jn;
    ccal_real(*pbest)[6], (*pother)[6];
    if (out == NULL) {
        return CCAL_E_INVALID;
    }
    memset(out, 0, sizeof *out);
    out->status = CCAL_E_INVALID;
    if (ws == NULL || res == NULL || X == NULL || n < 3 || n > CCAL_CORNERIMG_MAX_MARKS || max_pairs < 0 ||
        max_pairs > 8 || !isfinite(cu) || !isfinite(cv) || !isfinite(rat) || !(rat > CCAL_R(0)) ||
        !isfinite(gate_px) || !(gate_px > CCAL_R(0)) || res->status != CCAL_OK || res->nmarks < 0 ||
        res->nmarks > CCAL_CORNERIMG_MAX_MARKS || res->njunctions < 1 ||
        res->njunctions > CCAL_CORNERIMG_MAX_JUNCTIONS || !ccal_finite_n_(X, (size_t)n * 3u) ||
        !ccal_finite_n_(&res->mark[0][0], 2u * (size_t)res->nmarks)) {
        return CCAL_E_INVALID;
    }
    for (jn = 0; jn < res->njunctions; jn++) {
        if (!ccal_finite_n_(res->junction[jn].vertex, 2u) || !ccal_finite_n_(&res->junction[jn].edge[0][0], 6u)) {
            return CCAL_E_INVALID;
        }
    }
    memset(&S, 0, sizeof S);
    pbest = ws->pbest;
    pother = ws->pother;
    max_pairs = max_pairs > 0 ? max_pairs : 3;
    S.nd = res->nmarks;
    S.rat = rat;
    S.gate = gate_px;
    S.best[0] = -1;
    for (d = 0; d < S.nd; d++) {
        ws->mk[2 * d] = res->mark[d][0] - cu;
        ws->mk[2 * d + 1] = res->mark[d][1] - cv;
    }
    /* the known pairs farthest apart */
    while (S.np < max_pairs) {
        ccal_real bd = CCAL_R(-1);
        int bi = -1, bj = -1;
        for (a = 0; a < n; a++) {
            for (b = a + 1; b < n; b++) {
                const ccal_real dx = X[3 * a] - X[3 * b], dy = X[3 * a + 1] - X[3 * b + 1],
                                dz = X[3 * a + 2] - X[3 * b + 2], dd = dx * dx + dy * dy + dz * dz;
                int used = 0;
                for (q = 0; q < S.np; q++) {
                    used |= S.kp[q][0] == a && S.kp[q][1] == b;
                }
                if (!used && dd > bd) {
                    bd = dd;
                    bi = a;
                    bj = b;
                }
            }
        }
        if (bi < 0) {
            break;
        }
        S.kp[S.np][0] = bi;
        S.kp[S.np][1] = bj;
        S.np++;
    }
    memset(ws->uv4, 0, sizeof ws->uv4);
    S.s.n = n;
    S.s.X = X;
    S.s.uv4 = ws->uv4;
    S.s.rat = rat;
    S.s.method = CCAL_TWOPOINT_FULL;
    out->cost = out->cost_axes = out->cost_marks = out->cost_junction = gate_px;
    for (jn = 0; jn < res->njunctions; jn++) {
        for (p = 0; p < 6; p++) {
            pbest[jn][p] = pother[jn][p] = gate_px;
            if (axes_(ws, &S, &res->junction[jn], p, cu, cv)) {
                hypotheses_(out, ws, &S, jn, p, &pbest[jn][p], &pother[jn][p]);
            }
        }
    }
    if (S.best[0] < 0) {
        out->status = CCAL_E_NO_SOLUTION;
        return CCAL_E_NO_SOLUTION;
    }
    out->junction = S.best[0];
    for (jn = 0; jn < res->njunctions; jn++) { /* the runners-up */
        for (p = 0; p < 6; p++) {
            ccal_real *r = jn != S.best[0] ? &out->cost_junction : p != S.best[1] ? &out->cost_axes : NULL;
            if (r != NULL && pbest[jn][p] < *r) {
                *r = pbest[jn][p];
            }
        }
    }
    out->cost_marks = pother[S.best[0]][S.best[1]];
    /* the chosen hypothesis again, and its marks given out nearest first */
    (void)axes_(ws, &S, &res->junction[S.best[0]], S.best[1], cu, cv);
    (void)pair_(ws, &S, S.best[2], S.best[3], S.best[4]);
    (void)ccal_corner_reproject(ws->calc, NULL, NULL, NULL, &S.s, &ws->pair);
    for (a = 0; a < 3; a++) {
        out->axis_edge[a] = perm_[S.best[1]][a];
    }
    memcpy(out->R, ws->rot.R, sizeof out->R);
    out->f = ws->pair.f4.f;
    out->matched = give_(ws, n, S.nd, gate_px, out->det, out->err);
    for (k = 0; k < n; k++) { /* the next detection from each prediction */
        out->next[k] = CCAL_R(4) * gate_px;
        for (d = 0; d < S.nd; d++) {
            const ccal_real du = ws->calc[2 * k] - ws->mk[2 * d], dv = ws->calc[2 * k + 1] - ws->mk[2 * d + 1];
            const ccal_real e = ccal_sqrt_(du * du + dv * dv);
            if (d != out->det[k] && e < out->next[k]) {
                out->next[k] = e;
            }
        }
    }
    out->status = CCAL_OK;
    return CCAL_OK;
}
