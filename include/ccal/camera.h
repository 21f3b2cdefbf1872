/* SPDX-License-Identifier: MIT */
/* cornercal camera: one canonical camera model (pinhole and an OpenCV lens)
 * with analytic Jacobians, and adapters to each paper's parameterisation.
 *
 * Canonical model (column vectors, pixels):
 *   x_c = R(r) X + t,  (x, y) = (x_c/z_c, y_c/z_c),
 *   (xd, yd) = the lens's distortion of (x, y)      (ccal/lens.h),
 *   u = cu + f xd,  v = cv + f p yd
 * with r the rotation vector of R_cam_world (see ccal_rodrigues), t the
 * translation, (cu, cv) the principal point, f the focal length in u pixels
 * and p the aspect (f_v = f p). These are exactly OpenCV's conventions:
 * rvec = r, tvec = t, fx = f, fy = f p, cx = cu, cy = cv, distCoeffs = the
 * lens's k[] (pixel centres at integer coordinates, (0, 0) the centre of the
 * top-left pixel). The optimisation parameter order is
 * [cu cv f p | r0 r1 r2 | t0 t1 t2]; Nomura 2005's (U = C + F [X/Z, P Y/Z])
 * is this model in normalised units with no lens.
 *
 * Start every ccal_camera from zero (memset, = {0} or a ccal_camera_from_*
 * adapter): a zero lens is CCAL_LENS_NONE, the ideal pinhole, and a zero
 * image size means "not known".
 */
#ifndef CCAL_CAMERA_H
#define CCAL_CAMERA_H

#include "ccal/config.h"
#include "ccal/status.h"
#include "ccal/geom.h"
#include "ccal/lens.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ccal_camera {
    ccal_real cu, cv; /* principal point (px) */
    ccal_real f;      /* focal length along u (px) */
    ccal_real p;      /* aspect: focal length along v is f * p */
    ccal_real r[3];   /* rotation vector of R_cam_world */
    ccal_real t[3];   /* x_cam = R X + t */
    ccal_lens lens;   /* distortion (zero: CCAL_LENS_NONE) */
    int width, height; /* image size in pixels (0: not known) */
} ccal_camera;

/* A camera with its rotation matrix and the matrix's derivatives evaluated
 * once, for projecting many points. Fill with ccal_camera_prepare, starting
 * from a zeroed struct (= {0}, memset) or one it prepared before: it reuses
 * the lens's valid radius when lens_magic says the struct holds that lens's
 * (a struct of stack garbage must not pass for a prepared one). */
typedef struct ccal_camera_prep {
    ccal_camera cam;
    ccal_real R[9];      /* (3,3) */
    ccal_real Jl[9];     /* (3,3) left Jacobian of r: d(R X)/dr = -[R X]x Jl */
    ccal_real r_valid2;  /* squared valid radius of the lens (ccal_lens_check) */
    unsigned lens_magic; /* r_valid2 is cam.lens's: preparing the same lens again
                            skips the search (a refinement re-prepares at every step) */
} ccal_camera_prep;

/* Validates cam (finite values, f > 0, p > 0, a lens ccal_lens_check
 * accepts, width and height >= 0) and fills prep. CCAL_E_INVALID
 * otherwise; CCAL_E_RANGE for a lens that folds at once (ccal_lens_check). */
ccal_status ccal_camera_prepare(ccal_camera_prep *prep, const ccal_camera *cam);

/* Projects world point X. Each Jacobian may be NULL:
 *   J_intr  (2,4): d[u v] / d[cu cv f p]
 *   J_pose  (2,6): d[u v] / d[r0 r1 r2 t0 t1 t2]
 *   J_point (2,3): d[u v] / d[X0 X1 X2]
 * Row-major: J[ncols*row + col]. Returns CCAL_E_BEHIND when z_c <= 0
 * (nothing written), CCAL_E_RANGE when the point lies beyond the lens's
 * valid radius (x^2 + y^2 > r_valid^2: the distortion folds back there) or
 * a Jacobian asked for overflows (the outputs are then unspecified),
 * CCAL_E_INVALID for NULL/non-finite input. */
ccal_status ccal_camera_project_prepared(const ccal_camera_prep *prep,
                                         const ccal_real X[3], ccal_real uv[2],
                                         ccal_real J_intr[8], ccal_real J_pose[12],
                                         ccal_real J_point[6]);

/* As ccal_camera_project_prepared, plus J_dist (2, CCAL_LENS_NK), may be
 * NULL: d[u v] / d k in the order of the lens's k[] (columns past the
 * model's count are 0). */
ccal_status ccal_camera_project_full(const ccal_camera_prep *prep, const ccal_real X[3],
                                     ccal_real uv[2], ccal_real J_intr[8], ccal_real J_pose[12],
                                     ccal_real J_point[6], ccal_real J_dist[2 * CCAL_LENS_NK]);

/* ccal_camera_project_full for n >= 0 points X (n,3) at once: point i's
 * outputs at uv + 2i, J_intr + 8i, J_pose + 12i, J_point + 6i and
 * J_dist + 2 CCAL_LENS_NK i (each Jacobian array may be NULL), its status
 * at status[i] (status may be NULL). Returns CCAL_OK when every point
 * projected, else the status of the first one that did not; the outputs
 * of a point that does not project are unspecified, every other point's
 * are written. CCAL_E_INVALID for a NULL prep, X or uv or n < 0. The
 * radtan lens takes two points at a time through the same arithmetic
 * where the compiler has GNU C's vector types for the target's vector
 * registers (cv::projectPoints is a batch call too); other models call
 * ccal_camera_project_full per point. */
ccal_status ccal_camera_project_n(const ccal_camera_prep *prep, const ccal_real *X, int n, ccal_real *uv,
                                  ccal_real *J_intr, ccal_real *J_pose, ccal_real *J_point,
                                  ccal_real *J_dist, ccal_status *status);

/* The normalised undistorted coordinates xn = (x, y) of the ray that a pixel
 * (u, v) sees: the inverse of the intrinsics and of the lens
 * (ccal_lens_undistort with max_iter steps; *iterations may be NULL). The
 * closed-form methods (two-point solve, DLT, linear triangulation) take
 * these, times f, when a camera has a lens. Statuses as ccal_lens_undistort;
 * CCAL_E_INVALID also for a camera ccal_camera_prepare refuses. */
ccal_status ccal_camera_normalise(const ccal_camera_prep *prep, const ccal_real uv[2],
                                  ccal_real xn[2], int max_iter, int *iterations);

/* One-shot form: prepares cam and projects one point. */
ccal_status ccal_camera_project(const ccal_camera *cam, const ccal_real X[3],
                                ccal_real uv[2], ccal_real J_intr[8],
                                ccal_real J_pose[12], ccal_real J_point[6]);

/* Fukada 1991: row-vector pose (P) = [P] R + T, image (1) u' = f_x X/Z,
 * v' = f_y Y/Z with f_y = f_x / rat (rat = s_y / s_x), in pixels relative to
 * the image centre (uc, vc): raw pixel = centre + (u', v'). The paper works
 * with v = rat v' (eq 23), which is f_x Y/Z. */
typedef struct ccal_fukada_camera {
    ccal_fukada_pose pose; /* R_kw and lens centre T */
    ccal_real fx;          /* focal length in u pixels */
    ccal_real rat;         /* aspect ratio s_y / s_x */
    ccal_real uc, vc;      /* image centre (px); 0, 0 for centred coordinates */
} ccal_fukada_camera;

/* CCAL_E_INVALID for non-finite values, fx <= 0, rat <= 0 or a pose matrix
 * that is not a rotation. The papers' cameras are pinholes: every "from"
 * adapter gives a camera with no lens, and every "to" adapter returns
 * CCAL_E_RANGE for a camera with one (rather than silently dropping it). */
ccal_status ccal_camera_from_fukada(ccal_camera *cam, const ccal_fukada_camera *fk);
ccal_status ccal_camera_to_fukada(ccal_fukada_camera *fk, const ccal_camera *cam);

/* Kaneko & Ikemoto 2002: lens centre O*, angles (theta, phi, alpha) of eq (1),
 * magnification B = C f (eq 4); image-board pixels X = XGB - c,
 * Z = c - ZGB (eq 5, c = 255.5 on a 512 x 512 board). The canonical camera
 * gives (u, v) = (XGB, ZGB) directly: its axes are (x, y, z) = (X*, -Z*, Y*)
 * of the paper's camera frame. */
#define CCAL_KANEKO_BOARD_CENTRE 255.5

typedef struct ccal_kaneko_camera {
    ccal_real O[3];               /* lens centre (world units) */
    ccal_real theta, phi, alpha;  /* rad, eq (1) */
    ccal_real B;                  /* magnification (px) */
} ccal_kaneko_camera;

/* CCAL_E_INVALID for non-finite values or B <= 0. */
ccal_status ccal_camera_from_kaneko(ccal_camera *cam, const ccal_kaneko_camera *kc,
                                    ccal_real board_centre);
/* CCAL_E_RANGE when cam is not a Kaneko camera: p differs from 1 or the
 * principal point from (c, c) by more than 1e-6 relative (1e-4 in float). */
ccal_status ccal_camera_to_kaneko(ccal_kaneko_camera *kc, const ccal_camera *cam,
                                  ccal_real board_centre);

/* Nomura 2005 eq (4)-(5): U = C + F [X/Z, P Y/Z] in image coordinates
 * normalised by n_u / 2, c = cRw w + T with cRw = ccal_nomura_rot(phi, theta,
 * psi). half_width = n_u / 2 converts to pixels (canonical cu = Cu h,
 * cv = Cv h, f = F h); half_width = 1 keeps the normalised units. */
typedef struct ccal_nomura_camera {
    ccal_real Cu, Cv, F, P;
    ccal_real T[3];
    ccal_real phi, theta, psi;
} ccal_nomura_camera;

/* CCAL_E_INVALID for non-finite values, F <= 0, P <= 0 or half_width <= 0. */
ccal_status ccal_camera_from_nomura(ccal_camera *cam, const ccal_nomura_camera *nc,
                                    ccal_real half_width);
ccal_status ccal_camera_to_nomura(ccal_nomura_camera *nc, const ccal_camera *cam,
                                  ccal_real half_width);

#ifdef __cplusplus
}
#endif

#endif /* CCAL_CAMERA_H */
