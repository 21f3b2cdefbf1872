/* SPDX-License-Identifier: MIT */
/* Instructions on the Cortex-M4F (QEMU's MPS2-AN386 run with -icount
 * shift=6: every instruction advances the virtual clock by 64 ns, and
 * SysTick, on the 25 MHz processor clock, ticks every 40 ns, so an
 * instruction is 1.6 ticks) of two of issue-12's hot paths, on the
 * benchmark data:
 *   corner_pairs  Fukada's exp. 1: the rotation from the corner's three
 *                 edges and all 36 two-point pairs of the 9 candidate
 *                 points (ccal_corner_rotation, ccal_corner_screen);
 *   pose22        ccal_refine of the pose on pnp_22 from the true pose
 *                 moved as ccal-bench moves it (6 parameters).
 * Prints "RESULT m4f_<case>_instr N" lines (scripts/bench.sh) and the
 * refinement's figures. Without -icount the counts are not instructions
 * (the program says so when the clock looks free-running). */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "ccal/ccal.h"
#define PI_D 3.14159265358979323846 /* as the unit tests' test_util.h */
#include "fukada_fixture.h"
#include "pnp22.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

static ccal_refine_ws ws;

static uint32_t ticks_(void)
{
    return SYST_CVR;
}

/* instructions from two SysTick readings (a down-counter of 24 bits) */
static long instr_(uint32_t a, uint32_t b)
{
    return (long)((((a - b) & 0xFFFFFFu) * 5u + 4u) / 8u); /* ticks / 1.6 */
}

static int corner_pairs(long *n)
{
    static const int cand_ids[9] = {2, 3, 4, 8, 11, 12, 14, 15, 17};
    static fk_exp e;
    ccal_corner_setup s;
    ccal_corner_rotation_t r;
    ccal_corner_pair_t pairs[36];
    ccal_real d[6];
    int cand[9], np = 0, best = -1, k;
    uint32_t a, b;
    fk_exp_init(&e, 1);
    for (k = 0; k < 9; k++) {
        cand[k] = cand_ids[k] - 1;
    }
    a = ticks_();
    fk_axis_dirs(d, &e);
    if (ccal_corner_rotation(&r, d) != CCAL_OK) {
        return 1;
    }
    fk_setup(&s, &e, r.R);
    if (ccal_corner_screen(pairs, 36, &np, &best, &s, cand, 9, NULL) != CCAL_OK || np != 36) {
        return 1;
    }
    b = ticks_();
    *n = instr_(a, b);
    printf("corner_pairs: %d pairs, best pair %d\n", np, best);
    return 0;
}

static int pose22(long *n)
{
    ccal_camera c;
    ccal_refine_result res;
    static ccal_real X[3 * PNP22_N], uv[2 * PNP22_N];
    static const ccal_real moved[6] = {0.02f, -0.015f, 0.01f, 0.05f, -0.05f, 0.2f};
    ccal_status st;
    uint32_t a, b;
    int k;
    for (k = 0; k < PNP22_N; k++) {
        X[3 * k] = (ccal_real)pnp22_pts[k][0];
        X[3 * k + 1] = (ccal_real)pnp22_pts[k][1];
        X[3 * k + 2] = (ccal_real)pnp22_pts[k][2];
        uv[2 * k] = (ccal_real)pnp22_pts[k][3];
        uv[2 * k + 1] = (ccal_real)pnp22_pts[k][4];
    }
    memset(&c, 0, sizeof c);
    c.cu = 320;
    c.cv = 240;
    c.f = 800;
    c.p = 1;
    for (k = 0; k < 3; k++) {
        c.r[k] = (ccal_real)pnp22_rvec[k] + moved[k];
        c.t[k] = (ccal_real)pnp22_tvec[k] + moved[3 + k];
    }
    a = ticks_();
    st = ccal_refine(&c, &res, &ws, X, uv, NULL, PNP22_N, CCAL_MASK_POSE, NULL, NULL);
    b = ticks_();
    *n = instr_(a, b);
    printf("pose22: %s, %d trial steps, cost %.6g from %.6g, rms %.4f px, r (%.6f %.6f %.6f) t (%.6f %.6f %.6f)\n",
           ccal_status_str(st), res.iterations, (double)res.cost, (double)res.cost0, (double)res.rms_px,
           (double)c.r[0], (double)c.r[1], (double)c.r[2], (double)c.t[0], (double)c.t[1], (double)c.t[2]);
    return st != CCAL_OK;
}

int main(void)
{
    long n1 = 0, n2 = 0, idle;
    uint32_t a, b;
    int bad;
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 5u; /* the processor clock, no interrupt, on */
    a = ticks_();
    b = ticks_();
    idle = instr_(a, b); /* the reading itself: a few instructions */
    bad = corner_pairs(&n1);
    bad |= pose22(&n2);
    printf("RESULT m4f_corner_pairs_instr %ld\nRESULT m4f_pose22_instr %ld\n", n1 - idle, n2 - idle);
    printf("(two back-to-back clock readings: %ld instructions%s)\n", idle,
           idle > 20 || idle < 1 ? " -- not run with -icount shift=6: the counts are not instructions" : "");
    return bad;
}
