/* SPDX-License-Identifier: MIT */
/* ccal-chessboard: the inner corners of a chessboard (ccal/chessboard.h),
 * or the centres of a circle grid (ccal/circles.h), in each image, as CSV
 * for ccal-calibrate --corners, as JSON, and drawn on the frames. A Linux
 * host program: uses the heap. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "ccal/chessboard.h"
#include "ccal/circles.h"
#include "frame_plot.h"
#include "image_file.h"
#include "out.h"
#include "plot.h"

static void usage(FILE *f)
{
    (void)fprintf(
        f,
        "usage: ccal-chessboard --pattern COLSxROWS [--circles|--acircles] [--win N] [--json]\n"
        "                       [--svg OUT] IMAGE...\n"
        "\n"
        "Finds the chessboard of COLS x ROWS inner corners (each >= 3) in each image\n"
        "(binary PGM, PNG or JPEG, read as grey; '-' is standard input) and refines its\n"
        "corners to sub-pixel. The order is OpenCV's (cv::findChessboardCorners): row-\n"
        "major, COLS corners a row, corner 0 the one whose square towards the board's\n"
        "inside is dark; a board that looks the same turned half round (both square\n"
        "counts odd or both even) starts nearest the image's origin and is reported as\n"
        "symmetric. Pixels: u right, v down, (0, 0) the centre of the top-left pixel.\n"
        "\n"
        "With --circles or --acircles: the centres of a grid of dark circles on a light\n"
        "ground instead, COLS circles a row, ROWS rows, in OpenCV's order\n"
        "(cv::findCirclesGrid): row-major. --acircles: OpenCV's asymmetric grid, each\n"
        "row offset by half a step from the one before (4x11 for OpenCV's printed\n"
        "pattern); with an odd ROWS its order is the pattern's own, circle 0 its (0, 0).\n"
        "A symmetric grid (or an asymmetric one of even ROWS) is ordered by the image:\n"
        "rows running most nearly to the right, circle 0 at their start, and is\n"
        "reported as symmetric.\n"
        "\n"
        "  --pattern COLSxROWS  inner corners (circles) across and down, e.g. 9x6\n"
        "  --circles            a symmetric circle grid\n"
        "  --acircles           an asymmetric circle grid\n"
        "  --win N              half-size of the sub-pixel window, 1..15 (default 5:\n"
        "                       cv::cornerSubPix's winSize (5, 5)); about a fifth of a\n"
        "                       square is right (chessboards only)\n"
        "  --json               {\"pattern\": [COLS, ROWS], \"target\": \"chessboard\" |\n"
        "                       \"circles\" | \"acircles\", \"images\": [{\"file\", \"width\",\n"
        "                       \"height\", \"found\", \"lattice\", \"symmetric\", \"corners\":\n"
        "                       [[u, v], ...]}]} (corners [] when not found; lattice: the\n"
        "                       corners (circles) of the largest lattice grown)\n"
        "  --svg OUT            each frame with its corners in order, corner 0 ringed\n"
        "\n"
        "Without --json: CSV view,corner,u,v on standard output (view: the file), which\n"
        "ccal-calibrate --corners reads. An image without the board is reported on\n"
        "standard error.\n"
        "Exit status: 0 the board found in every image, 1 not in some, 2 bad usage or\n"
        "an image that cannot be read (or wider than %d px, the chessboard detector's\n"
        "limit).\n",
        CCAL_CHESSBOARD_MAX_WIDTH);
}

typedef struct found_ {
    const char *file;
    int w, h, found, lattice, symmetric;
    ccal_real *uv; /* cols rows, 2 when found */
} found_;

static const char *const TARGET_[3] = {"chessboard", "circles", "acircles"};

static void json_out(const found_ *fs, int n, long cols, long rows, int target)
{
    int k, j;
    printf("{\"pattern\": [%ld, %ld], \"target\": \"%s\", \"images\": [", cols, rows, TARGET_[target]);
    for (k = 0; k < n; k++) {
        printf("%s\n  {\"file\": ", k ? "," : "");
        tool_jstr(stdout, fs[k].file);
        printf(", \"width\": %d, \"height\": %d, \"found\": %s, \"lattice\": %d, \"symmetric\": %s, \"corners\": [",
               fs[k].w, fs[k].h, fs[k].found ? "true" : "false", fs[k].lattice, fs[k].symmetric ? "true" : "false");
        for (j = 0; fs[k].found && j < cols * rows; j++) {
            printf("%s[", j ? ", " : "");
            tool_jnum(stdout, (double)fs[k].uv[2 * j]);
            printf(", ");
            tool_jnum(stdout, (double)fs[k].uv[2 * j + 1]);
            printf("]");
        }
        printf("]}");
    }
    printf("\n]}\n");
}

/* one panel per image, one below the other: the frame, the corners joined
 * in their order (row by row), corner 0 ringed and each row's first
 * corner numbered */
static int write_svg(const char *path, const found_ *fs, const image *ims, int n, long cols, long rows, int target)
{
    const double bx = 75, gap = 120;
    double by = 40, width = 420, height = 0;
    FILE *f = fopen(path, "w");
    int k, j;
    char buf[160];
    if (f == NULL) {
        (void)fprintf(stderr, "ccal-chessboard: %s: %s\n", path, strerror(errno));
        return -1;
    }
    for (k = 0; k < n; k++) {
        double bw, bh;
        frame_panel_size(ims[k].w, ims[k].h, &bw, &bh);
        width = bx + bw + 30 > width ? bx + bw + 30 : width;
        height += bh + gap;
    }
    plot_begin(f, width, height + 40);
    for (k = 0; k < n; k++) {
        plot_panel p;
        const char *base = strrchr(fs[k].file, '/');
        base = base != NULL ? base + 1 : fs[k].file;
        if (fs[k].found) {
            (void)snprintf(buf, sizeof buf, "%.100s: %ld x %ld %s%s", base, cols, rows,
                           target ? "circles" : "corners",
                           !fs[k].symmetric ? ""
                           : target ? " (symmetric grid: ordered by the image)"
                                    : " (symmetric board: the order is one of two)");
        } else {
            (void)snprintf(buf, sizeof buf, "%.100s: no %ld x %ld %s (%d in the largest lattice)", base, cols,
                           rows, TARGET_[target], fs[k].lattice);
        }
        plot_text(f, bx, by - 12, 13, "start", "title", buf);
        if (frame_panel(f, &p, ims[k].px, ims[k].w, ims[k].h, bx, by) != 0) {
            (void)fclose(f);
            return -1;
        }
        if (fs[k].found) {
            (void)fprintf(f, "<polyline class='mark' fill='none' stroke='#0a0' stroke-width='1' points='");
            for (j = 0; j < cols * rows; j++) {
                (void)fprintf(f, "%s%.2f,%.2f", j ? " " : "", plot_px(&p, (double)fs[k].uv[2 * j]),
                              plot_py(&p, (double)fs[k].uv[2 * j + 1]));
            }
            (void)fprintf(f, "'/>\n");
            for (j = 0; j < cols * rows; j++) {
                const double x = plot_px(&p, (double)fs[k].uv[2 * j]), y = plot_py(&p, (double)fs[k].uv[2 * j + 1]);
                (void)fprintf(f, "<circle class='mark' cx='%.2f' cy='%.2f' r='2' fill='#e00'/>\n", x, y);
                if (j == 0) {
                    (void)fprintf(f, "<circle class='mark' cx='%.2f' cy='%.2f' r='6' fill='none' stroke='#06f' "
                                     "stroke-width='2'/>\n", x, y);
                }
                if (j % cols == 0) {
                    (void)snprintf(buf, sizeof buf, "%d", j);
                    plot_text(f, x - 6, y - 4, 9, "end", "label light", buf);
                }
            }
        }
        plot_scale_bar(f, &p, "px");
        {
            const plot_key keys[3] = {{"circle", "#e00", target ? "circle centre" : "corner (sub-pixel)"},
                                      {"line", "#0a0", "the order, row by row (each row's first numbered)"},
                                      {"ring", "#06f", target ? "circle 0" : "corner 0"}};
            plot_legend(f, bx, by + p.bh + 50, keys, fs[k].found ? 3 : 1);
        }
        by += p.bh + gap;
    }
    plot_end(f);
    return tool_close_written(f, "ccal-chessboard", path);
}

static const tool_opt OPTS_[] = {{"--pattern", 1}, {"--circles", 0}, {"--acircles", 0},
                                 {"--win", 1},     {"--json", 0},    {"--svg", 1}};

int main(int argc, char **argv)
{
    static ccal_chessboard_ws ws;
    static ccal_circles_ws cws;
    const char *svg = NULL;
    long cols = 0, rows = 0, win = 5;
    int json = 0, i, k, n = 0, rc, missing = 0, target = 0; /* 0 chessboard, 1 circles, 2 acircles */
    char **paths;
    found_ *fs = NULL;
    image *ims = NULL;
    ccal_chessboard_cfg cfg;
    ccal_circles_cfg ccfg;
    rc = tool_args("ccal-chessboard", &argc, &argv, OPTS_, (int)(sizeof OPTS_ / sizeof OPTS_[0]));
    if (rc != 0) {
        return rc;
    }
    paths = argv + 1; /* the images, gathered in place (n < i) */
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(argv[i], "--json") == 0) {
            json = 1;
        } else if (strcmp(argv[i], "--circles") == 0 || strcmp(argv[i], "--acircles") == 0) {
            const int t = argv[i][2] == 'c' ? 1 : 2;
            if (target != 0 && target != t) {
                (void)fprintf(stderr, "ccal-chessboard: --circles and --acircles exclude each other\n");
                return 2;
            }
            target = t;
        } else if (strcmp(argv[i], "--pattern") == 0 && i + 1 < argc) {
            if (!tool_parse_pair("ccal-chessboard", "--pattern", argv[++i], 3, 1000, &cols, &rows)) {
                return 2;
            }
        } else if (strcmp(argv[i], "--win") == 0 && i + 1 < argc) {
            if (!tool_parse_long(argv[++i], 1, 15, &win)) {
                (void)fprintf(stderr, "ccal-chessboard: --win: '%s' is not an integer in 1..15\n", argv[i]);
                return 2;
            }
        } else if (strcmp(argv[i], "--svg") == 0 && i + 1 < argc) {
            svg = argv[++i];
        } else if (argv[i][0] != '-') {
            paths[n++] = argv[i];
        } else {
            (void)fprintf(stderr, "ccal-chessboard: unexpected argument '%s'\n\n", argv[i]);
            usage(stderr);
            return 2;
        }
    }
    if (cols == 0 || n == 0) {
        (void)fprintf(stderr, "ccal-chessboard: --pattern and at least one image are required\n\n");
        usage(stderr);
        return 2;
    }
    if (target != 0 && cols * rows > CCAL_DETECT_MAX_BLOBS) {
        (void)fprintf(stderr, "ccal-chessboard: --pattern %ldx%ld: at most %d circles (the detector's limit)\n",
                      cols, rows, CCAL_DETECT_MAX_BLOBS);
        return 2;
    }
    if (cols * rows > CCAL_CHESSBOARD_MAX_CAND / 2) {
        (void)fprintf(stderr, "ccal-chessboard: --pattern %ldx%ld: at most %d corners (the detector's limit)\n", cols,
                      rows, CCAL_CHESSBOARD_MAX_CAND / 2);
        return 2;
    }
    memset(&cfg, 0, sizeof cfg);
    cfg.win = (int)win;
    memset(&ccfg, 0, sizeof ccfg);
    ccfg.asymmetric = target == 2;
    fs = calloc((size_t)n, sizeof *fs);
    ims = calloc((size_t)n, sizeof *ims);
    rc = fs == NULL || ims == NULL ? 2 : 0;
    if (rc != 0) {
        (void)fprintf(stderr, "ccal-chessboard: out of memory\n");
    }
    for (k = 0; rc == 0 && k < n; k++) {
        ccal_chessboard_result res;
        ccal_status s;
        fs[k].file = paths[k];
        if (!image_load(&ims[k], "ccal-chessboard", paths[k])) {
            rc = 2;
            break;
        }
        fs[k].w = ims[k].w;
        fs[k].h = ims[k].h;
        if (target == 0 && ims[k].w > CCAL_CHESSBOARD_MAX_WIDTH) {
            (void)fprintf(stderr, "ccal-chessboard: %s: %d px wide; the detector takes at most %d\n", paths[k],
                          ims[k].w, CCAL_CHESSBOARD_MAX_WIDTH);
            rc = 2;
            break;
        }
        fs[k].uv = malloc((size_t)(cols * rows) * 2 * sizeof(ccal_real));
        if (fs[k].uv == NULL) {
            (void)fprintf(stderr, "ccal-chessboard: out of memory\n");
            rc = 2;
            break;
        }
        if (target != 0) {
            ccal_circles_result cres;
            s = ccal_circles_find(fs[k].uv, &cres, &cws, ims[k].px, ims[k].w, ims[k].h, (size_t)ims[k].w, (int)cols,
                                  (int)rows, &ccfg);
            res.found = cres.found;
            res.symmetric = cres.symmetric;
        } else {
            s = ccal_chessboard_find(fs[k].uv, &res, &ws, ims[k].px, ims[k].w, ims[k].h, ims[k].w, (int)cols,
                                     (int)rows, &cfg);
        }
        if (s == CCAL_OK) {
            fs[k].found = 1;
            fs[k].symmetric = res.symmetric;
        } else if (s == CCAL_E_INVALID) { /* the other arguments are checked above */
            (void)fprintf(stderr, "ccal-chessboard: %s: %dx%d px: too small for the detector (at least %d a side)\n",
                          paths[k], ims[k].w, ims[k].h, 4 * CCAL_CHESSBOARD_RADIUS);
            rc = 2;
            break;
        } else {
            (void)fprintf(stderr, "ccal-chessboard: %s: no %ldx%ld %s (%d %s in the largest lattice)\n", paths[k],
                          cols, rows, target ? "circle grid" : "board", res.found, target ? "circles" : "corners");
            missing++;
        }
        fs[k].lattice = fs[k].found ? (int)(cols * rows) : res.found;
        if (svg == NULL) { /* the frame is kept only for the picture */
            free(ims[k].px);
            ims[k].px = NULL;
        }
    }
    if (rc == 0) {
        if (json) {
            json_out(fs, n, cols, rows, target);
        } else {
            printf("view,corner,u,v\n");
            for (k = 0; k < n; k++) {
                for (i = 0; fs[k].found && i < cols * rows; i++) {
                    printf("%s,%d,%.6f,%.6f\n", fs[k].file, i, (double)fs[k].uv[2 * i], (double)fs[k].uv[2 * i + 1]);
                }
            }
        }
        if (svg != NULL && write_svg(svg, fs, ims, n, cols, rows, target) != 0) {
            rc = 2;
        }
        if (tool_close_stdout("ccal-chessboard") != 0) {
            rc = 2;
        }
    }
    for (k = 0; fs != NULL && ims != NULL && k < n; k++) {
        free(fs[k].uv);
        free(ims[k].px);
    }
    free(fs);
    free(ims);
    return rc != 0 ? rc : missing > 0 ? 1 : 0;
}
