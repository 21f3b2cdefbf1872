/* SPDX-License-Identifier: MIT */
/* ccal-capture: grey frames (PGM or raw 8-bit files) -> marker detection ->
 * wire frames (docs/wire.md) on stdout, a file or a serial port. Host tool
 * (stdio, the heap for the frame buffer; POSIX host assumed). */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "args.h"
#include "ccal/ccal.h"
#include "ccal_serial.h"
#include "ccal_v4l2.h"
#include "out.h"
#include "plot.h"
#include "frame_plot.h"
#include "image_file.h"
#include "pgm.h"
#include <linux/videodev2.h>

static void usage(FILE *f)
{
    (void)fprintf(f,
        "usage: ccal-capture [options] FRAME...\n"
        "       ccal-capture [options] --device /dev/videoN [--count N] [--size WxH] [--yuyv|--mjpeg]\n"
        "\n"
        "Detects bright (or dark) round marks in each 8-bit grey frame and sends\n"
        "their centroids as one wire frame per image (unlabelled records, quality =\n"
        "255 x roundness; format in docs/wire.md), in the order of the files.\n"
        "\n"
        "  FRAME              a binary PGM (P5, maxval <= 255), or a headerless 8-bit\n"
        "                     file with --raw\n"
        "  --raw WxH          frames are raw W x H bytes, row after row\n"
        "  --device DEV       capture from a V4L2 device instead (mmap streaming)\n"
        "  --count N          frames to capture from DEV (default 1)\n"
        "  --size WxH         requested capture size (default 640x480; the driver may\n"
        "                     pick another)\n"
        "  --yuyv             capture YUYV (luma is used) instead of GREY\n"
        "  --mjpeg            capture Motion-JPEG (decoded to grey by libjpeg; most USB\n"
        "                     webcams above 640x480)\n"
        "  --save PATTERN     also write each frame as grey, PATTERN with one %%d for\n"
        "                     its index from 0 (e.g. frame%%03d.png): PNG when it ends in\n"
        "                     .png, else PGM\n"
        "  -o, --output PATH  '-' (stdout, the default), a file, or a serial device\n"
        "  --baud B           raw 8N1 at B baud when the output is a tty (default 115200)\n"
        "  --threshold T      fixed threshold 1..255 (default: automatic, Otsu)\n"
        "  --dark             marks darker than the background\n"
        "  --min-area A       smallest blob (pixels, default 9)\n"
        "  --max-area A       largest blob (pixels, default no limit)\n"
        "  --min-roundness R  minor/major axis ratio 0..1 (default 0.5)\n"
        "  --keep-border      keep blobs touching the frame edge (dropped by default)\n"
        "  --period-us U      timestamp step between frames (default 33333)\n"
        "  --svg FILE         draw the last frame and its detections\n"
        "  --help             this text\n"
        "\n"
        "A summary line per frame goes to stderr. More than %d marks in a frame:\n"
        "the first %d are sent and a warning is printed.\n"
        "Exit status: 0 ok, 1 detection or output failed, 2 bad usage or an unreadable\n"
        "frame (the other frames are still sent).\n",
        CCAL_WIRE_MAX_OBS, CCAL_WIRE_MAX_OBS);
}

/* a --save pattern: exactly one conversion, %d with optional 0 flag and
 * width (so that snprintf takes the frame index and nothing else) */
static int save_pattern_ok(const char *p)
{
    int convs = 0;
    for (; *p != '\0'; p++) {
        if (*p != '%') {
            continue;
        }
        if (p[1] == '%') {
            p++;
            continue;
        }
        p++;
        while (*p >= '0' && *p <= '9') {
            p++;
        }
        if (*p != 'd') {
            return 0;
        }
        convs++;
    }
    return convs == 1;
}

static int read_frame(image *im, const char *path, int raw_w, int raw_h)
{
    FILE *f = fopen(path, "rb");
    int ok;
    if (f == NULL) {
        (void)fprintf(stderr, "ccal-capture: %s: %s\n", path, strerror(errno));
        return 0;
    }
    ok = pgm_read(im, f, path, raw_w, raw_h);
    (void)fclose(f); /* read only */
    return ok;
}

/* The last frame (an embedded PNG, or a note when libpng is not built in)
 * with pixel axes (u right, v down, the top-left pixel's centre at 0),
 * each detection's box, centroid and index, a scale bar and a legend. */
static int write_svg(const char *path, const image *im, const ccal_blob *b, int nb)
{
    const double bx = 75, by = 40;
    double bw, bh;
    plot_panel p;
    char buf[64];
    FILE *f = fopen(path, "w");
    int k;
    if (f == NULL) {
        (void)fprintf(stderr, "ccal-capture: %s: %s\n", path, strerror(errno));
        return -1;
    }
    frame_panel_size(im->w, im->h, &bw, &bh);
    plot_begin(f, bx + bw + 30 > 420 ? bx + bw + 30 : 420, by + bh + 110);
    (void)snprintf(buf, sizeof buf, "last frame, %d x %d px: %d detection%s", im->w, im->h, nb, nb == 1 ? "" : "s");
    plot_text(f, bx, by - 12, 13, "start", "title", buf);
    if (frame_panel(f, &p, im->px, im->w, im->h, bx, by) != 0) {
        (void)fclose(f);
        return -1;
    }
    for (k = 0; k < nb; k++) {
        const double x0 = plot_px(&p, b[k].x0 - 0.5), y0 = plot_py(&p, b[k].y0 - 0.5);
        (void)fprintf(f, "<rect class='mark' x='%.1f' y='%.1f' width='%.1f' height='%.1f' fill='none' "
                         "stroke='#0c0' stroke-width='1'/>\n",
                      x0, y0, plot_px(&p, b[k].x1 + 0.5) - x0, plot_py(&p, b[k].y1 + 0.5) - y0);
        (void)fprintf(f, "<circle class='mark' cx='%.2f' cy='%.2f' r='2' fill='#e00'/>\n",
                      plot_px(&p, (double)b[k].cx), plot_py(&p, (double)b[k].cy));
        (void)snprintf(buf, sizeof buf, "%d", k);
        plot_text(f, plot_px(&p, b[k].x1 + 0.5) + 2, y0 + 8, 9, "start", "label light", buf);
    }
    plot_scale_bar(f, &p, "px");
    {
        const plot_key keys[2] = {{"square", "#0c0", "detection's bounding box (index)"},
                                  {"circle", "#e00", "centroid (sub-pixel)"}};
        plot_legend(f, bx, by + p.bh + 55, keys, 2);
    }
    plot_end(f);
    return tool_close_written(f, "ccal-capture", path);
}

static int run(int argc, char **argv)
{
    static ccal_detect_ws ws;
    static ccal_blob blobs[CCAL_DETECT_MAX_BLOBS];
    ccal_detect_cfg cfg;
    const char *out_path = "-", *svg = NULL;
    long baud = 115200, period = 33333, v;
    int raw_w = 0, raw_h = 0, i, nfiles = 0, failed = 0, last_nb = 0;
    ccal_serial port;
    FILE *out = NULL;
    image im = {0, 0, NULL};
    uint16_t seq = 0;
    const char *device = NULL;
    long count = 1;
    int cap_w = 640, cap_h = 480, yuyv = 0, mjpeg = 0, nframes;
    const char *save = NULL;
    ccal_v4l2 cam;
    memset(&cfg, 0, sizeof cfg);
    cfg.min_area = 9;
    cfg.min_roundness = (ccal_real)0.5;
    cfg.reject_border = 1;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *n = i + 1 < argc ? argv[i + 1] : NULL;
        if (a == NULL) {
            break; /* argv[argc] is NULL; never before it */
        }
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--dark") == 0) {
            cfg.dark = 1;
        } else if (strcmp(a, "--yuyv") == 0) {
            yuyv = 1;
        } else if (strcmp(a, "--mjpeg") == 0) {
            mjpeg = 1;
        } else if (n != NULL && strcmp(a, "--save") == 0) {
            if (!save_pattern_ok(n)) {
                (void)fprintf(stderr, "ccal-capture: --save '%s': wants one %%d (e.g. frame%%03d.png)\n", n);
                return 2;
            }
            save = argv[++i];
        } else if (n != NULL && strcmp(a, "--device") == 0) {
            device = argv[++i];
            /* NOLINTNEXTLINE(bugprone-branch-clone): one branch per option, each only consumes its value */
        } else if (n != NULL && strcmp(a, "--count") == 0 && tool_parse_long(n, 1, 1000000000, &count)) {
            i++;
        } else if (n != NULL && strcmp(a, "--size") == 0) {
            if (sscanf(n, "%dx%d", &cap_w, &cap_h) != 2 || cap_w < 1 || cap_h < 1 || cap_w > 16384 ||
                cap_h > 16384) {
                (void)fprintf(stderr, "ccal-capture: --size wants WxH\n");
                return 2;
            }
            i++;
        } else if (strcmp(a, "--keep-border") == 0) {
            cfg.reject_border = 0;
        } else if (n != NULL && (strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0)) {
            out_path = argv[++i];
        } else if (n != NULL && strcmp(a, "--svg") == 0) {
            svg = argv[++i];
        } else if (n != NULL && strcmp(a, "--raw") == 0) {
            if (sscanf(n, "%dx%d", &raw_w, &raw_h) != 2 || raw_w < 1 || raw_h < 1 || raw_w > 65535 ||
                raw_h > 65535) {
                (void)fprintf(stderr, "ccal-capture: --raw wants WxH\n");
                return 2;
            }
            i++;
        } else if (n != NULL && strcmp(a, "--baud") == 0 && tool_parse_long(n, 1, 4000000, &baud)) {
            if (!ccal_serial_baud_ok(baud)) {
                (void)fprintf(stderr, "ccal-capture: --baud %ld: not a rate the serial driver supports (e.g. 9600, "
                                      "115200, 921600)\n", baud);
                return 2;
            }
            i++;
        } else if (n != NULL && strcmp(a, "--period-us") == 0 && tool_parse_long(n, 0, 100000000, &period)) {
            i++;
        } else if (n != NULL && strcmp(a, "--threshold") == 0 && tool_parse_long(n, 1, 255, &v)) {
            cfg.threshold = (int)v;
            i++;
        } else if (n != NULL && strcmp(a, "--min-area") == 0 && tool_parse_long(n, 1, 100000000, &v)) {
            cfg.min_area = (uint32_t)v;
            i++;
        } else if (n != NULL && strcmp(a, "--max-area") == 0 && tool_parse_long(n, 1, 100000000, &v)) {
            cfg.max_area = (uint32_t)v;
            i++;
        } else if (n != NULL && strcmp(a, "--min-roundness") == 0) {
            char *e;
            double r = strtod(n, &e);
            if (e == n || *e != '\0' || !(r >= 0 && r <= 1)) {
                (void)fprintf(stderr, "ccal-capture: --min-roundness wants 0..1\n");
                return 2;
            }
            cfg.min_roundness = (ccal_real)r;
            i++;
        } else if (a[0] == '-' && a[1] != '\0') {
            (void)fprintf(stderr, "ccal-capture: bad option or value: %s\n", a);
            usage(stderr);
            return 2;
        } else {
            argv[nfiles++] = argv[i]; /* the frames, compacted to the front of argv */
        }
    }
    if ((nfiles == 0) == (device == NULL) || (yuyv && mjpeg)) {
        usage(stderr);
        return 2;
    }
    if (mjpeg && !ccal_v4l2_has_mjpeg()) {
        (void)fprintf(stderr, "ccal-capture: --mjpeg: the v4l2 port was built without libjpeg\n");
        return 2;
    }
    memset(&cam, 0, sizeof cam);
    cam.fd = -1;
    nframes = nfiles;
    if (device != NULL) {
        ccal_status s = ccal_v4l2_open(&cam, NULL, device, (uint32_t)cap_w, (uint32_t)cap_h,
                                       yuyv ? V4L2_PIX_FMT_YUYV : mjpeg ? V4L2_PIX_FMT_MJPEG : V4L2_PIX_FMT_GREY, 4);
        if (s != CCAL_OK) {
            (void)fprintf(stderr, "ccal-capture: %s: %s: %s failed (%s)\n", device, ccal_status_str(s),
                    cam.failed != NULL ? cam.failed : "argument check", strerror(cam.err));
            return 2;
        }
        im.w = (int)cam.width;
        im.h = (int)cam.height;
        im.px = malloc((size_t)im.w * (size_t)im.h);
        if (im.px == NULL) {
            ccal_v4l2_close(&cam);
            return 2;
        }
        nframes = (int)count;
        (void)fprintf(stderr, "ccal-capture: %s: %ux%u %s, %d buffers\n", device, (unsigned)cam.width,
                (unsigned)cam.height, yuyv ? "YUYV" : mjpeg ? "MJPEG" : "GREY", cam.nbufs);
    }
    port.fd = -1;
    if (strcmp(out_path, "-") == 0) {
        out = stdout;
    } else {
        struct stat sb;
        if (tool_check_dev_path("ccal-capture", out_path) != 0) {
            failed = 2;
            goto done; /* e.g. /dev/ttyUSB0 not plugged in: never create a file there */
        }
        if (stat(out_path, &sb) == 0 && S_ISCHR(sb.st_mode)) { /* a device: raw mode if a tty */
            ccal_status s = ccal_serial_open(&port, out_path, baud);
            if (s != CCAL_OK) {
                (void)fprintf(stderr, "ccal-capture: %s: %s (%s)\n", out_path, ccal_status_str(s), strerror(port.err));
                failed = 2;
                goto done;
            }
        } else if ((out = fopen(out_path, "wb")) == NULL) {
            (void)fprintf(stderr, "ccal-capture: %s: %s\n", out_path, strerror(errno));
            failed = 2;
            goto done;
        }
    }
    for (i = 0; i < nframes; i++) {
        const char *name = device != NULL ? device : argv[i];
        ccal_wire_frame fr;
        uint8_t bytes[CCAL_WIRE_MAX_ENCODED];
        size_t len = 0;
        int nb = 0, thr = 0, k;
        ccal_status s;
        if (device != NULL) {
            s = ccal_v4l2_grab(&cam, im.px, (size_t)im.w * (size_t)im.h, NULL, 2000);
            if (s != CCAL_OK) {
                (void)fprintf(stderr, "ccal-capture: %s: frame %d: %s (%s %s)\n", device, i, ccal_status_str(s),
                        cam.failed != NULL ? cam.failed : "", strerror(cam.err));
                failed = 1;
                break;
            }
        } else if (!read_frame(&im, argv[i], raw_w, raw_h)) {
            failed = 2;
            continue;
        }
        if (save != NULL) {
            char path[4096];
            if (snprintf(path, sizeof path, save, i) >= (int)sizeof path ||
                !image_save("ccal-capture", path, im.px, im.w, im.h)) {
                failed = 1;
                break;
            }
        }
        s = ccal_detect(blobs, CCAL_DETECT_MAX_BLOBS, &nb, &thr, &ws, im.px, im.w, im.h, (size_t)im.w, &cfg);
        if (s != CCAL_OK && s != CCAL_E_RANGE) {
            (void)fprintf(stderr, "ccal-capture: %s: detection: %s\n", name, ccal_status_str(s));
            failed = failed ? failed : 1;
            continue;
        }
        if (s == CCAL_E_RANGE && nb == 0) {
            /* more runs than CCAL_DETECT_MAX_RUNS: nothing was detected, so
             * no frame is sent (an empty one would say "no marks") */
            (void)fprintf(stderr, "ccal-capture: %s: frame too busy (more than %d runs beyond the threshold);"
                            " no frame sent\n",
                    name, CCAL_DETECT_MAX_RUNS);
            failed = failed ? failed : 1;
            continue;
        }
        if (s == CCAL_E_RANGE || nb > CCAL_WIRE_MAX_OBS) {
            (void)fprintf(stderr, "ccal-capture: %s: warning: more marks than fit; sending the first %d\n", name,
                    CCAL_WIRE_MAX_OBS);
        }
        memset(&fr, 0, sizeof fr);
        fr.version = CCAL_WIRE_VERSION;
        fr.type = CCAL_WIRE_TYPE_OBS;
        fr.seq = seq++;
        fr.time_us = (uint32_t)((unsigned long)period * (unsigned long)i);
        for (k = 0; k < nb && k < CCAL_WIRE_MAX_OBS; k++) {
            ccal_real q = blobs[k].roundness * (ccal_real)255 + (ccal_real)0.5;
            if (ccal_wire_from_px(&fr.obs[k].u, blobs[k].cx) != CCAL_OK ||
                ccal_wire_from_px(&fr.obs[k].v, blobs[k].cy) != CCAL_OK) {
                break;
            }
            fr.obs[k].id = CCAL_WIRE_UNLABELLED;
            fr.obs[k].quality = (uint8_t)(q > (ccal_real)255 ? 255 : q);
        }
        fr.n = (uint8_t)k;
        (void)ccal_wire_encode(bytes, sizeof bytes, &len, &fr);
        if (port.fd >= 0) {
            s = ccal_serial_write_all(&port, bytes, len, 2000);
            if (s != CCAL_OK) {
                (void)fprintf(stderr, "ccal-capture: %s: %s (%s)\n", out_path, ccal_status_str(s), strerror(port.err));
                failed = 1;
                goto done;
            }
        } else if (out == NULL || fwrite(bytes, 1, len, out) != len || fflush(out) != 0) {
            (void)fprintf(stderr, "ccal-capture: write: %s\n", strerror(errno));
            failed = 1;
            goto done;
        }
        (void)fprintf(stderr, "%s: seq %u, %d marks, threshold %d\n", name, (unsigned)fr.seq, fr.n, thr);
        last_nb = nb < CCAL_DETECT_MAX_BLOBS ? nb : CCAL_DETECT_MAX_BLOBS;
    }
    if (svg != NULL && im.px != NULL) {
        if (write_svg(svg, &im, blobs, last_nb) != 0) {
            failed = 2;
        }
    }
done:
    if (port.fd >= 0) {
        ccal_serial_close(&port);
    } else if (out != NULL && out != stdout && tool_close_written(out, "ccal-capture", out_path) != 0) {
        failed = failed ? failed : 1;
    }
    ccal_v4l2_close(&cam);
    free(im.px);
    return failed;
}

static const tool_opt OPTS_[] = {{"--dark", 0}, {"--yuyv", 0}, {"--mjpeg", 0}, {"--save", 1}, {"--device", 1}, {"--count", 1}, {"--size", 1}, {"--keep-border", 0}, {"-o", 1}, {"--output", 1}, {"--svg", 1}, {"--raw", 1}, {"--baud", 1}, {"--period-us", 1}, {"--threshold", 1}, {"--min-area", 1}, {"--max-area", 1}, {"--min-roundness", 1}};

int main(int argc, char **argv)
{
    {
        int rc_ = tool_args("ccal-capture", &argc, &argv, OPTS_, (int)(sizeof OPTS_ / sizeof OPTS_[0]));
        if (rc_ != 0) {
            return rc_;
        }
    }
    int rc = run(argc, argv);
    /* a report that could not be written is a failure (disk full, closed pipe) */
    if (tool_close_stdout("ccal-capture") != 0 && rc == 0) {
        rc = 2;
    }
    return rc;
}
