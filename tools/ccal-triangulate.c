/* SPDX-License-Identifier: MIT */
/* ccal-triangulate: several cameras from known and unknown points (Kaneko &
 * Ikemoto 2002), then 3-D point tracks with error bars and line fits.
 * Host tool (stdio). The file format is docs/triangulate-file.md. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ccal/ccal.h"
#include "camera_file.h"
#include "args.h"
#include "out.h"
#include "plot.h"
#include "tri_file.h"

typedef tri_input input;

typedef struct rec {
    int track, frame;
    ccal_real X[3], cov[9];
    int views;
    ccal_status status;
} rec;

static input IN;
static ccal_kaneko_ws KWS;
static rec REC[MAXTOBS];
static int NREC;

static int write_svg_(const char *path, const tri_input *in, const ccal_real *covp);

static void usage(FILE *f)
{
    (void)fprintf(f,
        "usage: ccal-triangulate [--json] [--csv FILE] [--svg FILE] [--camera NAME=CAM.yaml]...\n"
        "                        [--out PREFIX [--ros]] INPUT\n"
        "\n"
        "Estimates several 7-parameter cameras (lens centre, three angles, magnification B;\n"
        "Kaneko & Ikemoto 2002) jointly from image observations of points of known and of\n"
        "unknown position, with the covariance of every camera parameter and unknown\n"
        "point; then reconstructs point tracks seen by two or more cameras with their\n"
        "error bars, and fits 3-D lines to tracks on request (eq 13).\n"
        "\n"
        "  INPUT        a 'ccal-triangulate 1' file (docs/triangulate-file.md): board centre,\n"
        "               image noise, cameras (start values or 'dlt'), known points, unknown\n"
        "               points with start values, observations, tracks, line requests\n"
        "  --json       print one JSON object (keys in docs/triangulate-file.md)\n"
        "  --csv FILE   write the 3-D points (unknown points and track points) with their\n"
        "               standard deviations: kind,name,id,x,y,z,sx,sy,sz\n"
        "  --svg FILE   draw the three orthogonal projections (plan x-y, front x-z, side\n"
        "               y-z) with cameras, known, unknown and track points, as Figs. 3-4\n"
        "  --camera NAME=CAM.yaml\n"
        "               camera NAME is that camera file's camera (intrinsics, lens and\n"
        "               pose; docs/camera.md) instead of the file's 7 parameters; its\n"
        "               observations are its pixels, triangulated through its lens. Needs\n"
        "               'calibrate no' (the joint estimate is the paper's lens-free model)\n"
        "  --out PREFIX write every camera as a camera file PREFIX-NAME.yaml (OpenCV YAML\n"
        "               with rvec/tvec; with --ros, ROS camera_info), for --camera,\n"
        "               ccal-project or OpenCV\n"
        "  --help       this text\n"
        "\n"
        "Exit status: 0 ok; 1 the estimation failed (the reason on stderr, nothing on\n"
        "stdout); 2 bad usage or input (file:line named).\n"
        "Example: ccal-triangulate data/kaneko2002/example.tri\n");
}

static int read_input(input *in, const char *path)
{
    FILE *f = fopen(path, "r");
    int rc;
    if (f == NULL) {
        (void)fprintf(stderr, "%s: cannot open: %s\n", path, strerror(errno));
        return -1;
    }
    rc = tri_file_read(in, f, path);
    (void)fclose(f); /* read only */
    return rc;
}

/* DLT start for the cameras marked 'dlt' from their known-point observations. */
static int dlt_starts(input *in, const char *path)
{
    int j, k;
    for (j = 0; j < in->ncam; j++) {
        static ccal_real X[MAXKNOWN * 3], uv[MAXKNOWN * 2];
        ccal_dlt_ws dws;
        ccal_real L[11];
        int n = 0;
        ccal_status s;
        if (!in->cam_dlt[j]) {
            continue;
        }
        for (k = 0; k < in->nobs; k++) {
            if (in->obs[k].cam == j && in->obs[k].point < in->nknown) {
                if (n == MAXKNOWN) { /* cannot happen without duplicates (rejected) */
                    (void)fprintf(stderr, "%s: camera %s: more than %d known-point observations\n", path,
                            in->cam_name[j], MAXKNOWN);
                    return -1;
                }
                memcpy(X + 3 * n, in->Xk + 3 * in->obs[k].point, 3 * sizeof(ccal_real));
                uv[2 * n] = in->obs[k].uv[0];
                uv[2 * n + 1] = in->obs[k].uv[1];
                n++;
            }
        }
        s = n >= 6 ? ccal_dlt_solve(L, NULL, &dws, X, uv, n) : CCAL_E_INVALID;
        if (s == CCAL_OK) {
            s = ccal_dlt_kaneko(&in->cam[j], L);
        }
        if (s != CCAL_OK) {
            (void)fprintf(stderr, "%s: camera %s: DLT start from %d known points: %s\n", path, in->cam_name[j], n,
                    n < 6 ? "needs at least 6" : ccal_status_str(s));
            return -1;
        }
    }
    return 0;
}

/* Jacobian (10,7) of the canonical camera with respect to the Kaneko one,
 * by central differences of the adapter (host tool). */
static void canonical_jac(double J[10][7], const ccal_kaneko_camera *kc, ccal_real c)
{
    int a, q;
    for (a = 0; a < 7; a++) {
        ccal_kaneko_camera p = *kc, m = *kc;
        ccal_real *pp[7] = {&p.O[0], &p.O[1], &p.O[2], &p.theta, &p.phi, &p.alpha, &p.B};
        ccal_real *pm[7] = {&m.O[0], &m.O[1], &m.O[2], &m.theta, &m.phi, &m.alpha, &m.B};
        ccal_camera cp, cm;
        memset(&cp, 0, sizeof cp);
        memset(&cm, 0, sizeof cm);
        double h = (a == 6) ? 1e-3 : 1e-6, xp[10], xm[10];
        *pp[a] += (ccal_real)h;
        *pm[a] -= (ccal_real)h;
        ccal_camera_from_kaneko(&cp, &p, c);
        ccal_camera_from_kaneko(&cm, &m, c);
        xp[0] = (double)cp.cu; xp[1] = (double)cp.cv; xp[2] = (double)cp.f; xp[3] = (double)cp.p;
        xm[0] = (double)cm.cu; xm[1] = (double)cm.cv; xm[2] = (double)cm.f; xm[3] = (double)cm.p;
        for (q = 0; q < 3; q++) {
            xp[4 + q] = (double)cp.r[q]; xp[7 + q] = (double)cp.t[q];
            xm[4 + q] = (double)cm.r[q]; xm[7 + q] = (double)cm.t[q];
        }
        for (q = 0; q < 10; q++) {
            J[q][a] = (xp[q] - xm[q]) / (2 * h);
        }
    }
}

/* The cameras' joint canonical covariance (10n,10n) from Kaneko's joint
 * (7n,7n): block (i,j) = J_i C_ij J_j^T. The off-diagonal blocks matter:
 * cameras estimated together are correlated through the shared points. */
static void canonical_joint_cov(ccal_real *out, const ccal_real *C7, double J[][10][7], int n)
{
    int i, j, q, r, a, b;
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            for (q = 0; q < 10; q++) {
                for (r = 0; r < 10; r++) {
                    double s = 0;
                    for (a = 0; a < 7; a++) {
                        for (b = 0; b < 7; b++) {
                            s += J[i][q][a] * (double)C7[(7 * n) * (7 * i + a) + 7 * j + b] * J[j][r][b];
                        }
                    }
                    out[(10 * n) * (10 * i + q) + 10 * j + r] = (ccal_real)s;
                }
            }
        }
    }
}

static void jnum(double v)
{
    tool_jnum(stdout, v);
}

/* --camera NAME=FILE: camera NAME of the input from FILE; 0, or 2 with a message */
static int file_camera(camfile *files, int *from_file, const input *in, const char *arg)
{
    const char *eq = strchr(arg, '=');
    int j;
    if (eq == NULL || eq == arg || eq[1] == '\0') {
        (void)fprintf(stderr, "ccal-triangulate: --camera %s: expected NAME=CAM.yaml\n", arg);
        return 2;
    }
    for (j = 0; j < in->ncam; j++) {
        if (strlen(in->cam_name[j]) == (size_t)(eq - arg) && strncmp(in->cam_name[j], arg, (size_t)(eq - arg)) == 0) {
            break;
        }
    }
    if (j == in->ncam) {
        (void)fprintf(stderr, "ccal-triangulate: --camera %s: the input has no camera '%.*s'\n", arg,
                      (int)(eq - arg), arg);
        return 2;
    }
    if (from_file[j]) {
        (void)fprintf(stderr, "ccal-triangulate: --camera %s: camera %s given twice\n", arg, in->cam_name[j]);
        return 2;
    }
    if (camfile_read(&files[j], "ccal-triangulate", eq + 1) != 0) {
        return 2;
    }
    if (!files[j].has_pose) {
        (void)fprintf(stderr, "ccal-triangulate: %s: no pose (rvec, tvec): a camera that triangulates needs one\n",
                      eq + 1);
        return 2;
    }
    from_file[j] = 1;
    return 0;
}

static int run(int argc, char **argv)
{
    const char *path = NULL, *csv = NULL, *svg = NULL, *outp = NULL;
    const char *camarg[MAXCAM + 1];
    static camfile files[MAXCAM];
    int from_file[MAXCAM] = {0}, ncamarg = 0, ros = 0, nfile = 0;
    int json = 0, i, j, k, t;
    input *in = &IN;
    ccal_kaneko_problem pb;
    ccal_kaneko_result kr;
    static ccal_real covc[(7 * MAXCAM) * (7 * MAXCAM)], covp[(MAXUNK > 0 ? MAXUNK : 1) * 9];
    static ccal_real canon_cov[MAXCAM * MAXCAM * 100]; /* joint (10 ncam, 10 ncam) */
    static double canon_jac[MAXCAM][10][7];
    ccal_camera cams[MAXCAM];
    ccal_real s2 = 0;
    int have_cov = 0;
    ccal_status st = CCAL_OK;
    memset(cams, 0, sizeof cams);
    struct {
        ccal_real point[3], dir[3], theta, phi, rms;
        ccal_status status;
        int n;
    } lines[MAXTRK];
    memset(lines, 0, sizeof lines); /* every entry is set below; zeroed for the analysers */
    memset(cams, 0, sizeof cams);
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(argv[i], "--json") == 0) {
            json = 1;
        } else if (strcmp(argv[i], "--csv") == 0 && i + 1 < argc) {
            csv = argv[++i];
        } else if (strcmp(argv[i], "--svg") == 0 && i + 1 < argc) {
            svg = argv[++i];
        } else if (strcmp(argv[i], "--camera") == 0 && i + 1 < argc) {
            if (ncamarg == MAXCAM) {
                (void)fprintf(stderr, "ccal-triangulate: more than %d --camera options\n", MAXCAM);
                return 2;
            }
            camarg[ncamarg++] = argv[++i];
        } else if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            outp = argv[++i];
        } else if (strcmp(argv[i], "--ros") == 0) {
            ros = 1;
        } else if (argv[i][0] == '-' || path != NULL) {
            (void)fprintf(stderr, "ccal-triangulate: unexpected argument '%s'\n\n", argv[i]);
            usage(stderr);
            return 2;
        } else {
            path = argv[i];
        }
    }
    if (path == NULL || (ros && outp == NULL)) {
        usage(stderr);
        return 2;
    }
    if (read_input(in, path) != 0 || dlt_starts(in, path) != 0) {
        return 2;
    }
    for (i = 0; i < ncamarg; i++) {
        if (file_camera(files, from_file, in, camarg[i]) != 0) {
            return 2;
        }
        nfile++;
    }
    if (nfile > 0 && in->calibrate) {
        (void)fprintf(stderr, "%s: cameras from camera files need 'calibrate no' (the joint estimate is the "
                              "paper's 7-parameter model, without a lens)\n", path);
        return 2;
    }
    pb.ncam = in->ncam;
    pb.cams = in->cam;
    pb.nknown = in->nknown;
    pb.Xk = in->Xk;
    pb.nunknown = in->nunk;
    pb.Xu = in->Xu;
    pb.nobs = in->nobs;
    pb.obs = in->obs;
    pb.board_centre = (ccal_real)in->board_centre;
    memset(&kr, 0, sizeof kr);
    if (in->calibrate) {
        ccal_refine_cfg cfg;
        ccal_kaneko_count cnt;
        memset(&cfg, 0, sizeof cfg);
        cfg.max_iter = 2000;
        ccal_kaneko_feasible(&cnt, in->nknown, in->nunk, in->ncam);
        if (!cnt.feasible) {
            (void)fprintf(stderr, "%s: %d equations for %d unknowns: add %d known points, or %d cameras, or %d "
                            "unknown points (-1: that alone never suffices)\n",
                    path, cnt.equations, cnt.unknowns, cnt.more_known, cnt.more_cameras, cnt.more_unknown);
            return 1;
        }
        st = ccal_kaneko_estimate(&pb, &kr, &KWS, &cfg);
        if (st != CCAL_OK && st != CCAL_E_NOT_CONVERGED) {
            (void)fprintf(stderr, "%s: joint estimation: %s\n", path, ccal_status_str(st));
            return 1;
        }
        have_cov = ccal_kaneko_covariance(covc, covp, &s2, &pb, &KWS, (ccal_real)in->sigma_px) == CCAL_OK;
    }
    for (j = 0; j < in->ncam; j++) {
        if (from_file[j]) {
            /* its 7 parameters when it is a lens-free, square-pixel camera
             * centred on the board centre; else only its lens centre */
            cams[j] = files[j].cam;
            if (ccal_camera_to_kaneko(&in->cam[j], &cams[j], (ccal_real)in->board_centre) != CCAL_OK) {
                ccal_rigid cw, wc; /* camera <- world, and its inverse: wc.t is the lens centre */
                memcpy(cw.t, cams[j].t, sizeof cw.t);
                if (ccal_rodrigues(cw.R, NULL, cams[j].r) != CCAL_OK || ccal_rigid_invert(&wc, &cw) != CCAL_OK) {
                    (void)fprintf(stderr, "%s: camera %s from its file is not valid\n", path, in->cam_name[j]);
                    return 1;
                }
                memcpy(in->cam[j].O, wc.t, sizeof wc.t);
                in->cam[j].theta = in->cam[j].phi = in->cam[j].alpha = in->cam[j].B = (ccal_real)NAN;
            }
            continue;
        }
        if (ccal_camera_from_kaneko(&cams[j], &in->cam[j], (ccal_real)in->board_centre) != CCAL_OK) {
            (void)fprintf(stderr, "%s: camera %s is not valid\n", path, in->cam_name[j]);
            return 1;
        }
        if (have_cov) {
            canonical_jac(canon_jac[j], &in->cam[j], (ccal_real)in->board_centre);
        }
    }
    if (have_cov) {
        canonical_joint_cov(canon_cov, covc, canon_jac, in->ncam);
    }
    /* tracks: every (track, frame) seen by two or more cameras */
    NREC = 0;
    for (k = 0; k < in->ntobs; k++) {
        ccal_camera vc[MAXCAM];
        ccal_real uv[2 * MAXCAM];
        ccal_tri_result tr;
        int m, nv = 0, dup = 0;
        memset(vc, 0, sizeof vc);
        for (m = 0; m < k; m++) {
            if (in->to[m].track == in->to[k].track && in->to[m].frame == in->to[k].frame) {
                dup = 1;
            }
        }
        if (dup) {
            continue;
        }
        for (m = k; m < in->ntobs && nv < MAXCAM; m++) {
            if (in->to[m].track == in->to[k].track && in->to[m].frame == in->to[k].frame) {
                vc[nv] = cams[in->to[m].cam];
                uv[2 * nv] = (ccal_real)in->to[m].uv[0];
                uv[2 * nv + 1] = (ccal_real)in->to[m].uv[1];
                nv++;
            }
        }
        REC[NREC].track = in->to[k].track;
        REC[NREC].frame = in->to[k].frame;
        REC[NREC].views = nv;
        if (nv < 2) {
            REC[NREC].status = CCAL_E_DEGENERATE;
        } else {
            /* the joint covariance of the viewing cameras, in view order */
            static ccal_real vcov[MAXCAM * MAXCAM * 100];
            int vcam[MAXCAM] = {0}, q = 0, a, b, e;
            for (m = k; m < in->ntobs && q < nv; m++) {
                if (in->to[m].track == in->to[k].track && in->to[m].frame == in->to[k].frame) {
                    vcam[q++] = in->to[m].cam;
                }
            }
            for (a = 0; have_cov && a < nv; a++) {
                for (b = 0; b < nv; b++) {
                    for (e = 0; e < 10; e++) {
                        memcpy(vcov + (10 * nv) * (10 * a + e) + 10 * b,
                               canon_cov + (10 * in->ncam) * (10 * vcam[a] + e) + 10 * vcam[b],
                               10 * sizeof(ccal_real));
                    }
                }
            }
            REC[NREC].status = ccal_triangulate(REC[NREC].X, REC[NREC].cov, &tr, vc, uv, nv,
                                                (ccal_real)(in->sigma_px > 0 ? in->sigma_px : sqrt((double)s2)),
                                                have_cov ? vcov : NULL, CCAL_CAM_NPARAM, 0);
        }
        NREC++;
    }
    for (t = 0; t < in->ntrk; t++) {
        static ccal_real P[MAXTOBS * 3];
        int n = 0;
        for (k = 0; k < NREC; k++) {
            if (REC[k].track == t && REC[k].status == CCAL_OK) {
                memcpy(P + 3 * n, REC[k].X, 3 * sizeof(ccal_real));
                n++;
            }
        }
        lines[t].n = n;
        lines[t].status = in->trk_line[t]
                              ? ccal_line_fit3(lines[t].point, lines[t].dir, &lines[t].theta, &lines[t].phi,
                                               &lines[t].rms, P, n)
                              : CCAL_E_INVALID;
    }
    /* ---- output ---- */
    if (json) {
        printf("{\"format\": \"ccal-triangulate 1\", \"status\": \"%s\", \"calibrated\": %s, \"iterations\": %d, "
               "\"cost\": ",
               ccal_status_str(st), in->calibrate ? "true" : "false", kr.iterations);
        jnum((double)kr.cost);
        printf(", \"rms_px\": ");
        jnum((double)kr.rms_px);
        printf(", \"rcond\": ");
        jnum((double)kr.rcond);
        printf(", \"ill_conditioned\": %s, \"sigma_px\": ", kr.ill_conditioned ? "true" : "false");
        jnum(have_cov ? sqrt((double)s2) : in->sigma_px);
        printf(", \"cameras\": [");
        for (j = 0; j < in->ncam; j++) {
            const ccal_kaneko_camera *c = &in->cam[j];
            int n7 = 7 * in->ncam;
            printf("%s{\"name\": \"%s\", \"O\": [", j ? ", " : "", in->cam_name[j]);
            jnum((double)c->O[0]); printf(", "); jnum((double)c->O[1]); printf(", "); jnum((double)c->O[2]);
            printf("], \"theta\": "); jnum((double)c->theta);
            printf(", \"phi\": "); jnum((double)c->phi);
            printf(", \"alpha\": "); jnum((double)c->alpha);
            printf(", \"B\": "); jnum((double)c->B);
            printf(", \"sigma\": ");
            if (have_cov) {
                const ccal_real *S = covc;
                printf("{\"O\": [");
                for (k = 0; k < 3; k++) {
                    printf("%s", k ? ", " : "");
                    jnum(sqrt((double)S[n7 * (7 * j + k) + 7 * j + k]));
                }
                printf("], \"theta\": "); jnum(sqrt((double)S[n7 * (7 * j + 3) + 7 * j + 3]));
                printf(", \"phi\": "); jnum(sqrt((double)S[n7 * (7 * j + 4) + 7 * j + 4]));
                printf(", \"alpha\": "); jnum(sqrt((double)S[n7 * (7 * j + 5) + 7 * j + 5]));
                printf(", \"B\": "); jnum(sqrt((double)S[n7 * (7 * j + 6) + 7 * j + 6]));
                printf("}");
            } else {
                printf("null");
            }
            printf("}");
        }
        printf("], \"points\": [");
        for (i = 0; i < in->nunk; i++) {
            printf("%s{\"id\": %d, \"xyz\": [", i ? ", " : "", in->unk_id[i]);
            for (k = 0; k < 3; k++) {
                printf("%s", k ? ", " : "");
                jnum((double)in->Xu[3 * i + k]);
            }
            printf("], \"sigma\": ");
            if (have_cov) {
                printf("[");
                for (k = 0; k < 3; k++) {
                    printf("%s", k ? ", " : "");
                    jnum(sqrt((double)covp[9 * i + 4 * k]));
                }
                printf("]");
            } else {
                printf("null");
            }
            printf("}");
        }
        printf("], \"tracks\": [");
        for (t = 0; t < in->ntrk; t++) {
            int first = 1;
            printf("%s{\"name\": \"%s\", \"points\": [", t ? ", " : "", in->trk_name[t]);
            for (k = 0; k < NREC; k++) {
                if (REC[k].track != t) {
                    continue;
                }
                printf("%s{\"frame\": %d, \"views\": %d, \"status\": \"%s\"", first ? "" : ", ", REC[k].frame,
                       REC[k].views, ccal_status_str(REC[k].status));
                first = 0;
                if (REC[k].status == CCAL_OK) {
                    printf(", \"xyz\": [");
                    jnum((double)REC[k].X[0]); printf(", "); jnum((double)REC[k].X[1]); printf(", ");
                    jnum((double)REC[k].X[2]);
                    printf("], \"sigma\": [");
                    jnum(sqrt((double)REC[k].cov[0])); printf(", "); jnum(sqrt((double)REC[k].cov[4]));
                    printf(", "); jnum(sqrt((double)REC[k].cov[8]));
                    printf("]");
                }
                printf("}");
            }
            printf("]");
            if (in->trk_line[t]) {
                printf(", \"line\": {\"status\": \"%s\", \"points\": %d", ccal_status_str(lines[t].status), lines[t].n);
                if (lines[t].status == CCAL_OK) {
                    printf(", \"point\": [");
                    jnum((double)lines[t].point[0]); printf(", "); jnum((double)lines[t].point[1]); printf(", ");
                    jnum((double)lines[t].point[2]);
                    printf("], \"dir\": [");
                    jnum((double)lines[t].dir[0]); printf(", "); jnum((double)lines[t].dir[1]); printf(", ");
                    jnum((double)lines[t].dir[2]);
                    printf("], \"theta\": "); jnum((double)lines[t].theta);
                    printf(", \"phi\": "); jnum((double)lines[t].phi);
                    printf(", \"rms\": "); jnum((double)lines[t].rms);
                }
                printf("}");
            }
            printf("}");
        }
        printf("]}\n");
    } else {
        printf("ccal-triangulate: %s\n", path);
        printf("  %d cameras, %d known points, %d unknown points, %d observations, %d tracks\n\n", in->ncam,
               in->nknown, in->nunk, in->nobs, in->ntrk);
        if (in->calibrate) {
            printf("Joint estimation (eq 8): %s after %d iterations; S = %.6g px^2 (RMS %.4g px)\n",
                   ccal_status_str(st), kr.iterations, (double)kr.cost, (double)kr.rms_px);
            printf("  conditioning: rcond %.3g%s\n", (double)kr.rcond,
                   kr.ill_conditioned ? "  ILL-CONDITIONED: trust the error bars, not the digits" : "");
            if (have_cov) {
                printf("  error bars: 1 sigma from image noise %.4g px per coordinate\n", sqrt((double)s2));
            } else {
                printf("  error bars: not available (%s)\n",
                       in->sigma_px == 0 ? "no residual to estimate the noise from" : "singular system");
            }
        } else {
            printf("Cameras as given (calibrate no)\n");
        }
        printf("\n  camera        Ox          Oy          Oz        theta       phi        alpha          B\n");
        for (j = 0; j < in->ncam; j++) {
            const ccal_kaneko_camera *c = &in->cam[j];
            int n7 = 7 * in->ncam;
            printf("  %-6s %11.5f %11.5f %11.5f %11.5f %11.5f %11.5f %11.3f\n", in->cam_name[j], (double)c->O[0],
                   (double)c->O[1], (double)c->O[2], (double)c->theta, (double)c->phi, (double)c->alpha,
                   (double)c->B);
            if (have_cov) {
                printf("  +-     ");
                for (k = 0; k < 7; k++) {
                    printf(k == 6 ? " %11.3f" : " %11.5f", sqrt((double)covc[n7 * (7 * j + k) + 7 * j + k]));
                }
                printf("\n");
            }
        }
        if (in->nunk > 0) {
            printf("\n  point         x           y           z         sx          sy          sz\n");
            for (i = 0; i < in->nunk; i++) {
                printf("  %-6d %11.5f %11.5f %11.5f", in->unk_id[i], (double)in->Xu[3 * i], (double)in->Xu[3 * i + 1],
                       (double)in->Xu[3 * i + 2]);
                if (have_cov) {
                    printf(" %11.5f %11.5f %11.5f", sqrt((double)covp[9 * i]), sqrt((double)covp[9 * i + 4]),
                           sqrt((double)covp[9 * i + 8]));
                }
                printf("\n");
            }
        }
        for (t = 0; t < in->ntrk; t++) {
            int ok = 0, all = 0;
            double smax = 0;
            for (k = 0; k < NREC; k++) {
                if (REC[k].track == t) {
                    all++;
                    if (REC[k].status == CCAL_OK) {
                        double s = sqrt((double)(REC[k].cov[0] + REC[k].cov[4] + REC[k].cov[8]));
                        ok++;
                        smax = s > smax ? s : smax;
                    }
                }
            }
            printf("\n  track %s: %d of %d frames reconstructed, largest 1-sigma radius %.4g\n", in->trk_name[t], ok,
                   all, smax);
            if (in->trk_line[t]) {
                if (lines[t].status == CCAL_OK) {
                    printf("    line (eq 13): point (%.5f, %.5f, %.5f) direction (%.6f, %.6f, %.6f)\n",
                           (double)lines[t].point[0], (double)lines[t].point[1], (double)lines[t].point[2],
                           (double)lines[t].dir[0], (double)lines[t].dir[1], (double)lines[t].dir[2]);
                    printf("      theta %.6f rad, phi %.6f rad, RMS distance %.4g over %d points\n",
                           (double)lines[t].theta, (double)lines[t].phi, (double)lines[t].rms, lines[t].n);
                } else {
                    printf("    line: %s (%d points)\n", ccal_status_str(lines[t].status), lines[t].n);
                }
            }
        }
    }
    if (csv != NULL) {
        FILE *f = fopen(csv, "w");
        if (f == NULL) {
            perror(csv);
            return 2;
        }
        (void)fprintf(f, "kind,name,id,x,y,z,sx,sy,sz\n");
        for (i = 0; i < in->nunk; i++) {
            (void)fprintf(f, "unknown,,%d,%.9g,%.9g,%.9g,%.6g,%.6g,%.6g\n", in->unk_id[i], (double)in->Xu[3 * i],
                    (double)in->Xu[3 * i + 1], (double)in->Xu[3 * i + 2],
                    have_cov ? sqrt((double)covp[9 * i]) : (double)NAN, have_cov ? sqrt((double)covp[9 * i + 4]) : (double)NAN,
                    have_cov ? sqrt((double)covp[9 * i + 8]) : (double)NAN);
        }
        for (k = 0; k < NREC; k++) {
            if (REC[k].status == CCAL_OK) {
                (void)fprintf(f, "track,%s,%d,%.9g,%.9g,%.9g,%.6g,%.6g,%.6g\n", in->trk_name[REC[k].track], REC[k].frame,
                        (double)REC[k].X[0], (double)REC[k].X[1], (double)REC[k].X[2], sqrt((double)REC[k].cov[0]),
                        sqrt((double)REC[k].cov[4]), sqrt((double)REC[k].cov[8]));
            }
        }
        if (tool_close_written(f, "ccal-triangulate", csv) != 0) {
            return 2;
        }
    }
    if (svg != NULL && write_svg_(svg, in, have_cov ? covp : NULL) != 0) {
        return 2;
    }
    if (outp != NULL) {
        for (j = 0; j < in->ncam; j++) {
            camfile cf;
            char name[512];
            if (snprintf(name, sizeof name, "%s-%s.yaml", outp, in->cam_name[j]) >= (int)sizeof name) {
                (void)fprintf(stderr, "ccal-triangulate: --out %s: the file name is too long\n", outp);
                return 2;
            }
            memset(&cf, 0, sizeof cf);
            cf.cam = cams[j];
            cf.has_pose = 1;
            (void)snprintf(cf.name, sizeof cf.name, "%s", in->cam_name[j]);
            if (camfile_write(&cf, ros ? CAMFILE_ROS : CAMFILE_OPENCV, "ccal-triangulate", name) != 0) {
                return 2;
            }
        }
    }
    return 0;
}

/* The three orthogonal projections, plan (x, y), front (x, z) and side
 * (y, z), each panel at one scale fitted to its data, with axes in the
 * file's unit, a scale bar, point ids, the unknown points' 3-sigma ellipses
 * (the projected covariance, magnified by a stated round factor when they
 * would be too small to see) and a legend. */
static int write_svg_(const char *path, const tri_input *in, const ccal_real *covp)
{
    static const int ax[3][2] = {{0, 1}, {0, 2}, {1, 2}};
    static const char *names[3] = {"plan (x, y)", "front (x, z)", "side (y, z)"};
    static const char *axn = "xyz";
    const char *unit = in->unit[0] != '\0' ? in->unit : "file unit";
    const double PW = 300, GAP = 75, TOP = 40;
    double smax = 0, span = 0, mag = 1;
    char buf[96];
    plot_panel P[3];
    FILE *f = fopen(path, "w");
    int pnl, i, j;
    if (f == NULL) {
        perror(path);
        return 2;
    }
    for (pnl = 0; pnl < 3; pnl++) {
        const int a = ax[pnl][0], b = ax[pnl][1];
        double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
#define GROW_(u, v) do { lo[0] = fmin(lo[0], (u)); hi[0] = fmax(hi[0], (u)); \
                          lo[1] = fmin(lo[1], (v)); hi[1] = fmax(hi[1], (v)); } while (0)
        for (j = 0; j < in->ncam; j++) GROW_((double)in->cam[j].O[a], (double)in->cam[j].O[b]);
        for (i = 0; i < in->nknown; i++) GROW_((double)in->Xk[3 * i + a], (double)in->Xk[3 * i + b]);
        for (i = 0; i < in->nunk; i++) GROW_((double)in->Xu[3 * i + a], (double)in->Xu[3 * i + b]);
        for (i = 0; i < NREC; i++) {
            if (REC[i].status == CCAL_OK) GROW_((double)REC[i].X[a], (double)REC[i].X[b]);
        }
#undef GROW_
        plot_fit(&P[pnl], 75 + (PW + GAP) * pnl, TOP, PW, PW, lo, hi, 1, 0);
        span = fmax(span, P[pnl].x1 - P[pnl].x0);
    }
    /* 3 sigma semi-axes: visible at 2 % of a panel, else magnified */
    for (i = 0; covp != NULL && i < in->nunk; i++) {
        smax = fmax(smax, 3 * sqrt(fmax((double)covp[9 * i], fmax((double)covp[9 * i + 4], (double)covp[9 * i + 8]))));
    }
    while (smax > 0 && smax * mag < 0.02 * span && mag < 1e12) {
        mag *= 10;
    }
    plot_begin(f, 75 + (PW + GAP) * 3, TOP + PW + 125);
    for (pnl = 0; pnl < 3; pnl++) {
        const plot_panel *p = &P[pnl];
        const int a = ax[pnl][0], b = ax[pnl][1];
        char xl[48], yl[48];
        (void)snprintf(xl, sizeof xl, "%c (%s)", axn[a], unit);
        (void)snprintf(yl, sizeof yl, "%c (%s)", axn[b], unit);
        plot_text(f, p->bx, TOP - 12, 13, "start", "title", names[pnl]);
        plot_axes(f, p, xl, yl);
        plot_scale_bar(f, p, unit);
        for (j = 0; j < in->ncam; j++) {
            const double x = plot_px(p, (double)in->cam[j].O[a]), y = plot_py(p, (double)in->cam[j].O[b]);
            (void)fprintf(f, "<rect class='mark' x='%.1f' y='%.1f' width='8' height='8' fill='#333'/>\n", x - 4, y - 4);
            plot_text(f, x + 6, y - 6, 10, "start", "label", in->cam_name[j]);
        }
        for (i = 0; i < in->nknown; i++) {
            const double x = plot_px(p, (double)in->Xk[3 * i + a]), y = plot_py(p, (double)in->Xk[3 * i + b]);
            (void)fprintf(f, "<circle class='mark' cx='%.1f' cy='%.1f' r='3' fill='#1f5fbf'/>\n", x, y);
            (void)snprintf(buf, sizeof buf, "%d", in->known_id[i]);
            plot_text(f, x + 4, y + 11, 8, "start", "label", buf);
        }
        for (i = 0; i < in->nunk; i++) {
            const double x = plot_px(p, (double)in->Xu[3 * i + a]), y = plot_py(p, (double)in->Xu[3 * i + b]);
            if (covp != NULL) {
                /* the 2 x 2 block's principal axes (the canvas y is flipped) */
                const double caa = (double)covp[9 * i + 4 * a], cbb = (double)covp[9 * i + 4 * b];
                const double cab = (double)covp[9 * i + 3 * a + b];
                const double m = 0.5 * (caa + cbb), d = sqrt(0.25 * (caa - cbb) * (caa - cbb) + cab * cab);
                const double ang = 0.5 * atan2(2 * cab, caa - cbb) * 57.29577951308232;
                (void)fprintf(f, "<ellipse class='mark' cx='%.1f' cy='%.1f' rx='%.2f' ry='%.2f' "
                                 "transform='rotate(%.2f %.1f %.1f)' fill='none' stroke='#d22'/>\n",
                              x, y, plot_len(p, 3 * mag * sqrt(fmax(m + d, 0))),
                              plot_len(p, 3 * mag * sqrt(fmax(m - d, 0))), -ang, x, y);
            }
            (void)fprintf(f, "<circle class='mark' cx='%.1f' cy='%.1f' r='2.5' fill='#d22'/>\n", x, y);
            (void)snprintf(buf, sizeof buf, "%d", in->unk_id[i]);
            plot_text(f, x + 4, y - 5, 8, "start", "label", buf);
        }
        for (i = 0; i < NREC; i++) {
            if (REC[i].status == CCAL_OK) {
                (void)fprintf(f, "<circle class='mark' cx='%.1f' cy='%.1f' r='1.5' fill='#2a2'/>\n",
                              plot_px(p, (double)REC[i].X[a]), plot_py(p, (double)REC[i].X[b]));
            }
        }
    }
    {
        plot_key keys[4] = {{"square", "#333", "camera lens centre (name)"},
                            {"circle", "#1f5fbf", "known point (id)"},
                            {"ellipse", "#d22", ""},
                            {"circle", "#2a2", "triangulated track point"}};
        if (mag > 1) {
            (void)snprintf(buf, sizeof buf, "unknown point (id), 3-sigma ellipse magnified %g x", mag);
        } else {
            (void)snprintf(buf, sizeof buf, "unknown point (id), 3-sigma ellipse%s",
                           covp != NULL ? "" : " (no covariance)");
        }
        keys[2].label = buf;
        plot_legend(f, 75, TOP + PW + 60, keys, 4);
    }
    plot_end(f);
    return tool_close_written(f, "ccal-triangulate", path) != 0 ? 2 : 0;
}

static const tool_opt OPTS_[] = {{"--json", 0}, {"--csv", 1}, {"--svg", 1}, {"--camera", 1}, {"--out", 1}, {"--ros", 0}};

int main(int argc, char **argv)
{
    {
        int rc_ = tool_args("ccal-triangulate", &argc, &argv, OPTS_, (int)(sizeof OPTS_ / sizeof OPTS_[0]));
        if (rc_ != 0) {
            return rc_;
        }
    }
    int rc = run(argc, argv);
    /* a report that could not be written is a failure (disk full, closed pipe) */
    if (tool_close_stdout("ccal-triangulate") != 0 && rc == 0) {
        rc = 2;
    }
    return rc;
}
