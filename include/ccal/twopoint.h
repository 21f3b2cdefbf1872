/* SPDX-License-Identifier: MIT */
/* cornercal twopoint: translation and focal length from two reference
 * points, back through Fukada's frame chain, pair screening and ranking
 * (Fukada 1991 §5, §7).
 *
 * Coordinates: world points in mm; image points in the paper's working
 * coordinates (pixels from the image centre, u = u', v = rat v') unless
 * "raw" is said: raw image coordinates are (u', v') as measured. R4w is the
 * frame-4 rotation from ccal_corner_rotation (rows r_k: camera axes in world
 * coordinates, so X.r_k is the k-th camera coordinate of X before translation).
 */
#ifndef CCAL_TWOPOINT_H
#define CCAL_TWOPOINT_H

#include "ccal/config.h"
#include "ccal/status.h"
#include "ccal/geom.h"
#include "ccal/camera.h"
#include "ccal/refine.h"

#ifdef __cplusplus
extern "C" {
#endif

/* How eq (23) is solved for two points. */
typedef enum ccal_twopoint_method {
    /* both image equations of both points, four linear unknowns
     * f, f T.r1, f T.r2, T.r3: what produced the paper's tables */
    CCAL_TWOPOINT_FULL = 0,
    /* eq (24): the world origin exactly on the optical axis (T.r1 = T.r2 = 0),
     * the radial equation for f and T.r3 (Table 15) */
    CCAL_TWOPOINT_RADIAL = 1
} ccal_twopoint_method;

typedef struct ccal_fukada_frame4_t {
    ccal_real f;           /* f4x (px); <= 0 happens for ill-conditioned pairs (§7.1) */
    ccal_real Tr[3];       /* (T4.r1, T4.r2, T4.r3): the printed "4th row of RT matrix for T4" */
    ccal_real T[3];        /* T4, lens centre in world coordinates (eq 25 generalised) */
    ccal_real denom37;     /* eq (37)'s denominator rho1 rhoc2 - rho2 rhoc1 */
    ccal_real denom37_rel; /* denom37 / (|rho1 rhoc2| + |rho2 rhoc1|) in [-1, 1] */
    /* Reciprocal condition estimate of the solve: FULL, min/max |R_kk| of the
     * QR of the 4x4 system with its columns scaled to unit length (found by
     * Gram-Schmidt on the system's structure; the solve eliminates the
     * translation columns and takes one refinement step); RADIAL,
     * |denom37_rel|. Near 0: the pair's answer is decided by noise (§7.1);
     * compare pairs by it. */
    ccal_real rcond;
} ccal_fukada_frame4_t;

/* Frame 4 from two points: X (2,3) world, uv (2,2) working coordinates of
 * their images in image 4 with the image of the world origin subtracted
 * (raw (u' - ua', rat (v' - va'))). CCAL_E_DEGENERATE when the linear system
 * is singular (coincident points, a point at the origin for the radial form)
 * or f = 0 exactly. */
ccal_status ccal_twopoint_frame4(ccal_fukada_frame4_t *out, const ccal_real R4w[9],
                                 const ccal_real X[6], const ccal_real uv[4],
                                 ccal_twopoint_method method);

typedef struct ccal_fukada_frame3_t {
    ccal_real f;           /* f3x (px) */
    ccal_real s[3];        /* s_k = t3.(i_k - r_k) (eq 28): the printed "4th row of RT matrix for T3" */
    /* Rotation-centre vector t3 (= t4 componentwise), camera coordinates.
     * s = t3 (I - R43) cannot be inverted: I - R43 has rank 2, so t3's
     * component along the rotation axis is unobservable from one rotation,
     * and a fitted s is in general not in the range. t3 here is the paper's
     * program's choice t3 = s (I - R43)^T (docs/papers.md §1.3), which
     * reproduces its tables; t3_residual = |t3 (I - R43) - s| / |s| tells how
     * far that choice is from satisfying s = t3 (I - R43). */
    ccal_real t3[3];
    ccal_real t3_residual;
    ccal_real t4w[3], t3w[3]; /* (t4) = [t4] R4w (eq 30), (t3) = [t3] R43^-1 R4w (eq 31) */
    ccal_real T[3];           /* T3 = T4 + (t3) - (t4) (eq 26) */
    ccal_real denom37, denom37_rel, rcond; /* as for frame 4, in image 3 */
} ccal_fukada_frame3_t;

/* Frame 3 from the same two points seen in image 3 (uv3: working
 * coordinates, raw image 3 with v scaled by rat, no origin subtraction),
 * given the frame-4 solution and psi, phi (R43 = ccal_fukada_rot(phi, psi, 0)):
 * camera-4 coordinates X4 = (X.r_k - T4.r_k), [P]3 = X4 R43 - s (eq 27), and
 * the same linear solve in (f3, s) (eq 28-29). Statuses as for frame 4. */
ccal_status ccal_twopoint_frame3(ccal_fukada_frame3_t *out, const ccal_fukada_frame4_t *f4,
                                 const ccal_real R4w[9], ccal_real psi, ccal_real phi,
                                 const ccal_real X[6], const ccal_real uv3[4],
                                 ccal_twopoint_method method);

/* Frames 2 and 1 (eq 32-34) from frame 3: R3w = R43^-1 R4w, T3, t3, f3,
 * the zoom dz (f3 = f2 + dz) and the pan (nu about Y, mu about X).
 * frame 2: R2w = R3w, T2 = T3 - dz (row 3 of R3w), f2 = f3 - dz,
 *          t2 = t3 - (0, 0, dz);
 * frame 1: R1w = Rmn^-1 R2w, T1 = T2 + <t2> R1w - <t2> R2w, f1 = f2.
 * Note: T1 depends on t3's unobservable component (see ccal_fukada_frame3_t).
 * pose2/pose1 and f2/f1 may be NULL. */
ccal_status ccal_twopoint_back(ccal_fukada_pose *pose2, ccal_real *f2, ccal_fukada_pose *pose1,
                               ccal_real *f1, const ccal_fukada_pose *pose3,
                               const ccal_real t3[3], ccal_real f3, ccal_real dz, ccal_real nu,
                               ccal_real mu);

/* Everything a pair screening needs. Arrays are the caller's. */
typedef struct ccal_corner_setup {
    int n;                  /* number of reference points (>= 2, <= CCAL_MAX_POINTS) */
    const ccal_real *X;     /* (n,3) world coordinates, mm */
    const ccal_real *uv4;   /* (n,2) raw image-4 coordinates (u', v') */
    const ccal_real *uv3;   /* (n,2) raw image-3 coordinates, or NULL */
    ccal_real rat;          /* s_y / s_x */
    ccal_real origin4[2];   /* raw image-4 position of the world origin, subtracted (§6.3) */
    ccal_real R4w[9];       /* from ccal_corner_rotation */
    ccal_real psi, phi;     /* frame 3 -> 4 (only used with uv3) */
    ccal_twopoint_method method;
} ccal_corner_setup;

/* Acceptance thresholds (§7.3). A zeroed struct means the paper's values. */
typedef struct ccal_corner_screen_cfg {
    ccal_real fratio_max;   /* larger/smaller of f4, f3 at most this (0: 1.5) */
    ccal_real t_min_mm;     /* translation component at least this (0: 500 mm) */
    int t_min_count;        /* in at least this many of x, y, z, for T4 and T3 (0: 2) */
    /* A solve whose reciprocal condition (ccal_fukada_frame4_t.rcond, and
     * frame 3's) is below this is CCAL_E_DEGENERATE: its f and T are decided
     * by the data's rounding, not by the geometry (e.g. a pair through the
     * world origin, which frame 4 puts on the optical axis). The solution's
     * relative error is about (relative error of the data) / rcond.
     * 0: 1e-6 (double), 3e-5 (float). */
    ccal_real rcond_min;
} ccal_corner_screen_cfg;

typedef struct ccal_corner_pair_t {
    int i, j;                  /* indices into the setup's arrays */
    ccal_status status;        /* of the solves (CCAL_OK also when not accepted) */
    ccal_fukada_frame4_t f4;
    ccal_fukada_frame3_t f3;   /* valid when the setup has uv3 */
    int accepted;              /* passed every test of the screening */
    ccal_real mean4[2];        /* mean |calculated - measured| over all points, image 4 (u', v') px */
    ccal_real mean3[2];        /* the same in image 3 (0 without uv3) */
    ccal_real score;           /* ranking key: mean4[0] + mean4[1] + mean3[0] + mean3[1] */
} ccal_corner_pair_t;

/* Solves one pair and evaluates it against every point of the setup.
 * Returns the solve's status (also stored in out->status): CCAL_E_DEGENERATE
 * also for a solve below cfg->rcond_min (then never accepted); a pair with
 * f <= 0 is solved (and not accepted), not an error. */
ccal_status ccal_corner_pair_solve(ccal_corner_pair_t *out, const ccal_corner_setup *s, int i,
                                   int j, const ccal_corner_screen_cfg *cfg);

/* Calculated raw image coordinates of every point for a solved pair, as in
 * Tables 3, 5 (image 4: origin added back; image 3: raw), and the paper's
 * DIFFERENCES = calculated - measured. calc4/calc3/diff4/diff3 are (n,2);
 * any may be NULL (calc3/diff3 need uv3). The projection is eq (23)'s
 * algebraic one, as in the paper's tables, also for ill-conditioned pairs
 * whose f < 0 puts the points at negative depth; CCAL_E_BEHIND only when a
 * point lies in that solution's camera plane (depth exactly 0). */
ccal_status ccal_corner_reproject(ccal_real *calc4, ccal_real *diff4, ccal_real *calc3,
                                  ccal_real *diff3, const ccal_corner_setup *s,
                                  const ccal_corner_pair_t *p);

/* Every pair of the ncand candidate points cand[] (indices into the setup):
 * pairs (row-major, i < j in cand order) into pairs[0 .. ncand(ncand-1)/2),
 * which must fit in max_pairs (else CCAL_E_RANGE). *best is the accepted
 * pair with the lowest score (the documented ranking: mean absolute
 * residual over all points in both images), -1 if none was accepted; then
 * the status is CCAL_E_NO_SOLUTION, with pairs[] still filled. Duplicate
 * candidate indices: CCAL_E_INVALID. */
ccal_status ccal_corner_screen(ccal_corner_pair_t *pairs, int max_pairs, int *npairs, int *best,
                               const ccal_corner_setup *s, const int *cand, int ncand,
                               const ccal_corner_screen_cfg *cfg);

/* Tables 6 and 12 over the accepted pairs: mean of mean4/mean3 ("MEAN
 * DIFFERENCES"), the pair whose f4/f3 ratio (larger/smaller) is closest to 1
 * ("MOST NEAR (F4,F3)"), and the mean |T4 - T3| per component.
 * CCAL_E_NO_SOLUTION when no pair is accepted. */
typedef struct ccal_corner_summary_t {
    int naccepted;
    ccal_real mean4[2], mean3[2];
    int most_near;            /* index into pairs; -1 when no accepted pair has f3 > 0
                                 (a setup without image 3) */
    ccal_real most_near_ratio; /* 0 when most_near is -1 */
    ccal_real mean_dT[3];     /* meaningful only with image 3 */
} ccal_corner_summary_t;

ccal_status ccal_corner_summarise(ccal_corner_summary_t *out, const ccal_corner_pair_t *pairs,
                                  int npairs);

/* The closed-form solution of a pair, refined over every point (Nomura-style
 * Gauss-Newton on Fukada's seven parameters: f and pose; the image centre
 * (0, 0) of the raw coordinates and p = 1/rat fixed). image 4 starts from
 * (R4w, T4, f4), image 3 from (R43^-1 R4w, T3, f3). The residuals are in raw
 * pixels; the covariance is estimated from them (CCAL_COV_ESTIMATED). */
typedef struct ccal_corner_refined_t {
    ccal_camera cam;          /* the refined canonical camera (raw px) */
    ccal_fukada_camera fk;    /* the same as Fukada's R, T, f_x, rat */
    ccal_refine_result res;
    ccal_real cov[CCAL_REFINE_NPARAM * CCAL_REFINE_NPARAM]; /* of [cu cv f p r t] */
    ccal_real s2;             /* estimated residual variance (px^2) */
    ccal_real sigma_f;        /* standard deviation of f_x (px) */
    ccal_real covT[9];        /* covariance of the lens centre T (mm^2) */
    ccal_real mean_abs[2];    /* mean |residual| over all points, u' and v' (px) */
} ccal_corner_refined_t;

/* image is 4 or 3 (3 needs the setup's uv3 and a pair solved with it).
 * resid (n,2) may be NULL. Statuses of ccal_refine; the result's covariance
 * is filled only when the refinement converged. */
ccal_status ccal_corner_refine(ccal_corner_refined_t *out, ccal_refine_ws *ws,
                               const ccal_corner_setup *s, const ccal_corner_pair_t *p, int image,
                               ccal_real *resid);

#ifdef __cplusplus
}
#endif

#endif /* CCAL_TWOPOINT_H */
