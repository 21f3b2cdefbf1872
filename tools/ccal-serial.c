/* SPDX-License-Identifier: MIT */
/* ccal-serial: wire frames from a tty or a file -> match to the marks
 * predicted by the current camera -> pose refinement, with a RANSAC restart
 * from the marks when the prediction is doubtful; one line per frame.
 * Host tool (stdio; POSIX host assumed). */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "ccal/ccal.h"
#include "ccal_serial.h"
#include "out.h"
#include "camera_file.h"
#include "scene_file.h"


static void usage(FILE *f)
{
    (void)fprintf(f,
        "usage: ccal-serial --scene FILE [options] INPUT\n"
        "\n"
        "Reads wire frames (docs/wire.md) from INPUT, a serial device (set to raw\n"
        "8N1) or a file of captured bytes. For each good frame the unlabelled\n"
        "centroids are matched to the projections of the scene's marks through the\n"
        "current camera (nearest first, ambiguous pairs dropped), and the pose is\n"
        "refined from the matched marks (intrinsics fixed); the estimate carries over\n"
        "to the next frame, so the camera may move a little between frames.\n"
        "Records with an id (not 0xFFFF) are used as labelled: id = mark number.\n"
        "\n"
        "  --scene FILE     marks and the starting camera, lines of\n"
        "                     camera CU CV F P R0 R1 R2 T0 T1 T2   (x_cam = R(r) X + t)\n"
        "                     mark ID X Y Z\n"
        "                   ('#' starts a comment; at most %d marks, ids 0..65534)\n"
        "  --camera FILE    the calibrated camera (OpenCV or ROS YAML camera file,\n"
        "                   lens included): its intrinsics and lens replace the\n"
        "                   scene's; its pose, if it has one, is the starting pose\n"
        "  --baud B         baud rate for a tty (default 115200)\n"
        "  --gate PX        match gate in pixels (default 10)\n"
        "  --min-marks N    fewest matched marks to refine (default 6, at least 3)\n"
        "  --max-iter N     refinement iteration cap per frame (default 30)\n"
        "  --sigma-px S     noise of each pixel coordinate (default 0.5): the fit test\n"
        "                   and the outlier bound (3.72 sigma) use it\n"
        "  --timeout-ms T   stop when nothing arrives for T ms (default 2000)\n"
        "  --frames N       stop after N good frames\n"
        "  --json           one JSON object per frame instead of text\n"
        "  --help           this text\n"
        "\n"
        "Per frame: seq, time, status, marks matched and ambiguous, iterations,\n"
        "RMS residual (px), rotation vector r and translation t of the estimate,\n"
        "their 1-sigma, the fit's chi2, dof and p, the marks flagged as outliers,\n"
        "and whether the pose was restarted from the marks alone. When the\n"
        "refinement from the prediction fails, or its residuals fail the chi-square\n"
        "test (p < 0.01: a mismatch, or the camera moved further than the gate), the\n"
        "frame's marks (labelled and matched, 4 or more) go through RANSAC\n"
        "(three-point solutions, docs/pose.md), which needs no prediction and flags\n"
        "the wrong ones; a converged refinement that fails the test and cannot be\n"
        "restarted is reported as 'not converged' and not carried over.\n"
        "At the end the decoder's counters go to stderr.\n"
        "Exit status: 0 at least one pose and input ended or timed out, 1 no pose or\n"
        "a read error, 2 bad usage or scene.\n",
        MAX_MARKS);
}

static int read_scene(scene *sc, const char *path)
{
    FILE *f = fopen(path, "r");
    int ok;
    if (f == NULL) {
        (void)fprintf(stderr, "ccal-serial: %s: %s\n", path, strerror(errno));
        return 0;
    }
    ok = scene_file_read(sc, f, path);
    (void)fclose(f); /* read only */
    return ok;
}

typedef struct frame_out {
    ccal_status status;
    int matched, ambiguous, iterations;
    int restart;   /* the pose came from RANSAC over the marks, not the prediction */
    int outliers;  /* marks flagged (normalised residual beyond the bound) */
    int dof;
    ccal_real rms, chi2, chi2_p;
    ccal_real sigma[6]; /* 1-sigma of r and t */
} frame_out;

/* the fit test's level: below it the prediction is doubtful */
#define FIT_LEVEL 0.01

/* Labelled records by id, the rest matched to predictions; then refine. A
 * refinement that fails, or whose residuals fail the chi-square test at
 * sigma, or too few matches with 4 or more marks: the correspondences go
 * through RANSAC (ccal_pose_ransac), which starts from nothing and flags the
 * wrong ones. The pose carries its covariance and chi-square. */
static frame_out process(scene *sc, const ccal_wire_frame *fr, ccal_real gate, int min_marks, int max_iter,
                         ccal_real sigma)
{
    static ccal_refine_ws ws;
    static ccal_pnp_ws pws;
    static ccal_real pred[MAX_MARKS * 2], det[CCAL_WIRE_MAX_OBS * 2], X[MAX_MARKS * 3], uv[MAX_MARKS * 2];
    static ccal_real resid[MAX_MARKS * 2], scratch[MAX_MARKS * 5], cov[CCAL_REFINE_NPARAM * CCAL_REFINE_NPARAM];
    static int assign[MAX_MARKS], det_of[CCAL_WIRE_MAX_OBS], labelled[MAX_MARKS];
    static unsigned char flag[MAX_MARKS];
    frame_out o;
    ccal_camera c = sc->cam;
    const ccal_real *Xf = X, *uvf = uv;
    int k, j, nd = 0, n = 0, nfit, ok = 0;
    memset(&o, 0, sizeof o);
    for (k = 0; k < sc->n; k++) {
        labelled[k] = -1;
        o.status = ccal_camera_project(&sc->cam, sc->X + 3 * k, pred + 2 * k, NULL, NULL, NULL);
        if (o.status != CCAL_OK) {
            pred[2 * k] = pred[2 * k + 1] = (ccal_real)1e30; /* behind the prediction: matches nothing */
        }
    }
    for (j = 0; j < fr->n; j++) {
        ccal_real u = ccal_wire_to_px(fr->obs[j].u), v = ccal_wire_to_px(fr->obs[j].v);
        if (fr->obs[j].id != CCAL_WIRE_UNLABELLED) {
            for (k = 0; k < sc->n; k++) {
                if (sc->id[k] == fr->obs[j].id) {
                    labelled[k] = j;
                }
            }
            continue;
        }
        det[2 * nd] = u;
        det[2 * nd + 1] = v;
        det_of[nd++] = j;
    }
    o.status = ccal_match(assign, &o.matched, &o.ambiguous, pred, sc->n, det, nd, gate);
    if (o.status != CCAL_OK) {
        return o;
    }
    for (k = 0; k < sc->n; k++) {
        int j2 = labelled[k] >= 0 ? labelled[k] : (assign[k] >= 0 ? det_of[assign[k]] : -1);
        if (j2 < 0) {
            continue;
        }
        if (labelled[k] >= 0 && assign[k] < 0) {
            o.matched++;
        }
        memcpy(X + 3 * n, sc->X + 3 * k, 3 * sizeof X[0]);
        uv[2 * n] = ccal_wire_to_px(fr->obs[j2].u);
        uv[2 * n + 1] = ccal_wire_to_px(fr->obs[j2].v);
        n++;
    }
    nfit = n;
    if (n >= min_marks) {
        ccal_refine_cfg cfg;
        ccal_refine_result res;
        memset(&cfg, 0, sizeof cfg);
        cfg.max_iter = max_iter;
        cfg.sigma_px = sigma;
        o.status = ccal_refine(&c, &res, &ws, X, uv, NULL, n, CCAL_MASK_POSE, &cfg, resid);
        o.iterations = res.iterations;
        o.rms = res.rms_px;
        o.chi2 = res.chi2;
        o.chi2_p = res.chi2_p;
        o.dof = res.dof;
        ok = o.status == CCAL_OK && (double)res.chi2_p >= FIT_LEVEL &&
             ccal_outlier_flags(flag, &o.outliers, resid, NULL, n, sigma, (ccal_real)1e-3) == CCAL_OK;
    } else {
        o.status = CCAL_E_DEGENERATE;
    }
    if (!ok && n >= 4) {
        /* the prediction is doubtful: start from the marks alone */
        ccal_ransac_cfg rc;
        ccal_ransac_result rr;
        ccal_camera e = sc->cam;
        memset(&rc, 0, sizeof rc);
        rc.sigma_px = sigma;
        rc.refine_iter = max_iter;
        rc.seed = fr->seq;
        if (ccal_pose_ransac(&e, &rr, &pws, X, uv, n, &rc, flag, scratch) == CCAL_OK &&
            rr.n_inliers >= (min_marks < 4 ? 4 : min_marks)) {
            c = e;
            o.status = CCAL_OK;
            o.restart = 1;
            o.iterations = rr.refine.iterations;
            o.rms = rr.rms_px;
            o.chi2 = rr.chi2;
            o.chi2_p = rr.chi2_p;
            o.dof = rr.dof;
            o.outliers = n - rr.n_inliers;
            Xf = scratch; /* the inliers, for the covariance */
            uvf = scratch + 3 * n;
            nfit = rr.n_inliers;
            ok = 1;
        }
    }
    if (!ok) {
        if (o.status == CCAL_OK) {
            o.status = CCAL_E_NOT_CONVERGED; /* converged, but the fit failed its test */
        }
        return o;
    }
    if (ccal_refine_covariance(cov, NULL, &ws, &c, Xf, uvf, NULL, nfit, CCAL_MASK_POSE, CCAL_COV_GIVEN) == CCAL_OK) {
        for (k = 0; k < 6; k++) {
            o.sigma[k] = (ccal_real)((double)sigma * sqrt((double)cov[CCAL_REFINE_NPARAM * (4 + k) + 4 + k]));
        }
    }
    sc->cam = c; /* carried over only when accepted */
    return o;
}

static int run(int argc, char **argv)
{
    static scene sc;
    static ccal_serial port;
    static ccal_wire_decoder dec;
    const char *scene_path = NULL, *input = NULL, *cam_path = NULL;
    long baud = 115200, gate = 10, min_marks = 6, max_iter = 30, timeout = 2000, max_frames = -1;
    double sigma = 0.5;
    int json = 0, i, poses = 0, frames = 0, rc;
    ccal_status s;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *n = i + 1 < argc ? argv[i + 1] : NULL;
        if (a == NULL) {
            break; /* argv[argc] is NULL; never before it */
        }
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--json") == 0) {
            json = 1;
        } else if (n != NULL && strcmp(a, "--scene") == 0) {
            scene_path = argv[++i];
        } else if (n != NULL && strcmp(a, "--camera") == 0) {
            cam_path = argv[++i];
        } else if (n != NULL && strcmp(a, "--baud") == 0 && tool_parse_long(n, 1, 4000000, &baud)) {
            if (!ccal_serial_baud_ok(baud)) {
                (void)fprintf(stderr, "ccal-serial: --baud %ld: not a rate the serial driver supports (e.g. 9600, "
                                      "115200, 921600)\n", baud);
                return 2;
            }
            i++;
            /* NOLINTNEXTLINE(bugprone-branch-clone): one branch per option, each only consumes its value */
        } else if (n != NULL && strcmp(a, "--gate") == 0 && tool_parse_long(n, 1, 10000, &gate)) {
            i++;
        } else if (n != NULL && strcmp(a, "--min-marks") == 0 && tool_parse_long(n, 3, MAX_MARKS, &min_marks)) {
            i++;
        } else if (n != NULL && strcmp(a, "--max-iter") == 0 && tool_parse_long(n, 1, 10000, &max_iter)) {
            i++;
        } else if (n != NULL && strcmp(a, "--sigma-px") == 0) {
            if (!tool_parse_double(n, 0, 1e4, &sigma)) {
                (void)fprintf(stderr, "ccal-serial: --sigma-px: '%s' is not a number in (0, 10000)\n", n);
                return 2;
            }
            i++;
        } else if (n != NULL && strcmp(a, "--timeout-ms") == 0 && tool_parse_long(n, 0, 86400000, &timeout)) {
            i++;
        } else if (n != NULL && strcmp(a, "--frames") == 0 && tool_parse_long(n, 1, 1000000000, &max_frames)) {
            i++;
        } else if (a[0] == '-' && a[1] != '\0') {
            (void)fprintf(stderr, "ccal-serial: bad option or value: %s\n", a);
            usage(stderr);
            return 2;
        } else if (input == NULL) {
            input = a;
        } else {
            (void)fprintf(stderr, "ccal-serial: one INPUT only\n");
            return 2;
        }
    }
    if (scene_path == NULL || input == NULL) {
        usage(stderr);
        return 2;
    }
    if (!read_scene(&sc, scene_path)) {
        return 2;
    }
    if (cam_path != NULL) {
        camfile cf;
        ccal_camera c = sc.cam;
        if (camfile_read(&cf, "ccal-serial", cam_path) != 0) {
            return 2;
        }
        if (cf.has_pose) {
            c = cf.cam; /* intrinsics, lens and pose */
        } else {
            memcpy(c.r, sc.cam.r, sizeof c.r); /* the scene's starting pose */
            memcpy(c.t, sc.cam.t, sizeof c.t);
            c.cu = cf.cam.cu;
            c.cv = cf.cam.cv;
            c.f = cf.cam.f;
            c.p = cf.cam.p;
            c.lens = cf.cam.lens;
            c.width = cf.cam.width;
            c.height = cf.cam.height;
        }
        sc.cam = c;
    }
    s = ccal_serial_open(&port, input, baud);
    if (s != CCAL_OK) {
        (void)fprintf(stderr, "ccal-serial: %s: %s (%s)\n", input, ccal_status_str(s), strerror(port.err));
        return 2;
    }
    ccal_wire_decoder_init(&dec);
    rc = 0;
    for (;;) {
        ccal_wire_frame fr;
        frame_out o;
        if (max_frames > 0 && frames >= max_frames) {
            break;
        }
        s = ccal_serial_next_frame(&port, &dec, &fr, (int)timeout);
        if (s == CCAL_E_TIMEOUT || (s == CCAL_E_IO && port.eof)) {
            break;
        }
        if (s != CCAL_OK) {
            (void)fprintf(stderr, "ccal-serial: %s: %s (%s)\n", input, ccal_status_str(s), strerror(port.err));
            rc = 1;
            break;
        }
        frames++;
        o = process(&sc, &fr, (ccal_real)gate, (int)min_marks, (int)max_iter, (ccal_real)sigma);
        poses += o.status == CCAL_OK;
        if (json) {
            const double v[13] = {(double)o.rms, (double)sc.cam.r[0], (double)sc.cam.r[1], (double)sc.cam.r[2],
                                  (double)sc.cam.t[0], (double)sc.cam.t[1], (double)sc.cam.t[2],
                                  (double)o.sigma[0], (double)o.sigma[1], (double)o.sigma[2],
                                  (double)o.sigma[3], (double)o.sigma[4], (double)o.sigma[5]};
            static const char *key[13] = {",\"rms_px\":", ",\"r\":[", ",", ",", "],\"t\":[", ",", ",",
                                          "],\"sigma_r\":[", ",", ",", "],\"sigma_t\":[", ",", ","};
            int q;
            printf("{\"seq\":%u,\"time_us\":%lu,\"status\":\"%s\",\"marks\":%d,\"matched\":%d,\"ambiguous\":%d,"
                   "\"iterations\":%d,\"restart\":%s,\"outliers\":%d,\"dof\":%d",
                   (unsigned)fr.seq, (unsigned long)fr.time_us, ccal_status_str(o.status), fr.n, o.matched,
                   o.ambiguous, o.iterations, o.restart ? "true" : "false", o.outliers, o.dof);
            tool_jkey(stdout, ",\"chi2\":", (double)o.chi2);
            tool_jkey(stdout, ",\"chi2_p\":", (double)o.chi2_p);
            for (q = 0; q < 13; q++) {
                (void)fputs(key[q], stdout);
                tool_jnum(stdout, v[q]);
            }
            printf("]}\n");
        } else {
            printf("seq %u t %lu us: %s%s, %d/%d matched, %d ambiguous, %d outliers, %d it, rms %.3f px, "
                   "chi2 %.3g/%d p %.3g, r %.6f %.6f %.6f, t %.6f %.6f %.6f\n",
                   (unsigned)fr.seq, (unsigned long)fr.time_us, ccal_status_str(o.status),
                   o.restart ? " (restarted)" : "", o.matched, fr.n, o.ambiguous, o.outliers, o.iterations,
                   (double)o.rms, (double)o.chi2, o.dof, (double)o.chi2_p, (double)sc.cam.r[0],
                   (double)sc.cam.r[1], (double)sc.cam.r[2], (double)sc.cam.t[0], (double)sc.cam.t[1],
                   (double)sc.cam.t[2]);
        }
        if (fflush(stdout) != 0) {
            rc = 2; /* stdout is gone: stop (reported at the close) */
            break;
        }
    }
    (void)fprintf(stderr, "ccal-serial: %d frames, %d poses; decoder: %lu bytes, %lu good, %lu CRC errors, %lu bad, "
                    "%lu oversize, %lu lost\n",
            frames, poses, (unsigned long)dec.count.bytes, (unsigned long)dec.count.frames,
            (unsigned long)dec.count.crc_errors, (unsigned long)dec.count.bad_frames,
            (unsigned long)dec.count.oversize, (unsigned long)dec.count.lost);
    ccal_serial_close(&port);
    return rc != 0 ? rc : (poses > 0 ? 0 : 1);
}

static const tool_opt OPTS_[] = {{"--json", 0}, {"--scene", 1}, {"--camera", 1}, {"--baud", 1}, {"--gate", 1}, {"--min-marks", 1}, {"--max-iter", 1}, {"--timeout-ms", 1}, {"--frames", 1}, {"--sigma-px", 1}};

int main(int argc, char **argv)
{
    {
        int rc_ = tool_args("ccal-serial", &argc, &argv, OPTS_, (int)(sizeof OPTS_ / sizeof OPTS_[0]));
        if (rc_ != 0) {
            return rc_;
        }
    }
    int rc = run(argc, argv);
    /* a report that could not be written is a failure (disk full, closed pipe) */
    if (tool_close_stdout("ccal-serial") != 0 && rc == 0) {
        rc = 2;
    }
    return rc;
}
