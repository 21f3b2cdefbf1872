/* SPDX-License-Identifier: MIT */
/* Marker detection on grey frames and correspondence to predictions; see
 * ccal/detect.h. */
#include <string.h>

#include "ccal/detect.h"
#include "ccal_internal.h"

/* Otsu's threshold: the split t (class 0: <= t) maximising the between-class
 * variance of the histogram; -1 when all pixels are equal. */
static int otsu_(const uint32_t hist[256])
{
    ccal_real total = CCAL_R(0), sum = CCAL_R(0), w0 = CCAL_R(0), s0 = CCAL_R(0), best = CCAL_R(-1);
    int t, bt = -1, lo = -1, hi = -1;
    for (t = 0; t < 256; t++) {
        total += (ccal_real)hist[t];
        sum += (ccal_real)t * (ccal_real)hist[t];
        if (hist[t] > 0) {
            lo = lo < 0 ? t : lo;
            hi = t;
        }
    }
    if (lo < 0 || lo == hi) {
        return -1;
    }
    for (t = 0; t < 255; t++) {
        ccal_real w1, m0, m1, v;
        w0 += (ccal_real)hist[t];
        s0 += (ccal_real)t * (ccal_real)hist[t];
        w1 = total - w0;
        if (w0 == CCAL_R(0) || w1 == CCAL_R(0)) {
            continue;
        }
        m0 = s0 / w0;
        m1 = (sum - s0) / w1;
        v = w0 * w1 * (m0 - m1) * (m0 - m1);
        if (v > best) {
            best = v;
            bt = t;
        }
    }
    return bt;
}

static int32_t find_(ccal_detect_run_ *r, int32_t i)
{
    while (r[i].parent != i) {
        r[i].parent = r[r[i].parent].parent; /* path halving */
        i = r[i].parent;
    }
    return i;
}

/* Merges the statistics of root b into root a (reference points (x0, y) of
 * each: the sums are shifted by the parallel-axis rule). */
static void merge_(ccal_detect_run_ *a, const ccal_detect_run_ *b)
{
    ccal_real dx = (ccal_real)b->x0 - (ccal_real)a->x0, dy = (ccal_real)b->y - (ccal_real)a->y;
    a->wxx += b->wxx + CCAL_R(2) * dx * b->wx + dx * dx * b->w;
    a->wyy += b->wyy + CCAL_R(2) * dy * b->wy + dy * dy * b->w;
    a->wxy += b->wxy + dx * b->wy + dy * b->wx + dx * dy * b->w;
    a->wx += b->wx + dx * b->w;
    a->wy += b->wy + dy * b->w;
    a->w += b->w;
    a->n += b->n;
    a->bx0 = b->bx0 < a->bx0 ? b->bx0 : a->bx0;
    a->by0 = b->by0 < a->by0 ? b->by0 : a->by0;
    a->bx1 = b->bx1 > a->bx1 ? b->bx1 : a->bx1;
    a->by1 = b->by1 > a->by1 ? b->by1 : a->by1;
    a->border |= b->border;
}

static void union_(ccal_detect_run_ *r, int32_t i, int32_t j)
{
    int32_t a = find_(r, i), b = find_(r, j);
    if (a == b) {
        return;
    }
    if (b < a) {
        int32_t t = a;
        a = b;
        b = t;
    }
    merge_(&r[a], &r[b]);
    r[b].parent = a;
}

ccal_status ccal_detect(ccal_blob *blobs, int max_blobs, int *nblobs, int *threshold_used,
                        ccal_detect_ws *ws, const uint8_t *frame, int w, int h, size_t stride,
                        const ccal_detect_cfg *cfg)
{
    ccal_detect_cfg c;
    int T, x, y, nout = 0, more = 0;
    int32_t nrun = 0, prev0 = 0, prev1 = 0, k;
    CCAL_CHECK_(blobs != NULL && nblobs != NULL && ws != NULL && frame != NULL && max_blobs >= 0);
    CCAL_CHECK_(w >= 1 && h >= 1 && w <= 65535 && h <= 65535 && stride >= (size_t)w);
    memset(&c, 0, sizeof c);
    if (cfg != NULL) {
        c = *cfg;
    }
    CCAL_CHECK_(c.threshold >= 0 && c.threshold <= 255 && isfinite(c.min_roundness));
    *nblobs = 0;
    T = c.threshold;
    if (T == 0) {
        int t;
        memset(ws->hist, 0, sizeof ws->hist);
        for (y = 0; y < h; y++) {
            const uint8_t *row = frame + stride * (size_t)y;
            for (x = 0; x < w; x++) {
                ws->hist[row[x]]++;
            }
        }
        t = otsu_(ws->hist);
        if (t < 0) {
            if (threshold_used != NULL) {
                *threshold_used = 0;
            }
            return CCAL_OK; /* no contrast, no blobs */
        }
        T = c.dark ? t + 1 : t;
    }
    if (threshold_used != NULL) {
        *threshold_used = T;
    }
    for (y = 0; y < h; y++) {
        const uint8_t *row = frame + stride * (size_t)y;
        int32_t row0 = nrun, p = prev0;
        x = 0;
        while (x < w) {
            int x0, on;
            ccal_detect_run_ *r;
            /* bright: I > T, weight I - T; dark: I < T, weight T - I */
            on = c.dark ? (row[x] < T) : (row[x] > T);
            if (!on) {
                x++;
                continue;
            }
            if (nrun == CCAL_DETECT_MAX_RUNS) {
                return CCAL_E_RANGE;
            }
            x0 = x;
            r = &ws->run[nrun];
            memset(r, 0, sizeof *r);
            r->y = (uint16_t)y;
            r->x0 = (uint16_t)x0;
            while (x < w && (c.dark ? (row[x] < T) : (row[x] > T))) {
                ccal_real wt = (ccal_real)(c.dark ? T - row[x] : row[x] - T), dx = (ccal_real)(x - x0);
                r->w += wt;
                r->wx += wt * dx;
                r->wxx += wt * dx * dx;
                x++;
            }
            r->x1 = (uint16_t)(x - 1);
            r->n = (uint32_t)(x - x0);
            r->parent = nrun;
            r->bx0 = r->x0;
            r->bx1 = r->x1;
            r->by0 = r->by1 = (uint16_t)y;
            r->border = (uint8_t)(x0 == 0 || x == w || y == 0 || y == h - 1);
            /* 8-connected to the runs of the row above that overlap [x0-1, x1+1] */
            while (p < prev1 && (int)ws->run[p].x1 + 1 < x0) {
                p++;
            }
            for (k = p; k < prev1 && (int)ws->run[k].x0 <= (int)r->x1 + 1; k++) {
                union_(ws->run, nrun, k);
            }
            nrun++;
        }
        prev0 = row0;
        prev1 = nrun;
    }
    (void)prev0;
    for (k = 0; k < nrun; k++) {
        const ccal_detect_run_ *r = &ws->run[k];
        ccal_real mx, my, cxx, cyy, cxy, disc, l1, l2, rd;
        if (r->parent != k) {
            continue;
        }
        if (r->n < (c.min_area > 0 ? c.min_area : 1u) || (c.max_area > 0 && r->n > c.max_area) ||
            (c.reject_border && r->border)) {
            continue;
        }
        mx = r->wx / r->w;
        my = r->wy / r->w;
        cxx = r->wxx / r->w - mx * mx;
        cyy = r->wyy / r->w - my * my;
        cxy = r->wxy / r->w - mx * my;
        disc = ccal_sqrt_(CCAL_R(0.25) * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
        l1 = CCAL_R(0.5) * (cxx + cyy) + disc;
        l2 = CCAL_R(0.5) * (cxx + cyy) - disc;
        rd = (l1 > CCAL_R(0) && l2 > CCAL_R(0)) ? ccal_sqrt_(l2 / l1) : CCAL_R(0);
        if (r->n == 1) {
            rd = CCAL_R(1);
        }
        if (c.min_roundness > CCAL_R(0) && rd < c.min_roundness) {
            continue;
        }
        if (nout >= max_blobs || nout >= CCAL_DETECT_MAX_BLOBS) {
            more = 1;
            continue;
        }
        blobs[nout].cx = (ccal_real)r->x0 + mx;
        blobs[nout].cy = (ccal_real)r->y + my;
        blobs[nout].area = r->n;
        blobs[nout].x0 = r->bx0;
        blobs[nout].y0 = r->by0;
        blobs[nout].x1 = r->bx1;
        blobs[nout].y1 = r->by1;
        blobs[nout].roundness = rd;
        blobs[nout].mass = r->w;
        blobs[nout].on_border = r->border;
        nout++;
    }
    *nblobs = nout;
    return more ? CCAL_E_RANGE : CCAL_OK;
}

ccal_status ccal_match(int *assign, int *nmatched, int *nambiguous, const ccal_real *pred, int npred,
                       const ccal_real *det, int ndet, ccal_real gate_px)
{
    uint8_t dcount[CCAL_DETECT_MAX_BLOBS];
    int i, j, m = 0, amb = 0;
    ccal_real g2;
    CCAL_CHECK_(assign != NULL && npred >= 0 && ndet >= 0 && isfinite(gate_px) && gate_px > CCAL_R(0));
    CCAL_CHECK_((npred == 0 || pred != NULL) && (ndet == 0 || det != NULL));
    if (npred > CCAL_DETECT_MAX_BLOBS || ndet > CCAL_DETECT_MAX_BLOBS) {
        return CCAL_E_RANGE;
    }
    CCAL_CHECK_(ccal_finite_n_(pred, (size_t)npred * 2u) && ccal_finite_n_(det, (size_t)ndet * 2u));
    g2 = gate_px * gate_px;
    memset(dcount, 0, sizeof dcount);
    /* candidates within the gate, counted on both sides */
    for (i = 0; i < npred; i++) {
        int best = -1, cnt = 0;
        ccal_real bd = CCAL_R(0);
        for (j = 0; j < ndet; j++) {
            ccal_real du = det[2 * j] - pred[2 * i], dv = det[2 * j + 1] - pred[2 * i + 1];
            ccal_real d2 = du * du + dv * dv;
            if (d2 <= g2) {
                cnt++;
                if (dcount[j] < 255) {
                    dcount[j]++;
                }
                if (best < 0 || d2 < bd) {
                    best = j;
                    bd = d2;
                }
            }
        }
        /* one candidate: the nearest and only; two or more: ambiguous */
        assign[i] = (cnt == 1) ? best : ((cnt > 1) ? -2 : -1);
    }
    for (i = 0; i < npred; i++) {
        /* ambiguous itself, or its detection claimed by another prediction too */
        if (assign[i] == -2 || (assign[i] >= 0 && dcount[assign[i]] > 1)) {
            assign[i] = -1;
            amb++;
        } else if (assign[i] >= 0) {
            m++;
        }
    }
    if (nmatched != NULL) {
        *nmatched = m;
    }
    if (nambiguous != NULL) {
        *nambiguous = amb;
    }
    return CCAL_OK;
}
