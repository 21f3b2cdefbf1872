/* SPDX-License-Identifier: MIT */
/* cornercal corner: camera rotation from the three edges of a room or
 * building corner seen in one image, and the pan angles psi, phi that bring
 * the corner onto the optical axis (Fukada 1991 §4, App. B, C, D).
 *
 * Image coordinates are the paper's working coordinates, in pixels from the
 * image centre: u = u', v = rat v' (v' raw, rat = s_y / s_x), so that
 * u = f X/Z and v = f Y/Z with one focal length f = f_x.
 * Rotation matrices are Fukada's R_kw (ccal_fukada_rot): rows are the camera
 * axes in world coordinates; as a column-vector matrix R maps world
 * directions into the camera frame. */
#ifndef CCAL_CORNER_H
#define CCAL_CORNER_H

#include "ccal/config.h"
#include "ccal/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One candidate rotation. */
typedef struct ccal_corner_candidate {
    ccal_real alpha, beta, gamma; /* rad, Fukada's angles */
    ccal_real R[9];               /* (3,3) R_kw */
    ccal_real proj[6];            /* (3,2) predicted unit image direction of each world axis */
    ccal_real min_cos;            /* smallest cosine between predicted and measured direction */
} ccal_corner_candidate;

typedef struct ccal_corner_rotation_t {
    int ncand;                     /* 8 */
    ccal_corner_candidate cand[8]; /* App. B order A1..A8, or eq (16) order */
    int chosen;                    /* index of the candidate whose directions all match */
    ccal_real R[9];                /* the chosen rotation R_4w */
    ccal_real alpha, beta, gamma;  /* its angles (rad) */
    ccal_real dirs[6];             /* (3,2) unit measured axis directions used */
    /* Conditioning, for rejecting a weak answer:
     * sign_margin: the chosen candidate's min_cos (1 = every predicted axis
     *   direction equals the measured one; near 0 = a sign decided by noise);
     * runner_up: the largest min_cos among the other candidates (<= 0 when
     *   the choice is unambiguous);
     * min_sine: the smallest |sin| of the angle between two measured axis
     *   images (near 0 = two edges nearly parallel in the image). */
    ccal_real sign_margin, runner_up, min_sine;
} ccal_corner_rotation_t;

/* Image direction of one edge through the image origin from n >= 1 points
 * on it (working coordinates, the corner at the origin): the
 * total-least-squares line through the origin, oriented towards the points.
 * With one point it is that point's direction; every further point is used.
 * CCAL_E_DEGENERATE when all points are at the origin. */
ccal_status ccal_corner_edge_direction(ccal_real dir[2], const ccal_real *uv, int n);

/* Image 4 (§4.2, App. B): the images of the world X, Y, Z axes pass through
 * the image origin with directions dirs (3,2) (any length, pointing along
 * the positive axes). Computes the eight candidates of (B4)-(B6), with (B5)'s
 * denominator corrected to (a2 a3 + b2 b3) (docs/papers.md §1.2), and picks the
 * only candidate whose predicted directions (R[0][i], R[1][i]) all point like
 * the measured ones.
 * Status: CCAL_E_DEGENERATE for an axis direction of (near) zero length or
 * two axis images (nearly) parallel (|sin| < 1e-9, 1e-5 in float);
 * CCAL_E_NO_SOLUTION when (B5)/(B6) have no real solution or no candidate
 * matches all three signs. */
ccal_status ccal_corner_rotation(ccal_corner_rotation_t *out, const ccal_real dirs[6]);

/* Known f, axes not through the image origin (§4.1, eq 15-16): each edge is
 * given by the corner's image corner_uv and a direction dirs[i] (working
 * coordinates); its image line a u + b v + c = 0 has the normal
 * N = [a, b, c/f] of the plane through the lens centre, and world axis i
 * (column i of R) must be perpendicular to N_i. With columns c1 in N1's
 * plane, c2 = +-N2 x c1 / |.|, c3 = c1 x c2, the last condition
 * N2.N3 = (c1.N2)(c1.N3) is A cos 2t + B sin 2t + C = 0 in c1's angle t:
 * closed form, up to 8 candidates; the sign test uses the predicted image
 * direction of each axis at the corner. Same statuses as
 * ccal_corner_rotation, plus CCAL_E_INVALID for f <= 0. */
ccal_status ccal_corner_rotation_known_f(ccal_corner_rotation_t *out, const ccal_real corner_uv[2],
                                         const ccal_real dirs[6], ccal_real f);

/* Eq (20): R1w = Rmn^-1 R43^-1 R4w with R43 = ccal_fukada_rot(phi, psi, 0) and
 * Rmn = ccal_fukada_rot(mu, nu, 0). With nu = mu = 0 the result is R3w. */
ccal_status ccal_corner_r1w(ccal_real R1w[9], const ccal_real R4w[9], ccal_real psi,
                            ccal_real phi, ccal_real nu, ccal_real mu);

/* psi from two trial pans (App. C). In image 3 the world origin is seen at
 * (u3, v3); after turning the camera about its Y axis by trial[k][0] (rad,
 * about the rotation centre) it is seen at (trial[k][1], trial[k][2]).
 * Solves (C6)-(C7) for x1 = t_x'/Y3 and x2 = (Z3 + t_z')/Y3, (C9) for f3,
 * and the unsquared form of (C10) (coefficients as derived in docs/papers.md
 * §1.5, not as printed): P cos psi - Q sin psi = x1 with P = u3/v3 + x1,
 * Q = x2. Its two roots are in roots[0..1]; *psi is the one whose sign
 * matches u3 (the paper's rule), the smaller |psi| if both do; *nmatch says
 * how many matched (2: the paper's "try the rotation" is still needed).
 * Conditioning: t_x' enters through 1 - cos(trial angle), so trials of a
 * degree or two leave x1 and f3 sensitive to image noise (and to float
 * rounding); use trial pans of several degrees.
 * Status: CCAL_E_DEGENERATE when v3 or a trial v is 0, the two trials are
 * equal or a trial angle is 0; CCAL_E_NO_SOLUTION when no real root exists. */
typedef struct ccal_corner_psi_t {
    ccal_real psi;      /* rad */
    ccal_real f3;       /* f3x from (C9), px */
    ccal_real roots[2]; /* both roots of the unsquared equation, rad, in (-pi, pi] */
    int nmatch;
    ccal_real x1, x2;   /* t_x'/Y3, (Z3 + t_z')/Y3 */
} ccal_corner_psi_t;

ccal_status ccal_corner_psi_from_trials(ccal_corner_psi_t *out, ccal_real u3, ccal_real v3,
                                        const ccal_real trial[6]);

/* phi from two trial tilts (App. D), after the psi pan: the world origin is
 * at (0, vM); after turning about the camera X axis by trial[k][0] it is
 * seen at v = trial[k][1]. f3 from ccal_corner_psi_from_trials. Solves
 * (D4) for a = t_y'/Z_M, b = t_z'/Z_M and the unsquared form of (D5):
 * (vM/f3 + a) cos phi + (1 + b) sin phi = a, phi in [-pi/2, pi/2], with the
 * paper's sign rule (sign opposite to vM). Statuses as for psi. */
typedef struct ccal_corner_phi_t {
    ccal_real phi;
    ccal_real roots[2];
    int nroots, nmatch;
    ccal_real a, b;     /* t_y'/Z_M, t_z'/Z_M */
} ccal_corner_phi_t;

ccal_status ccal_corner_phi_from_trials(ccal_corner_phi_t *out, ccal_real vM, ccal_real f3,
                                        const ccal_real trial[4]);

/* psi and phi when f3 is known and the rotation centre is the lens centre
 * (§4.3, eq 21): psi = atan(u3/f3); after that pan the origin is at
 * v_M = f3 v3 / (u3 sin psi + f3 cos psi); phi = atan(-v_M / f3). */
ccal_status ccal_corner_psi_phi_known_f(ccal_real *psi, ccal_real *phi, ccal_real u3,
                                        ccal_real v3, ccal_real f3);

#ifdef __cplusplus
}
#endif

#endif /* CCAL_CORNER_H */
