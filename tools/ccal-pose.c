/* SPDX-License-Identifier: MIT */
/* ccal-pose: a calibrated camera's pose from points of known position,
 * some of them possibly mismatched: P3P inside RANSAC, the refinement on
 * the inliers, the pose's covariance, the chi-square test of the fit and
 * the outliers by id (ccal/pnp.h). Host tool (stdio and the heap). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ccal/ccal.h"
#include "camera_file.h"
#include "csv.h"
#include "args.h"
#include "out.h"

/* the chi-square test's level: below it the fit is reported inconsistent */
#define FIT_LEVEL 0.01

static void usage(FILE *f)
{
    (void)fprintf(f,
        "usage: ccal-pose --camera CAMERA.yaml --points FILE.csv [--sigma-px S] [--alpha A]\n"
        "                 [--seed N] [--max-trials N] [--json] [--out POSE.yaml [--ros]]\n"
        "\n"
        "The pose (rvec, tvec: x_cam = R(rvec) X + tvec, OpenCV's convention) of the\n"
        "camera of an OpenCV or ROS camera file (its intrinsics and lens are kept; a\n"
        "pose in the file is ignored) from points of known position and their pixels,\n"
        "with no prior pose: three-point solutions inside RANSAC, then least squares\n"
        "on the inliers.\n"
        "\n"
        "  --camera CAMERA.yaml  OpenCV FileStorage or ROS camera_info YAML\n"
        "  --points FILE.csv     columns id,X,Y,Z,u,v (world units; pixels with u right,\n"
        "                        v down, origin at the top-left pixel's centre); at\n"
        "                        least 4 rows; '#' lines are comments\n"
        "  --sigma-px S          noise of each pixel coordinate (default 1)\n"
        "  --alpha A             an outlier is a point whose residual exceeds the\n"
        "                        chi-square (2 dof) bound at 1 - A: sqrt(-2 ln A) sigma,\n"
        "                        so a good point is flagged with probability A or less\n"
        "                        (default 0.001: 3.72 sigma)\n"
        "  --seed N              seed of RANSAC's generator (default 0; same seed, same\n"
        "                        result)\n"
        "  --max-trials N        cap on the samples drawn (default 1000)\n"
        "  --json                one JSON object: status, rvec, tvec, rms_px, inliers\n"
        "                        [ids], outliers [ids], sigma {rvec, tvec} (1-sigma, from\n"
        "                        the covariance of the fit at --sigma-px), chi2, dof,\n"
        "                        chi2_p, fit_ok, trials\n"
        "  --out POSE.yaml       write the camera with the pose (OpenCV YAML, or ROS\n"
        "                        camera_info with --ros)\n"
        "  --help                this text\n"
        "\n"
        "The fit test: chi2 is the inliers' sum of squared residuals over sigma^2 with\n"
        "dof = 2 inliers - 6; chi2_p = P(chi2_dof >= chi2). fit_ok is chi2_p >= 0.01;\n"
        "when it is not, the pose is still printed (and written), with a warning: the\n"
        "inliers do not fit the stated sigma (a wrong sigma, intrinsics or lens, or\n"
        "mismatches too close to tell). A second warning says when more than half\n"
        "the points are outliers (mismatches, or --sigma-px below the pixels' noise:\n"
        "the few points left then fit it by selection).\n"
        "Exit status: 0 pose found and the fit consistent, 3 pose found but the fit\n"
        "test failed, 1 no pose (no consensus of 4 points, degenerate inliers),\n"
        "2 bad usage or input (message names file:line).\n"
        "Example: ccal-pose --camera data/pose-demo/camera.yaml \\\n"
        "           --points data/pose-demo/points.csv --json\n");
}

typedef struct pts {
    int n;
    int *id;
    ccal_real *X, *uv;
} pts;

static void pts_free(pts *p)
{
    free(p->id);
    free(p->X);
    free(p->uv);
}

/* id,X,Y,Z,u,v of path into p; 0 ok, 2 with a message */
static int read_points(pts *p, const char *path)
{
    static const char *cols[6] = {"id", "X", "Y", "Z", "u", "v"};
    csv_table t;
    int ci[6], k;
    size_t r;
    memset(p, 0, sizeof *p);
    if (csv_read(&t, path) != 0) {
        return 2;
    }
    if (csv_cols(&t, cols, 6, ci, "ccal-pose", "id,X,Y,Z,u,v") != 0) {
        csv_free(&t);
        return 2;
    }
    if (t.nrows < 4 || t.nrows > 1000000) {
        (void)fprintf(stderr, "ccal-pose: %s: %zu points; need 4 to 1000000\n", path, t.nrows);
        csv_free(&t);
        return 2;
    }
    p->n = (int)t.nrows;
    p->id = malloc(t.nrows * sizeof *p->id);
    p->X = malloc(t.nrows * 3 * sizeof *p->X);
    p->uv = malloc(t.nrows * 2 * sizeof *p->uv);
    if (p->id == NULL || p->X == NULL || p->uv == NULL) {
        (void)fprintf(stderr, "ccal-pose: out of memory\n");
        pts_free(p);
        csv_free(&t);
        return 2;
    }
    for (r = 0; r < t.nrows; r++) {
        double v[5];
        size_t q;
        if (csv_int(&t, r, ci[0], -1000000000L, 1000000000L, &p->id[r]) != 0) {
            pts_free(p);
            csv_free(&t);
            return 2;
        }
        for (k = 0; k < 5; k++) {
            if (csv_double(&t, r, ci[1 + k], &v[k]) != 0) {
                pts_free(p);
                csv_free(&t);
                return 2;
            }
        }
        for (q = 0; q < r; q++) {
            if (p->id[q] == p->id[r]) {
                (void)fprintf(stderr, "ccal-pose: %s:%d: id %d repeated\n", path, t.lineno[r], p->id[r]);
                pts_free(p);
                csv_free(&t);
                return 2;
            }
        }
        for (k = 0; k < 3; k++) {
            p->X[3 * r + (size_t)k] = (ccal_real)v[k];
        }
        p->uv[2 * r] = (ccal_real)v[3];
        p->uv[2 * r + 1] = (ccal_real)v[4];
    }
    csv_free(&t);
    return 0;
}

/* a real option value in (lo, hi), or a message */
static int parse_pos(const char *opt, const char *s, double lo, double hi, double *v)
{
    if (!tool_parse_double(s, lo, hi, v)) {
        (void)fprintf(stderr, "ccal-pose: %s: '%s' is not a number in (%g, %g)\n", opt, s, lo, hi);
        return 0;
    }
    return 1;
}

static void print_ids(const pts *p, const unsigned char *in, int want)
{
    int i, first = 1;
    (void)printf("[");
    for (i = 0; i < p->n; i++) {
        if (in[i] == want) {
            (void)printf("%s%d", first ? "" : ", ", p->id[i]);
            first = 0;
        }
    }
    (void)printf("]");
}

static void print_vec(const char *key, const double *v, int comma)
{
    (void)printf("%s\"%s\": [", comma ? ", " : "", key);
    tool_jnum(stdout, v[0]);
    (void)printf(", ");
    tool_jnum(stdout, v[1]);
    (void)printf(", ");
    tool_jnum(stdout, v[2]);
    (void)printf("]");
}

static const tool_opt OPTS_[] = {{"--camera", 1}, {"--points", 1}, {"--sigma-px", 1}, {"--alpha", 1},
                                 {"--seed", 1}, {"--max-trials", 1}, {"--json", 0}, {"--out", 1},
                                 {"--ros", 0}};

int main(int argc, char **argv)
{
    const char *cam_path = NULL, *pt_path = NULL, *out_path = NULL;
    double sigma = 1, alpha = 1e-3, rv[3], tv[3], sr[3], st[3];
    long seed = 0, max_trials = 1000;
    int json = 0, ros = 0, i, k, rc;
    camfile cf;
    pts p;
    ccal_ransac_cfg cfg;
    ccal_ransac_result res;
    ccal_status s;
    static ccal_pnp_ws ws;
    static ccal_real cov[CCAL_REFINE_NPARAM * CCAL_REFINE_NPARAM];
    unsigned char *in;
    ccal_real *scratch;
    int have_cov = 0;
    rc = tool_args("ccal-pose", &argc, &argv, OPTS_, (int)(sizeof OPTS_ / sizeof OPTS_[0]));
    if (rc != 0) {
        return rc;
    }
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(argv[i], "--json") == 0) {
            json = 1;
        } else if (strcmp(argv[i], "--ros") == 0) {
            ros = 1;
        } else if (strcmp(argv[i], "--camera") == 0 && i + 1 < argc) {
            cam_path = argv[++i];
        } else if (strcmp(argv[i], "--points") == 0 && i + 1 < argc) {
            pt_path = argv[++i];
        } else if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            out_path = argv[++i];
        } else if (strcmp(argv[i], "--sigma-px") == 0 && i + 1 < argc) {
            if (!parse_pos("--sigma-px", argv[++i], 0, 1e6, &sigma)) {
                return 2;
            }
        } else if (strcmp(argv[i], "--alpha") == 0 && i + 1 < argc) {
            if (!parse_pos("--alpha", argv[++i], 0, 1, &alpha)) {
                return 2;
            }
        } else if (strcmp(argv[i], "--seed") == 0 && i + 1 < argc) {
            if (!tool_parse_long(argv[++i], 0, 2147483647L, &seed)) {
                (void)fprintf(stderr, "ccal-pose: --seed: '%s' is not an integer in 0..2147483647\n", argv[i]);
                return 2;
            }
        } else if (strcmp(argv[i], "--max-trials") == 0 && i + 1 < argc) {
            if (!tool_parse_long(argv[++i], 1, 100000000L, &max_trials)) {
                (void)fprintf(stderr, "ccal-pose: --max-trials: '%s' is not an integer in 1..100000000\n", argv[i]);
                return 2;
            }
        } else {
            (void)fprintf(stderr, "ccal-pose: unexpected argument '%s'\n\n", argv[i]);
            usage(stderr);
            return 2;
        }
    }
    if (cam_path == NULL || pt_path == NULL || (ros && out_path == NULL)) {
        (void)fprintf(stderr, "ccal-pose: --camera and --points are required (--ros needs --out)\n\n");
        usage(stderr);
        return 2;
    }
    if (camfile_read(&cf, "ccal-pose", cam_path) != 0) {
        return 2;
    }
    if (read_points(&p, pt_path) != 0) {
        return 2;
    }
    in = malloc((size_t)p.n);
    scratch = malloc((size_t)p.n * 5 * sizeof *scratch);
    if (in == NULL || scratch == NULL) {
        (void)fprintf(stderr, "ccal-pose: out of memory\n");
        rc = 2;
        goto done;
    }
    memset(&cfg, 0, sizeof cfg);
    cfg.sigma_px = (ccal_real)sigma;
    cfg.alpha = (ccal_real)alpha;
    cfg.max_trials = (int)max_trials;
    cfg.seed = (uint32_t)seed;
    s = ccal_pose_ransac(&cf.cam, &res, &ws, p.X, p.uv, p.n, &cfg, in, scratch);
    if (s == CCAL_E_INVALID) {
        (void)fprintf(stderr, "ccal-pose: %s: the input was refused (%s)\n", pt_path, ccal_status_str(s));
        rc = 2;
        goto done;
    }
    if (s == CCAL_OK || s == CCAL_E_NOT_CONVERGED || s == CCAL_E_DIVERGED) {
        cf.has_pose = 1;
        have_cov = ccal_refine_covariance(cov, NULL, &ws.refine, &cf.cam, scratch, scratch + 3 * p.n, NULL,
                                          res.n_inliers, CCAL_MASK_POSE, CCAL_COV_GIVEN) == CCAL_OK;
        for (k = 0; k < 3; k++) {
            rv[k] = (double)cf.cam.r[k];
            tv[k] = (double)cf.cam.t[k];
            sr[k] = have_cov ? sigma * sqrt((double)cov[CCAL_REFINE_NPARAM * (4 + k) + 4 + k]) : (double)NAN;
            st[k] = have_cov ? sigma * sqrt((double)cov[CCAL_REFINE_NPARAM * (7 + k) + 7 + k]) : (double)NAN;
        }
        rc = (double)res.chi2_p >= FIT_LEVEL ? 0 : 3;
    } else {
        rc = 1;
    }
    if (rc != 1 && out_path != NULL &&
        camfile_write(&cf, ros ? CAMFILE_ROS : CAMFILE_OPENCV, "ccal-pose", out_path) != 0) {
        rc = 2;
        goto done;
    }
    if (json) {
        (void)printf("{\"status\": ");
        tool_jstr(stdout, ccal_status_str(s));
        if (rc != 1) {
            (void)printf(",\n ");
            print_vec("rvec", rv, 0);
            print_vec("tvec", tv, 1);
            tool_jkey(stdout, ",\n \"rms_px\": ", (double)res.rms_px);
            (void)printf(",\n \"inliers\": ");
            print_ids(&p, in, 1);
            (void)printf(",\n \"outliers\": ");
            print_ids(&p, in, 0);
            (void)printf(",\n \"sigma\": {");
            print_vec("rvec", sr, 0);
            print_vec("tvec", st, 1);
            (void)printf("}");
            tool_jkey(stdout, ",\n \"chi2\": ", (double)res.chi2);
            (void)printf(", \"dof\": %d", res.dof);
            tool_jkey(stdout, ", \"chi2_p\": ", (double)res.chi2_p);
            (void)printf(", \"fit_ok\": %s", rc == 0 ? "true" : "false");
        }
        (void)printf(",\n \"trials\": %d}\n", res.trials);
    } else if (rc != 1) {
        (void)printf("status   %s (%d samples)\n", ccal_status_str(s), res.trials);
        (void)printf("rvec     %.9g %.9g %.9g   (sigma %.3g %.3g %.3g rad)\n", rv[0], rv[1], rv[2], sr[0],
                     sr[1], sr[2]);
        (void)printf("tvec     %.9g %.9g %.9g   (sigma %.3g %.3g %.3g)\n", tv[0], tv[1], tv[2], st[0], st[1],
                     st[2]);
        (void)printf("rms      %.4g px over %d inliers\n", (double)res.rms_px, res.n_inliers);
        (void)printf("chi2     %.4g, dof %d, p %.3g\n", (double)res.chi2, res.dof, (double)res.chi2_p);
        (void)printf("outliers ");
        print_ids(&p, in, 0);
        (void)printf("\n");
    }
    if (rc == 1) {
        (void)fprintf(stderr, "ccal-pose: no pose: %s (%d samples)\n", ccal_status_str(s), res.trials);
    } else if (rc == 3) {
        (void)fprintf(stderr,
                      "ccal-pose: warning: the inliers do not fit sigma %.3g px (chi2 %.4g, dof %d, "
                      "p %.3g < %.2g)\n",
                      sigma, (double)res.chi2, res.dof, (double)res.chi2_p, FIT_LEVEL);
    }
    if (rc != 1 && 2 * res.n_inliers < p.n) {
        (void)fprintf(stderr,
                      "ccal-pose: warning: %d of %d points are outliers: mismatches, or a sigma of %.3g px "
                      "smaller than the pixels' noise\n",
                      p.n - res.n_inliers, p.n, sigma);
    }
    if (tool_close_stdout("ccal-pose") != 0) {
        rc = 2;
    }
done:
    free(in);
    free(scratch);
    pts_free(&p);
    return rc;
}
