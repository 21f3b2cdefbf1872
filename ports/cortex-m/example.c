/* SPDX-License-Identifier: MIT */
/* Bare-metal Cortex-M4F example: a camera co-processor sends marker
 * centroids over a UART (docs/wire.md); the controller decodes them in the
 * receive interrupt, matches them to the marks predicted by its current
 * camera estimate and refines the pose: detect-free path,
 * wire -> match -> refine. No heap; all state is static and sized at
 * compile time.
 *
 * Hardware hook: uart0_rx_isr() reads the data register of a CMSDK UART
 * (the MPS2 boards'; change CCAL_EX_UART_BASE and the register layout for
 * yours) and must be put in the vector table by the integrator. This build
 * runs under QEMU (-M mps2-an386) with semihosting and no serial link, so
 * main() plays the co-processor: it renders a slowly moving scene, encodes
 * frames and hands every byte to the same hook the interrupt would call,
 * ccal_ex_rx_byte(). It prints one line per frame and exits 0 when every
 * pose is within tolerance of the truth. The camera has a cheap lens's
 * barrel distortion (radtan, up to several pixels at these marks), known
 * from its calibration: prediction, matching and refinement all project
 * through it. At frame BUMP the camera is knocked far past the match gate;
 * the co-processor labels that frame's marks but swaps two labels, the
 * refinement through the labels fails its chi-square test, and RANSAC
 * restarts the pose from the marks, the two flagged (ccal_pose_ransac). */
#include <string.h>
#include <stdint.h>
#include <stdio.h>

#include "ccal/ccal.h"

#define CCAL_EX_UART_BASE 0x40004000u
#define NMARK 12
#define NFRAMES 20
#define BUMP 12 /* the camera is knocked at this frame, and the co-processor labels it */

/* --- the receive side: what goes into the firmware --- */

static ccal_wire_decoder rx_dec;

/* Called once per received byte, from the interrupt. O(1). */
static void ccal_ex_rx_byte(uint8_t b)
{
    (void)ccal_wire_push(&rx_dec, b);
}

void uart0_rx_isr(void);
void uart0_rx_isr(void)
{
    volatile uint32_t *uart = (volatile uint32_t *)CCAL_EX_UART_BASE;
    /* CMSDK UART: DATA at +0, STATE at +4 (bit 1 RX full), INTCLEAR at +0xC (bit 1 RX) */
    while ((uart[1] & 2u) != 0u) {
        ccal_ex_rx_byte((uint8_t)(uart[0] & 0xFFu));
    }
    uart[3] = 2u;
}

static void irq_off(void)
{
    __asm__ volatile("cpsid i" ::: "memory");
}

static void irq_on(void)
{
    __asm__ volatile("cpsie i" ::: "memory");
}

/* The marks: 3-D positions (m), two planes so the pose is well determined. */
static ccal_real marks[NMARK * 3];

static void make_marks(void)
{
    int k;
    for (k = 0; k < NMARK; k++) {
        marks[3 * k + 0] = (ccal_real)(-0.3 + 0.2 * (k % 4));
        marks[3 * k + 1] = (ccal_real)(-0.2 + 0.2 * ((k / 4) % 3));
        marks[3 * k + 2] = (ccal_real)((k % 2) ? 0.25 : 0.0);
    }
}

typedef struct ex_state {
    ccal_camera cam;        /* current estimate */
    ccal_refine_ws ws;
    ccal_pnp_ws pws;        /* RANSAC's, for a restart */
    ccal_wire_frame frame;
    ccal_real pred[NMARK * 2], det[CCAL_WIRE_MAX_OBS * 2];
    ccal_real X[NMARK * 3], uv[NMARK * 2], scratch[NMARK * 5];
    unsigned char inlier[NMARK];
    int assign[NMARK], labelled[NMARK];
} ex_state;

static ex_state st;

/* the marker centroids' noise: uniform +-0.25 px, sigma 0.5 / sqrt(12) */
#define SIGMA_PX 0.144

/* One received frame: labelled records by id, the rest matched to the
 * prediction, then the pose refined. When that fails or its residuals fail
 * the chi-square test (p < 0.01: the camera was bumped past the gate, or a
 * mismatch), the same marks go through RANSAC, which needs no prediction
 * (*restarted = 1). Returns the status, CCAL_E_DEGENERATE when fewer than 6
 * marks were found. */
static ccal_status on_frame(ccal_refine_result *res, int *nmatched, int *restarted)
{
    int k, n = 0, nd = 0, namb;
    ccal_status s;
    *restarted = 0;
    for (k = 0; k < NMARK; k++) {
        st.labelled[k] = -1;
        if (ccal_camera_project(&st.cam, marks + 3 * k, st.pred + 2 * k, NULL, NULL, NULL) != CCAL_OK) {
            st.pred[2 * k] = st.pred[2 * k + 1] = (ccal_real)1e30; /* matches nothing */
        }
    }
    for (k = 0; k < st.frame.n; k++) {
        const ccal_real u = ccal_wire_to_px(st.frame.obs[k].u), v = ccal_wire_to_px(st.frame.obs[k].v);
        if (st.frame.obs[k].id < NMARK) {
            st.labelled[st.frame.obs[k].id] = k;
            continue;
        }
        st.det[2 * nd] = u;
        st.det[2 * nd + 1] = v;
        nd++;
    }
    s = ccal_match(st.assign, nmatched, &namb, st.pred, NMARK, st.det, nd, (ccal_real)12);
    if (s != CCAL_OK) {
        return s;
    }
    for (k = 0; k < NMARK; k++) {
        const ccal_real *d = st.labelled[k] >= 0 ? NULL : (st.assign[k] >= 0 ? st.det + 2 * st.assign[k] : NULL);
        if (st.labelled[k] >= 0) {
            st.uv[2 * n] = ccal_wire_to_px(st.frame.obs[st.labelled[k]].u);
            st.uv[2 * n + 1] = ccal_wire_to_px(st.frame.obs[st.labelled[k]].v);
        } else if (d != NULL) {
            st.uv[2 * n] = d[0];
            st.uv[2 * n + 1] = d[1];
        } else {
            continue;
        }
        st.X[3 * n] = marks[3 * k];
        st.X[3 * n + 1] = marks[3 * k + 1];
        st.X[3 * n + 2] = marks[3 * k + 2];
        n++;
    }
    *nmatched = n;
    if (n < 6) {
        return CCAL_E_DEGENERATE;
    }
    {
        ccal_refine_cfg cfg;
        ccal_camera c = st.cam;
        memset(&cfg, 0, sizeof cfg);
        cfg.max_iter = 20;
        cfg.sigma_px = (ccal_real)SIGMA_PX;
        s = ccal_refine(&c, res, &st.ws, st.X, st.uv, NULL, n, CCAL_MASK_POSE, &cfg, NULL);
        if (s == CCAL_OK && res->chi2_p >= (ccal_real)0.01) {
            st.cam = c;
            return CCAL_OK;
        }
    }
    {
        ccal_ransac_cfg rc;
        ccal_ransac_result rr;
        ccal_camera c = st.cam;
        memset(&rc, 0, sizeof rc);
        rc.sigma_px = (ccal_real)SIGMA_PX;
        rc.max_trials = 200;
        rc.seed = st.frame.seq;
        s = ccal_pose_ransac(&c, &rr, &st.pws, st.X, st.uv, n, &rc, st.inlier, st.scratch);
        if (s == CCAL_OK && rr.n_inliers >= 6) {
            st.cam = c;
            *res = rr.refine;
            res->rms_px = rr.rms_px;
            *restarted = 1;
            return CCAL_OK;
        }
        return s == CCAL_OK ? CCAL_E_DEGENERATE : s;
    }
}

/* --- the simulated co-processor (not part of a firmware) --- */

static uint32_t lcg = 12345u;

static ccal_real noise_px(void) /* uniform in [-0.25, 0.25) px */
{
    lcg = lcg * 1664525u + 1013904223u;
    return (ccal_real)((double)(lcg >> 8) / 16777216.0 * 0.5 - 0.25);
}

static void truth_at(ccal_camera *c, int i)
{
    c->cu = (ccal_real)320;
    c->cv = (ccal_real)240;
    c->f = (ccal_real)800;
    c->p = (ccal_real)1;
    c->r[0] = (ccal_real)(0.05 + 0.002 * i);
    c->r[1] = (ccal_real)(-0.10 + 0.003 * i);
    c->r[2] = (ccal_real)0.02;
    c->t[0] = (ccal_real)(0.05 + 0.004 * i);
    c->t[1] = (ccal_real)-0.03;
    c->t[2] = (ccal_real)(1.5 - 0.005 * i);
    if (i >= BUMP) { /* knocked: 0.1 rad and 6 cm, far past the match gate */
        c->r[1] += (ccal_real)0.1;
        c->t[0] += (ccal_real)0.06;
    }
    c->lens.model = CCAL_LENS_RADTAN; /* k1 k2 p1 p2 k3 of the calibration */
    c->lens.k[0] = (ccal_real)-0.28;
    c->lens.k[1] = (ccal_real)0.09;
    c->lens.k[2] = (ccal_real)0.0008;
    c->lens.k[3] = (ccal_real)-0.0005;
    c->lens.k[4] = (ccal_real)0.0;
}

static void send_frame(int i)
{
    static uint8_t bytes[CCAL_WIRE_MAX_ENCODED];
    ccal_wire_frame f;
    ccal_camera truth;
    size_t len = 0, b;
    int k;
    memset(&truth, 0, sizeof truth);
    truth_at(&truth, i);
    f.version = CCAL_WIRE_VERSION;
    f.type = CCAL_WIRE_TYPE_OBS;
    f.seq = (uint16_t)i;
    f.time_us = (uint32_t)(33333u * (uint32_t)i);
    f.n = 0;
    for (k = 0; k < NMARK; k++) {
        int j = (k * 5 + i) % NMARK; /* the co-processor's order is not ours */
        ccal_real uv[2];
        if (k == i % NMARK) {
            continue; /* one mark missed per frame */
        }
        (void)ccal_camera_project(&truth, marks + 3 * j, uv, NULL, NULL, NULL);
        (void)ccal_wire_from_px(&f.obs[f.n].u, uv[0] + noise_px());
        (void)ccal_wire_from_px(&f.obs[f.n].v, uv[1] + noise_px());
        /* labelled after the bump, two of the labels swapped (a mislabel) */
        f.obs[f.n].id = i != BUMP ? CCAL_WIRE_UNLABELLED : (uint16_t)(j == 2 ? 5 : j == 5 ? 2 : j);
        f.obs[f.n].quality = 200;
        f.n++;
    }
    (void)ccal_wire_encode(bytes, sizeof bytes, &len, &f);
    for (b = 0; b < len; b++) {
        ccal_ex_rx_byte(bytes[b]); /* what uart0_rx_isr would do */
    }
}

static double absd(double x)
{
    return x < 0 ? -x : x;
}

int main(void)
{
    int i, bad = 0;
    make_marks();
    (void)ccal_wire_decoder_init(&rx_dec);
    truth_at(&st.cam, 0);
    {
        /* how far the lens moves the marks: why the pinhole would not do */
        ccal_camera pin = st.cam;
        double worst = 0;
        int k;
        pin.lens.model = CCAL_LENS_NONE;
        memset(pin.lens.k, 0, sizeof pin.lens.k);
        for (k = 0; k < NMARK; k++) {
            ccal_real a[2], b[2];
            if (ccal_camera_project(&st.cam, marks + 3 * k, a, NULL, NULL, NULL) == CCAL_OK &&
                ccal_camera_project(&pin, marks + 3 * k, b, NULL, NULL, NULL) == CCAL_OK) {
                double d = absd((double)(a[0] - b[0])) + absd((double)(a[1] - b[1]));
                worst = d > worst ? d : worst;
            }
        }
        printf("lens: radtan, moves the marks by up to %.1f px (|du| + |dv|)\n", worst);
    }
    st.cam.r[1] += (ccal_real)0.01; /* the last calibration: ~0.6 deg and 2 cm off */
    st.cam.t[0] += (ccal_real)0.02;
    for (i = 0; i < NFRAMES; i++) {
        ccal_refine_result res;
        ccal_status s, ts;
        ccal_camera truth;
        double er = 0, et = 0;
        int k, nm = 0, restarted = 0;
        memset(&truth, 0, sizeof truth);
        send_frame(i);
        irq_off();
        ts = ccal_wire_take(&rx_dec, &st.frame);
        irq_on();
        if (ts != CCAL_OK) {
            printf("frame %d: none received (%s)\n", i, ccal_status_str(ts));
            bad++;
            continue;
        }
        memset(&res, 0, sizeof res);
        s = on_frame(&res, &nm, &restarted);
        truth_at(&truth, st.frame.seq);
        for (k = 0; k < 3; k++) {
            double dr = absd((double)(st.cam.r[k] - truth.r[k]));
            double dt = absd((double)(st.cam.t[k] - truth.t[k]));
            er = dr > er ? dr : er;
            et = dt > et ? dt : et;
        }
        printf("seq %u: %s%s, %d marks, rms %.3f px, |dr| %.2e rad, |dt| %.2f mm\n",
               (unsigned)st.frame.seq, ccal_status_str(s), restarted ? " (restarted by RANSAC)" : "", nm,
               (double)res.rms_px, er, et * 1e3);
        /* the bumped frame must be the one restart */
        if (s != CCAL_OK || er > 2e-3 || et > 3e-3 || restarted != (st.frame.seq == BUMP)) {
            bad++;
        }
    }
    printf("frames %u good, %u lost, %u CRC errors; %d out of tolerance\n",
           (unsigned)rx_dec.count.frames, (unsigned)rx_dec.count.lost,
           (unsigned)rx_dec.count.crc_errors, bad);
    return bad == 0 && rx_dec.count.frames == NFRAMES ? 0 : 1;
}
