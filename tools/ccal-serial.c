/* SPDX-License-Identifier: MIT */
/* ccal-serial: wire frames from a tty or a file -> match to the marks
 * predicted by the current camera -> pose refinement; one line per frame.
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
        "  --timeout-ms T   stop when nothing arrives for T ms (default 2000)\n"
        "  --frames N       stop after N good frames\n"
        "  --json           one JSON object per frame instead of text\n"
        "  --help           this text\n"
        "\n"
        "Per frame: seq, time, status, marks matched and ambiguous, iterations,\n"
        "RMS residual (px), rotation vector r and translation t of the estimate.\n"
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
    ccal_real rms;
} frame_out;

/* Labelled records by id, the rest matched to predictions; then refine. */
static frame_out process(scene *sc, const ccal_wire_frame *fr, ccal_real gate, int min_marks, int max_iter)
{
    static ccal_refine_ws ws;
    static ccal_real pred[MAX_MARKS * 2], det[CCAL_WIRE_MAX_OBS * 2], X[MAX_MARKS * 3], uv[MAX_MARKS * 2];
    static int assign[MAX_MARKS], det_of[CCAL_WIRE_MAX_OBS], labelled[MAX_MARKS];
    frame_out o;
    int k, j, nd = 0, n = 0;
    memset(&o, 0, sizeof o);
    for (k = 0; k < sc->n; k++) {
        labelled[k] = -1;
        o.status = ccal_camera_project(&sc->cam, sc->X + 3 * k, pred + 2 * k, NULL, NULL, NULL);
        if (o.status != CCAL_OK) {
            return o;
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
    if (n < min_marks) {
        o.status = CCAL_E_DEGENERATE;
        return o;
    }
    {
        ccal_refine_cfg cfg;
        ccal_refine_result res;
        ccal_camera c = sc->cam;
        memset(&cfg, 0, sizeof cfg);
        cfg.max_iter = max_iter;
        o.status = ccal_refine(&c, &res, &ws, X, uv, NULL, n, CCAL_MASK_POSE, &cfg, NULL);
        o.iterations = res.iterations;
        o.rms = res.rms_px;
        if (o.status == CCAL_OK) {
            sc->cam = c; /* carried over only when converged */
        }
    }
    return o;
}

static int run(int argc, char **argv)
{
    static scene sc;
    static ccal_serial port;
    static ccal_wire_decoder dec;
    const char *scene_path = NULL, *input = NULL, *cam_path = NULL;
    long baud = 115200, gate = 10, min_marks = 6, max_iter = 30, timeout = 2000, max_frames = -1;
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
        o = process(&sc, &fr, (ccal_real)gate, (int)min_marks, (int)max_iter);
        poses += o.status == CCAL_OK;
        if (json) {
            const double v[7] = {(double)o.rms, (double)sc.cam.r[0], (double)sc.cam.r[1], (double)sc.cam.r[2],
                                 (double)sc.cam.t[0], (double)sc.cam.t[1], (double)sc.cam.t[2]};
            static const char *key[7] = {",\"rms_px\":", ",\"r\":[", ",", ",", "],\"t\":[", ",", ","};
            int q;
            printf("{\"seq\":%u,\"time_us\":%lu,\"status\":\"%s\",\"marks\":%d,\"matched\":%d,\"ambiguous\":%d,"
                   "\"iterations\":%d",
                   (unsigned)fr.seq, (unsigned long)fr.time_us, ccal_status_str(o.status), fr.n, o.matched,
                   o.ambiguous, o.iterations);
            for (q = 0; q < 7; q++) {
                (void)fputs(key[q], stdout);
                tool_jnum(stdout, v[q]);
            }
            printf("]}\n");
        } else {
            printf("seq %u t %lu us: %s, %d/%d matched, %d ambiguous, %d it, rms %.3f px, r %.6f %.6f %.6f, "
                   "t %.6f %.6f %.6f\n",
                   (unsigned)fr.seq, (unsigned long)fr.time_us, ccal_status_str(o.status), o.matched, fr.n,
                   o.ambiguous, o.iterations, (double)o.rms, (double)sc.cam.r[0], (double)sc.cam.r[1],
                   (double)sc.cam.r[2], (double)sc.cam.t[0], (double)sc.cam.t[1], (double)sc.cam.t[2]);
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

static const tool_opt OPTS_[] = {{"--json", 0}, {"--scene", 1}, {"--camera", 1}, {"--baud", 1}, {"--gate", 1}, {"--min-marks", 1}, {"--max-iter", 1}, {"--timeout-ms", 1}, {"--frames", 1}};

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
