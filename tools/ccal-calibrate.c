/* SPDX-License-Identifier: MIT */
/* ccal-calibrate: a camera's intrinsics and lens from several views of a
 * chessboard (ccal/calib.h): the report, the camera file (OpenCV or ROS
 * YAML), JSON and an SVG of the residuals, the coverage and the ray error.
 * Host tool (stdio and the heap). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ccal/ccal.h"
#include "camera_file.h"
#include "csv.h"
#include "args.h"
#include "out.h"
#include "plot.h"
#include "image_file.h"

static void usage(FILE *f)
{
    (void)fprintf(f,
        "usage: ccal-calibrate --pattern COLSxROWS --square-mm S [options] IMAGE...\n"
        "       ccal-calibrate --pattern COLSxROWS --square-mm S --size WxH --corners FILE.csv [options]\n"
        "options: [--dist LIST|none] [--fisheye] [--fix-principal-point] [--fix-aspect]\n"
        "         [--drop-flagged] [--corners-out FILE.csv] [--json] [-o CAMERA.yaml [--ros]]\n"
        "         [--svg OUT.svg]\n"
        "\n"
        "Calibrates a camera (focal lengths, principal point, lens) from views of a\n"
        "flat chessboard: the board found in every image (ccal/chessboard.h), per view\n"
        "the homography, Zhang's closed form, then one least-squares fit of the\n"
        "intrinsics, the lens and every view's pose, with the covariance of the result\n"
        "and a test of each view against the others.\n"
        "\n"
        "  IMAGE...              photos of the board: binary PGM, PNG or JPEG, all of one\n"
        "                        size; progress on stderr; an image without the whole\n"
        "                        board is not used (the report says so)\n"
        "  --pattern COLSxROWS   inner corners of the board (OpenCV's patternSize), e.g. 9x6\n"
        "  --square-mm S         the squares' side; the board's corner (c, r) is at\n"
        "                        X = S c, Y = S r, Z = 0 (mm), c along a row\n"
        "  --corners FILE.csv    instead of images: columns view,corner,u,v -- a view's\n"
        "                        label (e.g. its image file), the corner's index c + COLS r\n"
        "                        (row-major, as cv::findChessboardCorners orders them)\n"
        "                        and its pixel (u right, v down, origin at the top-left\n"
        "                        pixel's centre); a view may miss corners (at least 4);\n"
        "                        '#' lines are comments; needs --size\n"
        "  --size WxH            the image size in pixels (with images: checked)\n"
        "  --corners-out FILE    write the views' corners in the --corners format\n"
        "  --dist LIST           the free lens coefficients, OpenCV's names, comma-separated:\n"
        "                        k1,k2,p1,p2,k3 (the default), k1,k2,p1,p2 (k3 = 0), k1,k2,\n"
        "                        ...; any of k4,k5,k6 selects the rational model; 'none'\n"
        "                        fits an ideal pinhole\n"
        "  --fisheye             the equidistant fisheye model (cv::fisheye, ROS\n"
        "                        equidistant); LIST then from k1..k4 (default all four)\n"
        "  --fix-principal-point the principal point stays at the image centre\n"
        "  --fix-aspect          fy = fx\n"
        "  --drop-flagged        calibrate again without the views the first fit flags\n"
        "                        (listed as dropped; at least 3 views are kept)\n"
        "  --json                one JSON object: status, image_size, fx, fy, cx, cy, dist\n"
        "                        (OpenCV's order), rms_px, sigma {fx, fy, cx, cy, dist},\n"
        "                        views [{file, found, points, rms_px, p, flagged, rvec, tvec}\n"
        "                        or {file, found: false, why}], ray_sigma_mrad {centre,\n"
        "                        max}, start, iterations, dropped [{file, rms_px, p, why}]\n"
        "  -o CAMERA.yaml        write the camera (OpenCV FileStorage YAML, or ROS\n"
        "                        camera_info with --ros); nothing is written when the\n"
        "                        calibration fails\n"
        "  --svg OUT.svg         residual vectors of every view (scaled), the image's\n"
        "                        coverage by the board's corners and the ray-direction\n"
        "                        error across the image, with axes and units\n"
        "  --help                this text\n"
        "\n");
    (void)fprintf(f,
        "The report gives each parameter with its standard deviation (from the fit's\n"
        "own noise estimate), the RMS (sqrt(sum |e|^2 / points), as cv::calibrateCamera\n"
        "returns), each view's RMS and the F test of its residuals against the other\n"
        "views' (flagged below p = 0.001: a wrong corner order, a moved board, a blurred\n"
        "image), and the ray-direction error (visual-line error) that the intrinsics'\n"
        "uncertainty leaves at the centre and in the worst corner.\n"
        "Exit status: 0 calibrated, 3 calibrated but a view is flagged (the result\n"
        "includes it: --drop-flagged leaves it out), 1 no calibration (fewer than 3\n"
        "views with the board, views that do not fix the parameters), 2 bad usage or\n"
        "input (an unreadable image, images of different sizes).\n"
        "Example: ccal-calibrate --pattern 9x6 --square-mm 25 photos/*.jpg -o camera.yaml\n");
}

/* a view left out by --drop-flagged */
typedef struct dropped_view {
    char *label;
    double rms, p;
} dropped_view;

typedef struct views_in {
    int nv;
    char **label;
    int *n, *cap;       /* points and room per view */
    int **cid;          /* each point's corner index */
    ccal_real **X, **uv;
} views_in;

/* gcc's -fanalyzer loses the pointers stored in v's arrays (views_free frees
 * them all) and reports them leaked: off for views_free and the two readers */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wanalyzer-malloc-leak"
#endif

static void views_free(views_in *v)
{
    int k;
    for (k = 0; k < v->nv; k++) {
        free(v->label[k]);
        free(v->cid[k]);
        free(v->X[k]);
        free(v->uv[k]);
    }
    free(v->label);
    free(v->n);
    free(v->cap);
    free(v->cid);
    free(v->X);
    free(v->uv);
    memset(v, 0, sizeof *v);
}

/* view,corner,u,v of path into v (views in the order of their first row);
 * 0 ok, 2 with a message */
static int read_corners(views_in *v, const char *path, int cols, int rows, double sq)
{
    static const char *names[4] = {"view", "corner", "u", "v"};
    csv_table t;
    int ci[4], bad = 0;
    size_t r;
    memset(v, 0, sizeof *v);
    if (csv_read(&t, path) != 0) {
        return 2;
    }
    if (csv_cols(&t, names, 4, ci, "ccal-calibrate", "view,corner,u,v") != 0) {
        csv_free(&t);
        return 2;
    }
    /* at most one view per row: the arrays sized by the rows */
    v->label = calloc(t.nrows + 1, sizeof *v->label);
    v->n = calloc(t.nrows + 1, sizeof *v->n);
    v->cap = calloc(t.nrows + 1, sizeof *v->cap);
    v->cid = calloc(t.nrows + 1, sizeof *v->cid);
    v->X = calloc(t.nrows + 1, sizeof *v->X);
    v->uv = calloc(t.nrows + 1, sizeof *v->uv);
    if (v->label == NULL || v->n == NULL || v->cap == NULL || v->cid == NULL || v->X == NULL || v->uv == NULL) {
        (void)fprintf(stderr, "ccal-calibrate: out of memory\n");
        csv_free(&t);
        views_free(v);
        return 2;
    }
    for (r = 0; r < t.nrows && !bad; r++) {
        const char *lab = csv_cell(&t, r, ci[0]);
        double u, w;
        int c, q, j;
        for (q = 0; q < v->nv; q++) { /* the view of this label (every stored one has its label) */
            if (v->label[q] != NULL && strcmp(v->label[q], lab) == 0) {
                break;
            }
        }
        if (q == v->nv) {
            const size_t len = strlen(lab) + 1;
            char *copy = malloc(len);
            if (copy == NULL) {
                (void)fprintf(stderr, "ccal-calibrate: out of memory\n");
                bad = 1;
                break;
            }
            memcpy(copy, lab, len);
            v->label[v->nv++] = copy; /* views_free frees it */
        }
        if (csv_int(&t, r, ci[1], 0, (long)cols * rows - 1, &c) != 0 || csv_double(&t, r, ci[2], &u) != 0 ||
            csv_double(&t, r, ci[3], &w) != 0) {
            bad = 1;
            break;
        }
        if (v->n[q] == v->cap[q]) { /* room grows with the view's rows */
            const int cap = v->cap[q] ? 2 * v->cap[q] : 64;
            int *ci2 = realloc(v->cid[q], (size_t)cap * sizeof(int));
            ccal_real *X2, *uv2;
            v->cid[q] = ci2 != NULL ? ci2 : v->cid[q];
            X2 = realloc(v->X[q], (size_t)cap * 3 * sizeof(ccal_real));
            v->X[q] = X2 != NULL ? X2 : v->X[q];
            uv2 = realloc(v->uv[q], (size_t)cap * 2 * sizeof(ccal_real));
            v->uv[q] = uv2 != NULL ? uv2 : v->uv[q];
            if (ci2 == NULL || X2 == NULL || uv2 == NULL) {
                (void)fprintf(stderr, "ccal-calibrate: out of memory\n");
                bad = 1;
                break;
            }
            v->cap[q] = cap;
        }
        for (j = 0; j < v->n[q]; j++) {
            if (v->cid[q][j] == c) {
                (void)fprintf(stderr, "ccal-calibrate: %s:%d: corner %d of view '%s' repeated\n", path,
                              t.lineno[r], c, lab);
                bad = 1;
                break;
            }
        }
        if (bad) {
            break;
        }
        j = v->n[q]++;
        v->cid[q][j] = c;
        {
            const int col = c % cols, row = c / cols; /* the corner's place on the board */
            v->X[q][3 * j] = (ccal_real)(sq * col);
            v->X[q][3 * j + 1] = (ccal_real)(sq * row);
        }
        v->X[q][3 * j + 2] = 0;
        v->uv[q][2 * j] = (ccal_real)u;
        v->uv[q][2 * j + 1] = (ccal_real)w;
    }
    csv_free(&t);
    if (bad) {
        views_free(v);
        return 2;
    }
    return 0;
}

/* a frame that gave no view, for the report */
typedef struct unused_view {
    const char *path;
    int found;
} unused_view;

/* the chessboard in every image (views in the order of the images; the
 * ones without it in unused[], *nun of them); *w, *h the images' size
 * (given: each must match); 0 ok, 2 with a message */
static int read_images(views_in *v, unused_view *unused, int *nun, char **paths, int np, int cols, int rows,
                       double sq, long *w, long *h)
{
    static ccal_chessboard_ws cws;
    image im;
    int k, c;
    memset(v, 0, sizeof *v);
    memset(&im, 0, sizeof im);
    *nun = 0;
    v->label = calloc((size_t)np, sizeof *v->label);
    v->n = calloc((size_t)np, sizeof *v->n);
    v->cap = calloc((size_t)np, sizeof *v->cap);
    v->cid = calloc((size_t)np, sizeof *v->cid);
    v->X = calloc((size_t)np, sizeof *v->X);
    v->uv = calloc((size_t)np, sizeof *v->uv);
    if (v->label == NULL || v->n == NULL || v->cap == NULL || v->cid == NULL || v->X == NULL || v->uv == NULL) {
        (void)fprintf(stderr, "ccal-calibrate: out of memory\n");
        views_free(v);
        return 2;
    }
    for (k = 0; k < np; k++) {
        ccal_chessboard_result res;
        const int q = v->nv, npt = cols * rows;
        if (!image_load(&im, "ccal-calibrate", paths[k])) {
            free(im.px);
            views_free(v);
            return 2;
        }
        if (*w == 0) {
            *w = im.w;
            *h = im.h;
        } else if (im.w != *w || im.h != *h) {
            (void)fprintf(stderr, "ccal-calibrate: %s: %dx%d pixels, the other images %ldx%ld: one camera, one size\n",
                          paths[k], im.w, im.h, *w, *h);
            free(im.px);
            views_free(v);
            return 2;
        }
        v->cid[q] = malloc((size_t)npt * sizeof(int));
        v->X[q] = malloc((size_t)npt * 3 * sizeof(ccal_real));
        v->uv[q] = malloc((size_t)npt * 2 * sizeof(ccal_real));
        if (v->cid[q] == NULL || v->X[q] == NULL || v->uv[q] == NULL) {
            (void)fprintf(stderr, "ccal-calibrate: out of memory\n");
            free(im.px);
            v->nv++; /* freed with the others */
            views_free(v);
            return 2;
        }
        if (im.w > CCAL_CHESSBOARD_MAX_WIDTH ||
            ccal_chessboard_find(v->uv[q], &res, &cws, im.px, im.w, im.h, im.w, cols, rows, NULL) != CCAL_OK) {
            (void)fprintf(stderr, "ccal-calibrate: [%d/%d] %s: no %dx%d board (%d corners in the largest lattice)\n",
                          k + 1, np, paths[k], cols, rows, im.w > CCAL_CHESSBOARD_MAX_WIDTH ? 0 : res.found);
            unused[*nun].path = paths[k];
            unused[*nun].found = im.w > CCAL_CHESSBOARD_MAX_WIDTH ? 0 : res.found;
            (*nun)++;
            free(v->cid[q]);
            free(v->X[q]);
            free(v->uv[q]);
            v->cid[q] = NULL;
            v->X[q] = NULL;
            v->uv[q] = NULL;
            continue;
        }
        (void)fprintf(stderr, "ccal-calibrate: [%d/%d] %s: %d corners%s\n", k + 1, np, paths[k], npt,
                      res.symmetric ? " (a board that looks the same turned round: its order may be flipped)" : "");
        v->label[q] = malloc(strlen(paths[k]) + 1);
        if (v->label[q] == NULL) {
            (void)fprintf(stderr, "ccal-calibrate: out of memory\n");
            free(im.px);
            v->nv++;
            views_free(v);
            return 2;
        }
        memcpy(v->label[q], paths[k], strlen(paths[k]) + 1);
        for (c = 0; c < npt; c++) {
            const int col = c % cols, row = c / cols;
            v->cid[q][c] = c;
            v->X[q][3 * c] = (ccal_real)(sq * col);
            v->X[q][3 * c + 1] = (ccal_real)(sq * row);
            v->X[q][3 * c + 2] = 0;
        }
        v->n[q] = npt;
        v->cap[q] = npt;
        v->nv++;
    }
    free(im.px);
    return 0;
}

/* the views' corners as view,corner,u,v (what --corners reads); 0 ok */
static int write_corners(const char *path, const views_in *v)
{
    FILE *f = fopen(path, "w");
    int q, j;
    if (f == NULL) {
        (void)fprintf(stderr, "ccal-calibrate: %s: cannot write\n", path);
        return 2;
    }
    (void)fprintf(f, "view,corner,u,v\n");
    for (q = 0; q < v->nv; q++) {
        for (j = 0; j < v->n[q]; j++) {
            (void)fprintf(f, "%s,%d,%.6f,%.6f\n", v->label[q], v->cid[q][j], (double)v->uv[q][2 * j],
                          (double)v->uv[q][2 * j + 1]);
        }
    }
    return tool_close_written(f, "ccal-calibrate", path) != 0 ? 2 : 0;
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

/* the free coefficients of LIST as mask bits and the model they need */
static int parse_dist(const char *s, int fisheye, unsigned *bits, ccal_lens_model *model)
{
    static const char *radtan[8] = {"k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"};
    static const char *fish[4] = {"k1", "k2", "k3", "k4"};
    char buf[128];
    char *tok, *next;
    *bits = 0;
    *model = fisheye ? CCAL_LENS_FISHEYE : CCAL_LENS_RADTAN;
    if (strcmp(s, "none") == 0) {
        *model = CCAL_LENS_NONE;
        return 1;
    }
    if (strlen(s) >= sizeof buf) {
        return 0;
    }
    memcpy(buf, s, strlen(s) + 1);
    for (tok = buf; tok != NULL; tok = next) {
        int k, hit = -1;
        next = strchr(tok, ',');
        if (next != NULL) {
            *next++ = '\0';
        }
        for (k = 0; k < (fisheye ? 4 : 8); k++) {
            if (strcmp(tok, fisheye ? fish[k] : radtan[k]) == 0) {
                hit = k;
            }
        }
        if (hit < 0) {
            return 0;
        }
        *bits |= CCAL_P_K(hit);
        if (!fisheye && hit >= 5) {
            *model = CCAL_LENS_RATIONAL;
        }
    }
    return *bits != 0;
}

/* the ray error (rad) of pixel (u, v), NAN when it cannot be formed */
static double ray_sigma(const ccal_camera *c, const ccal_real *cov, double u, double v)
{
    ccal_real uv[2], s;
    uv[0] = (ccal_real)u;
    uv[1] = (ccal_real)v;
    return ccal_calib_ray_sigma(&s, c, cov, uv) == CCAL_OK ? (double)s : (double)NAN;
}

static void print_arr(FILE *f, const double *v, int n)
{
    int k;
    (void)fprintf(f, "[");
    for (k = 0; k < n; k++) {
        (void)fprintf(f, "%s", k ? ", " : "");
        tool_jnum(f, v[k]);
    }
    (void)fprintf(f, "]");
}

/* one view's camera (the intrinsics of c, the pose of view v) */
static ccal_camera view_camera(const ccal_camera *c, const ccal_real *poses, int v)
{
    ccal_camera e = *c;
    memcpy(e.r, poses + 6 * v, 3 * sizeof(ccal_real));
    memcpy(e.t, poses + 6 * v + 3, 3 * sizeof(ccal_real));
    return e;
}

/* the SVG: three panels over the image -- every view's residual vectors
 * (scaled), the coverage by the board's corners, the ray-error map */
static int write_svg(const char *path, const views_in *vi, const ccal_camera *c, const ccal_real *poses,
                     const ccal_real *cov)
{
    enum { GX = 32, GY = 24 };
    FILE *f = fopen(path, "w");
    plot_panel pr, pc, pm;
    const double W = (double)c->width, H = (double)c->height;
    const double lo[2] = {-0.5, -0.5}, hi[2] = {W - 0.5, H - 0.5};
    double emax = 0, smax = 0, scale, grid[GY][GX];
    char lab[96];
    int v, i, gx, gy;
    if (f == NULL) {
        (void)fprintf(stderr, "ccal-calibrate: %s: cannot write\n", path);
        return 2;
    }
    for (v = 0; v < vi->nv; v++) { /* the largest residual sets the arrows' scale */
        const ccal_camera e = view_camera(c, poses, v);
        for (i = 0; i < vi->n[v]; i++) {
            ccal_real p[2];
            if (ccal_camera_project(&e, vi->X[v] + 3 * i, p, NULL, NULL, NULL) == CCAL_OK) {
                emax = fmax(emax, hypot((double)(p[0] - vi->uv[v][2 * i]), (double)(p[1] - vi->uv[v][2 * i + 1])));
            }
        }
    }
    scale = emax > 0 ? 0.05 * W / emax : 1; /* the largest arrow 5 % of the width */
    for (gy = 0; gy < GY; gy++) {
        for (gx = 0; gx < GX; gx++) {
            grid[gy][gx] = ray_sigma(c, cov, (gx + 0.5) * W / GX - 0.5, (gy + 0.5) * H / GY - 0.5);
            smax = isfinite(grid[gy][gx]) ? fmax(smax, grid[gy][gx]) : smax;
        }
    }
    { /* panels of the image's aspect (at most 400 x 400) */
        const double pw = W >= H ? 400 : 400 * W / H, ph = W >= H ? 400 * H / W : 400;
        plot_begin(f, 1500, ph + 200);
        plot_fit(&pr, 70, 50, pw, ph, lo, hi, 1, 1);
        plot_fit(&pc, 570, 50, pw, ph, lo, hi, 1, 1);
        plot_fit(&pm, 1070, 50, pw, ph, lo, hi, 1, 1);
    }
    plot_axes(f, &pr, "u (px)", "v (px)");
    plot_axes(f, &pc, "u (px)", "v (px)");
    plot_axes(f, &pm, "u (px)", "v (px)");
    plot_text(f, pr.bx + pr.bw / 2, 30, 13, "middle", "title", "residuals, every view");
    plot_text(f, pc.bx + pc.bw / 2, 30, 13, "middle", "title", "the image covered by the board");
    plot_text(f, pm.bx + pm.bw / 2, 30, 13, "middle", "title", "ray-direction error");
    for (gy = 0; gy < GY; gy++) { /* the map: white 0, red the largest */
        for (gx = 0; gx < GX; gx++) {
            const double g = isfinite(grid[gy][gx]) && smax > 0 ? grid[gy][gx] / smax : 0;
            const int shade = (int)lround(255 * (1 - g));
            (void)fprintf(f, "<rect class='mark' x='%.1f' y='%.1f' width='%.2f' height='%.2f' fill='rgb(255,%d,%d)'/>\n",
                          plot_px(&pm, gx * W / GX - 0.5), plot_py(&pm, gy * H / GY - 0.5), plot_len(&pm, W / GX),
                          plot_len(&pm, H / GY), shade, shade);
        }
    }
    for (v = 0; v < vi->nv; v++) {
        const ccal_camera e = view_camera(c, poses, v);
        for (i = 0; i < vi->n[v]; i++) {
            const double u = (double)vi->uv[v][2 * i], w = (double)vi->uv[v][2 * i + 1];
            ccal_real p[2];
            (void)fprintf(f, "<circle class='mark' cx='%.1f' cy='%.1f' r='1.5' fill='#1f5fbf'/>\n", plot_px(&pc, u),
                          plot_py(&pc, w));
            if (ccal_camera_project(&e, vi->X[v] + 3 * i, p, NULL, NULL, NULL) == CCAL_OK) {
                const double du = scale * ((double)p[0] - u), dv = scale * ((double)p[1] - w);
                (void)fprintf(f,
                              "<line class='mark' x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#d22' "
                              "stroke-width='1'/>\n",
                              plot_px(&pr, u), plot_py(&pr, w), plot_px(&pr, u + du), plot_py(&pr, w + dv));
            }
        }
    }
    {
        const plot_key kr[1] = {{"line", "#d22", "residual (projection - corner)"}};
        const plot_key kc[1] = {{"circle", "#1f5fbf", "a detected corner"}};
        const plot_key km[2] = {{"square", "rgb(255,235,235)", "near 0 mrad (white: 0)"}, {"square", "rgb(255,0,0)", lab}};
        plot_legend(f, pr.bx, pr.by + pr.bh + 55, kr, 1);
        (void)snprintf(lab, sizeof lab, "largest residual %.3g px drawn as 5 %% of the width", emax);
        plot_text(f, pr.bx, pr.by + pr.bh + 85, 10, "start", "note", lab);
        plot_legend(f, pc.bx, pc.by + pc.bh + 55, kc, 1);
        (void)snprintf(lab, sizeof lab, "%.3g mrad (1 sigma, both directions)", 1e3 * smax);
        plot_legend(f, pm.bx, pm.by + pm.bh + 55, km, 2);
    }
    plot_end(f);
    return tool_close_written(f, "ccal-calibrate", path);
}

static const tool_opt OPTS_[] = {{"--pattern", 1}, {"--square-mm", 1}, {"--size", 1}, {"--corners", 1},
                                 {"--dist", 1}, {"--fisheye", 0}, {"--fix-principal-point", 0},
                                 {"--fix-aspect", 0}, {"--drop-flagged", 0}, {"--corners-out", 1}, {"--json", 0}, {"-o", 1}, {"--ros", 0}, {"--svg", 1}};

int main(int argc, char **argv)
{
    const char *corners = NULL, *out_path = NULL, *svg = NULL, *dist = NULL, *corners_out = NULL;
    long cols = 0, rows = 0, width = 0, height = 0;
    double sq = 0, rc_centre, rc_max = 0;
    int json = 0, ros = 0, fisheye = 0, fix_pp = 0, fix_aspect = 0, i, k, rc, nk, flagged = 0, drop = 0, ndrop = 0;
    dropped_view *dropped = NULL;
    char **paths = NULL;
    int npaths = 0, nunused = 0;
    unused_view *unused = NULL;
    unsigned dbits;
    ccal_lens_model model;
    views_in vi;
    ccal_calib_view *views = NULL;
    ccal_real *poses = NULL;
    ccal_calib_cfg cfg;
    static ccal_calib_result res;
    static ccal_calib_ws ws;
    ccal_camera cam;
    ccal_status s;
    rc = tool_args("ccal-calibrate", &argc, &argv, OPTS_, (int)(sizeof OPTS_ / sizeof OPTS_[0]));
    if (rc != 0) {
        return rc;
    }
    paths = argv + 1; /* the images, gathered in place: argv[1 + k] for k < i is read already */
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(argv[i], "--json") == 0) {
            json = 1;
        } else if (strcmp(argv[i], "--ros") == 0) {
            ros = 1;
        } else if (strcmp(argv[i], "--fisheye") == 0) {
            fisheye = 1;
        } else if (strcmp(argv[i], "--fix-principal-point") == 0) {
            fix_pp = 1;
        } else if (strcmp(argv[i], "--fix-aspect") == 0) {
            fix_aspect = 1;
        } else if (strcmp(argv[i], "--drop-flagged") == 0) {
            drop = 1;
        } else if (strcmp(argv[i], "--pattern") == 0 && i + 1 < argc) {
            if (!tool_parse_pair("ccal-calibrate", "--pattern", argv[++i], 2, 1000, &cols, &rows)) {
                return 2;
            }
        } else if (strcmp(argv[i], "--size") == 0 && i + 1 < argc) {
            if (!tool_parse_pair("ccal-calibrate", "--size", argv[++i], 1, 100000, &width, &height)) {
                return 2;
            }
        } else if (strcmp(argv[i], "--square-mm") == 0 && i + 1 < argc) {
            if (!tool_parse_double(argv[++i], 0, 1e6, &sq)) {
                (void)fprintf(stderr, "ccal-calibrate: --square-mm: '%s' is not a number in (0, 1e6)\n", argv[i]);
                return 2;
            }
        } else if (strcmp(argv[i], "--corners") == 0 && i + 1 < argc) {
            corners = argv[++i];
        } else if (strcmp(argv[i], "--dist") == 0 && i + 1 < argc) {
            dist = argv[++i];
        } else if (strcmp(argv[i], "--corners-out") == 0 && i + 1 < argc) {
            corners_out = argv[++i];
        } else if (strcmp(argv[i], "-o") == 0 && i + 1 < argc) {
            out_path = argv[++i];
        } else if (strcmp(argv[i], "--svg") == 0 && i + 1 < argc) {
            svg = argv[++i];
        } else if (argv[i][0] != '-') {
            paths[npaths++] = argv[i]; /* an image (npaths < i) */
        } else {
            (void)fprintf(stderr, "ccal-calibrate: unexpected argument '%s'\n\n", argv[i]);
            usage(stderr);
            return 2;
        }
    }
    if ((corners == NULL) == (npaths == 0) || cols == 0 || sq == 0 || (corners != NULL && width == 0) ||
        (ros && out_path == NULL)) {
        (void)fprintf(stderr, "ccal-calibrate: --pattern, --square-mm and either images or --corners with --size "
                              "are required (--ros needs -o)\n\n");
        usage(stderr);
        return 2;
    }
    if (!parse_dist(dist != NULL ? dist : (fisheye ? "k1,k2,k3,k4" : "k1,k2,p1,p2,k3"), fisheye, &dbits, &model)) {
        (void)fprintf(stderr, "ccal-calibrate: --dist: '%s' is not a list of %s, or 'none'\n", dist,
                      fisheye ? "k1..k4" : "k1 k2 p1 p2 k3 k4 k5 k6");
        return 2;
    }
    unused = calloc((size_t)npaths + 1, sizeof *unused);
    if (unused == NULL || (corners != NULL ? read_corners(&vi, corners, (int)cols, (int)rows, sq)
                                           : read_images(&vi, unused, &nunused, paths, npaths, (int)cols, (int)rows,
                                                         sq, &width, &height)) != 0) {
        free(unused);
        return 2;
    }
    if (vi.nv < 3 || vi.nv > CCAL_MAX_VIEWS) {
        const int nv = vi.nv;
        (void)fprintf(stderr, "ccal-calibrate: %s: %d views%s; need 3 to %d\n", corners != NULL ? corners : "the images",
                      nv, corners != NULL ? "" : " with the board", CCAL_MAX_VIEWS);
        views_free(&vi);
        free(unused);
        return nv < 3 ? 1 : 2;
    }
    for (k = 0; k < vi.nv; k++) {
        if (vi.n[k] < 4) {
            (void)fprintf(stderr, "ccal-calibrate: %s: view '%s' has %d corners; need at least 4\n", corners,
                          vi.label[k], vi.n[k]);
            views_free(&vi);
            return 2;
        }
    }
    if (corners_out != NULL && write_corners(corners_out, &vi) != 0) {
        views_free(&vi);
        free(unused);
        return 2;
    }
    views = calloc((size_t)vi.nv, sizeof *views);
    poses = calloc((size_t)vi.nv * 6, sizeof *poses);
    dropped = calloc((size_t)vi.nv, sizeof *dropped);
    if (views == NULL || poses == NULL || dropped == NULL) {
        (void)fprintf(stderr, "ccal-calibrate: out of memory\n");
        rc = 2;
        goto done;
    }
    for (k = 0; k < vi.nv; k++) {
        views[k].X = vi.X[k];
        views[k].uv = vi.uv[k];
        views[k].n = vi.n[k];
    }
    memset(&cam, 0, sizeof cam);
    cam.width = (int)width;
    cam.height = (int)height;
    cam.p = 1;
    cam.lens.model = model;
    memset(&cfg, 0, sizeof cfg);
    cfg.free_mask = dbits | CCAL_P_F | (fix_aspect ? 0u : CCAL_P_P) | (fix_pp ? 0u : (CCAL_P_CU | CCAL_P_CV));
    s = ccal_calibrate(&cam, poses, &res, &ws, views, vi.nv, &cfg);
    if ((s == CCAL_OK || s == CCAL_E_NOT_CONVERGED) && drop) {
        /* once: the flagged views out (kept in dropped[]), the rest again */
        int m = 0;
        for (k = 0; k < vi.nv; k++) {
            if (res.view_flag[k] && vi.nv - ndrop > 3) {
                dropped[ndrop].label = vi.label[k];
                dropped[ndrop].rms = (double)res.view_rms[k];
                dropped[ndrop].p = (double)res.view_p[k];
                ndrop++;
                free(vi.cid[k]);
                free(vi.X[k]);
                free(vi.uv[k]);
                continue;
            }
            vi.label[m] = vi.label[k];
            vi.n[m] = vi.n[k];
            vi.cid[m] = vi.cid[k];
            vi.X[m] = vi.X[k];
            vi.uv[m] = vi.uv[k];
            views[m] = views[k];
            m++;
        }
        vi.nv = m;
        if (ndrop > 0) {
            s = ccal_calibrate(&cam, poses, &res, &ws, views, vi.nv, &cfg);
        }
    }
    if (s != CCAL_OK && s != CCAL_E_NOT_CONVERGED) {
        (void)fprintf(stderr, "ccal-calibrate: no calibration: %s%s\n", ccal_status_str(s),
                      s == CCAL_E_DEGENERATE ? " (the views do not fix the parameters: turn the board more "
                                               "between views, cover more of the image)"
                                             : "");
        rc = s == CCAL_E_INVALID ? 2 : 1;
        goto done;
    }
    nk = ccal_lens_ncoef(model);
    for (k = 0; k < vi.nv; k++) {
        flagged += res.view_flag[k];
    }
    rc_centre = 1e3 * ray_sigma(&cam, res.cov, (double)cam.cu, (double)cam.cv);
    {
        static const double cu[4] = {0, 1, 0, 1}, cv[4] = {0, 0, 1, 1};
        for (k = 0; k < 4; k++) {
            rc_max = fmax(rc_max, 1e3 * ray_sigma(&cam, res.cov, cu[k] * (double)(width - 1), cv[k] * (double)(height - 1)));
        }
    }
    if (out_path != NULL) {
        camfile cf;
        memset(&cf, 0, sizeof cf);
        cf.cam = cam;
        memset(cf.cam.r, 0, sizeof cf.cam.r);
        memset(cf.cam.t, 0, sizeof cf.cam.t);
        if (camfile_write(&cf, ros ? CAMFILE_ROS : CAMFILE_OPENCV, "ccal-calibrate", out_path) != 0) {
            rc = 2;
            goto done;
        }
    }
    if (svg != NULL && write_svg(svg, &vi, &cam, poses, res.cov) != 0) {
        rc = 2;
        goto done;
    }
    if (json) {
        double d[CCAL_LENS_NK], sd[CCAL_LENS_NK];
        for (k = 0; k < nk; k++) {
            d[k] = (double)cam.lens.k[k];
            sd[k] = (double)res.sigma[4 + k];
        }
        (void)printf("{\"status\": ");
        tool_jstr(stdout, ccal_status_str(s));
        (void)printf(", \"image_size\": [%ld, %ld]", width, height);
        tool_jkey(stdout, ",\n \"fx\": ", (double)cam.f);
        tool_jkey(stdout, ", \"fy\": ", (double)cam.f * (double)cam.p);
        tool_jkey(stdout, ", \"cx\": ", (double)cam.cu);
        tool_jkey(stdout, ", \"cy\": ", (double)cam.cv);
        (void)printf(",\n \"model\": ");
        tool_jstr(stdout, model == CCAL_LENS_FISHEYE ? "fisheye" : model == CCAL_LENS_RATIONAL ? "rational"
                          : model == CCAL_LENS_RADTAN ? "radtan" : "none");
        (void)printf(", \"dist\": ");
        print_arr(stdout, d, nk);
        tool_jkey(stdout, ",\n \"rms_px\": ", (double)res.rms_px);
        tool_jkey(stdout, ", \"sigma2_px2\": ", (double)res.sigma2);
        tool_jkey(stdout, ",\n \"sigma\": {\"fx\": ", (double)res.sigma[2]);
        tool_jkey(stdout, ", \"fy\": ", (double)res.sigma_fy);
        tool_jkey(stdout, ", \"cx\": ", (double)res.sigma[0]);
        tool_jkey(stdout, ", \"cy\": ", (double)res.sigma[1]);
        (void)printf(", \"dist\": ");
        print_arr(stdout, sd, nk);
        tool_jkey(stdout, "},\n \"ray_sigma_mrad\": {\"centre\": ", rc_centre);
        tool_jkey(stdout, ", \"max\": ", rc_max);
        (void)printf("}, \"start\": %d, \"iterations\": %d, \"views\": [", res.start, res.iterations);
        for (k = 0; k < vi.nv; k++) {
            double rv[3], tv[3];
            int j;
            for (j = 0; j < 3; j++) {
                rv[j] = (double)poses[6 * k + j];
                tv[j] = (double)poses[6 * k + 3 + j];
            }
            (void)printf("%s\n  {\"file\": ", k ? "," : "");
            tool_jstr(stdout, vi.label[k]);
            (void)printf(", \"found\": true, \"points\": %d", vi.n[k]);
            tool_jkey(stdout, ", \"rms_px\": ", (double)res.view_rms[k]);
            tool_jkey(stdout, ", \"p\": ", (double)res.view_p[k]);
            (void)printf(", \"flagged\": %s, \"rvec\": ", res.view_flag[k] ? "true" : "false");
            print_arr(stdout, rv, 3);
            (void)printf(", \"tvec\": ");
            print_arr(stdout, tv, 3);
            (void)printf("}");
        }
        for (k = 0; k < nunused; k++) {
            (void)printf("%s\n  {\"file\": ", vi.nv + k ? "," : "");
            tool_jstr(stdout, unused[k].path);
            (void)printf(", \"found\": false, \"why\": \"no %ldx%ld board (%d corners in the largest lattice)\"}",
                         cols, rows, unused[k].found);
        }
        (void)printf("],\n \"dropped\": [");
        for (k = 0; k < ndrop; k++) {
            (void)printf("%s{\"file\": ", k ? ", " : "");
            tool_jstr(stdout, dropped[k].label);
            tool_jkey(stdout, ", \"rms_px\": ", dropped[k].rms);
            tool_jkey(stdout, ", \"p\": ", dropped[k].p);
            (void)printf(", \"why\": \"flagged\"}");
        }
        (void)printf("]}\n");
    } else {
        static const char *names[8] = {"k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"};
        (void)printf("status   %s after %d iterations (start: %s)\n", ccal_status_str(s), res.iterations,
                     res.start == 0 ? "Zhang's closed form" : "principal point at the image centre");
        (void)printf("fx       %.6g +- %.3g px\n", (double)cam.f, (double)res.sigma[2]);
        (void)printf("fy       %.6g +- %.3g px\n", (double)cam.f * (double)cam.p, (double)res.sigma_fy);
        (void)printf("cx       %.6g +- %.3g px\n", (double)cam.cu, (double)res.sigma[0]);
        (void)printf("cy       %.6g +- %.3g px\n", (double)cam.cv, (double)res.sigma[1]);
        for (k = 0; k < nk; k++) {
            (void)printf("%-8s %.6g +- %.3g\n", model == CCAL_LENS_FISHEYE ? names[k < 2 ? k : k + 2] : names[k],
                         (double)cam.lens.k[k], (double)res.sigma[4 + k]);
        }
        (void)printf("rms      %.4g px over %d points in %d views (noise estimate %.3g px)\n", (double)res.rms_px,
                     res.nobs, vi.nv, sqrt((double)res.sigma2));
        (void)printf("ray      %.3g mrad at the principal point, %.3g in the worst corner (1 sigma)\n", rc_centre,
                     rc_max);
        for (k = 0; k < vi.nv; k++) {
            (void)printf("view %-3d %-24s %3d points  rms %.4g px  p %.3g%s\n", k, vi.label[k], vi.n[k],
                         (double)res.view_rms[k], (double)res.view_p[k], res.view_flag[k] ? "  FLAGGED" : "");
        }
        for (k = 0; k < ndrop; k++) {
            (void)printf("dropped  %-24s rms %.4g px, p %.3g (flagged in the first fit)\n", dropped[k].label,
                         dropped[k].rms, dropped[k].p);
        }
        for (k = 0; k < nunused; k++) {
            (void)printf("not used %-24s no %ldx%ld board (%d corners in the largest lattice)\n", unused[k].path,
                         cols, rows, unused[k].found);
        }
    }
    rc = flagged ? 3 : 0;
    if (s == CCAL_E_NOT_CONVERGED) {
        (void)fprintf(stderr, "ccal-calibrate: warning: the iteration cap was reached; the result is the best so far\n");
    }
    if (flagged) {
        (void)fprintf(stderr,
                      "ccal-calibrate: warning: %d view(s) do not fit the others (F test p < 0.001): a wrong "
                      "corner order, a moved board or a blurred image; the result includes them\n",
                      flagged);
    }
    if (tool_close_stdout("ccal-calibrate") != 0) {
        rc = 2;
    }
done:
    free(unused);
    for (k = 0; k < ndrop; k++) {
        free(dropped[k].label);
    }
    free(dropped);
    free(views);
    free(poses);
    views_free(&vi);
    return rc;
}
