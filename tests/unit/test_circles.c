/* SPDX-License-Identifier: MIT */
/* Circle grids on rendered frames of a known camera (320 x 240, the
 * Cortex-M4F's size): every centre found, in the stated order, within a
 * stated distance of its circle's true projection -- symmetric and
 * asymmetric grids, tilted, turned every way, blurred and noisy under
 * uneven light, light on dark, in a wider buffer; the levels beyond
 * Otsu's under steep light; specks that fill the blob buffer; and the
 * statuses of a circle missing, a larger grid, a grid cut by the frame's
 * edge, an empty frame and bad input. */
#include <string.h>

#include "test_util.h"
#include "ccal/circles.h"
#include "ccal/camera.h"
#include "ccal/geom.h"
#include "ray_cast.h"

enum { W = 320, H = 240, MAXC = 64, STRIDE = W + 13 };

/* 0 <= x <= bound (a distance; -1 for not found fails) */
#define TEST_TOL(x, bound)                                                                    \
    do {                                                                                      \
        double x_ = (double)(x);                                                              \
        if (!(x_ >= 0 && x_ <= (double)(bound))) {                                            \
            fail_msg("%s = %.4g, expected within 0..%.4g", #x, x_, (double)(bound));          \
        }                                                                                     \
    } while (0)

static ccal_circles_ws ws;
static uint8_t img[H * STRIDE];
static uint8_t tmp[H * W];
static uint8_t edge[(H + 1) * (W + 1)];
static ccal_real uv[2 * MAXC], truth[2 * MAXC];

typedef struct scene {
    ccal_camera cam;
    int cols, rows, asym;
    double step;   /* s: the grid's step (m); a symmetric grid's circles s apart,
                      an asymmetric one's rows s apart, 2 s along a row */
    double rad;    /* circle radius (m) */
    double blur;   /* box blurs of 3 x 3 */
    double noise;  /* grey levels, sd */
    double light;  /* brightness falls from 1 to 1 - light across the frame */
    int bright;    /* light circles on dark */
    int extra;     /* one more column drawn than asked for */
    int left_row;  /* a row with one more circle before its first (j = -1), -1 none */
    int hole;      /* circle index left out, -1 none */
} scene;

/* circle (j, i)'s centre on the board */
static void centre(const scene *s, int j, int i, double *X, double *Y)
{
    *X = s->asym ? (2 * j + i % 2) * s->step : j * s->step;
    *Y = i * s->step;
}

/* grey of board point (X, Y): circles 25 on a margin of 235 two steps
 * wide, 128 beyond (inverted when bright) */
static double shade(const scene *s, double X, double Y)
{
    const int cols = s->cols + s->extra;
    const double w = s->asym ? (2 * cols - 1) * s->step : (cols - 1) * s->step, h = (s->rows - 1) * s->step;
    int i, j, i0 = (int)floor(Y / s->step + 0.5);
    double g = 128;
    if (X >= -2 * s->step && X <= w + 2 * s->step && Y >= -2 * s->step && Y <= h + 2 * s->step) {
        g = 235;
        for (i = i0 - 1; i <= i0 + 1; i++) {
            for (j = i == s->left_row ? -1 : 0; i >= 0 && i < s->rows && j < cols; j++) {
                double cx, cy;
                centre(s, j, i, &cx, &cy);
                if ((cx - X) * (cx - X) + (cy - Y) * (cy - Y) < s->rad * s->rad && i * s->cols + j != s->hole) {
                    g = 25;
                }
            }
        }
    }
    return s->bright ? 260 - g : g;
}

static double sample(const scene *s, const test_rays *rays, double x, double y)
{
    double X, Y;
    return test_ray_z0(rays, x, y, &X, &Y) ? shade(s, X, Y) : 128;
}

/* renders the frame into img (stride STRIDE): a pixel whose four corners
 * see one grey is that grey, else 16 samples; then light, blur, noise;
 * truth[] the circles' centres projected, row-major */
static void render(const scene *s, test_rng *rng)
{
    test_rays rays;
    int x, y, i, j, k;
    assert_true(test_rays_init(&rays, &s->cam));
    for (y = 0; y <= H; y++) {
        for (x = 0; x <= W; x++) {
            edge[(W + 1) * y + x] = (uint8_t)sample(s, &rays, x - 0.5, y - 0.5);
        }
    }
    for (y = 0; y < H; y++) {
        for (x = 0; x < W; x++) {
            const uint8_t *e = edge + (W + 1) * y + x;
            double acc = e[0];
            if (e[0] != e[1] || e[0] != e[W + 1] || e[0] != e[W + 2]) {
                acc = 0;
                for (k = 0; k < 16; k++) {
                    const double ox = (k + 0.5) / 16 - 0.5, oy = ((5 * k + 3) % 16 + 0.5) / 16 - 0.5;
                    acc += sample(s, &rays, x + ox, y + oy) / 16;
                }
            }
            acc *= 1 - s->light * (double)x / W;
            tmp[W * y + x] = (uint8_t)(acc < 0 ? 0 : acc > 255 ? 255 : acc + 0.5);
        }
    }
    test_box_blur(tmp, img, STRIDE, W, H, (int)s->blur);
    memset(img, 7, sizeof img); /* the stride's padding: neither ground nor circle */
    test_image_noise(img, STRIDE, tmp, W, H, s->noise, &rng->s);
    for (i = 0; i < s->rows; i++) {
        for (j = 0; j < s->cols; j++) {
            ccal_real X[3];
            double cx, cy;
            centre(s, j, i, &cx, &cy);
            X[0] = (ccal_real)cx;
            X[1] = (ccal_real)cy;
            X[2] = 0;
            assert_status(ccal_camera_project(&s->cam, X, truth + 2 * (i * s->cols + j), NULL, NULL, NULL), CCAL_OK);
        }
    }
}

/* a grid of cols x rows circles, step 25 mm (asymmetric: 18 mm), radius
 * a third of the nearest spacing, its centre 0.7 m in front, turned by r */
static scene make_scene(int cols, int rows, int asym, double r0, double r1, double r2)
{
    scene s;
    ccal_real R[9];
    double cx, cy;
    int k;
    memset(&s, 0, sizeof s);
    s.cam.cu = (ccal_real)159.5;
    s.cam.cv = (ccal_real)119.5;
    s.cam.f = (ccal_real)300;
    s.cam.p = 1;
    s.cam.width = W;
    s.cam.height = H;
    s.cols = cols;
    s.rows = rows;
    s.asym = asym;
    s.step = asym ? 0.018 : 0.025;
    s.rad = asym ? 0.018 * 0.45 : 0.025 / 3;
    s.hole = -1;
    s.left_row = -1;
    s.cam.r[0] = (ccal_real)r0;
    s.cam.r[1] = (ccal_real)r1;
    s.cam.r[2] = (ccal_real)r2;
    assert_status(ccal_rodrigues(R, NULL, s.cam.r), CCAL_OK);
    cx = 0.5 * (asym ? (2 * cols - 1) * s.step : (cols - 1) * s.step);
    cy = 0.5 * (rows - 1) * s.step;
    for (k = 0; k < 3; k++) {
        s.cam.t[k] = (ccal_real)((k == 2 ? 0.7 : 0.0) - ((double)R[3 * k] * cx + (double)R[3 * k + 1] * cy));
    }
    return s;
}

/* finds the grid; the worst distance of uv[k] to truth[perm(k)] where
 * perm is the identity (turned 0) or the reversal (turned 1); -1 when not
 * found */
static double find_worst(const scene *s, int turned, ccal_circles_result *res, double *mean)
{
    ccal_circles_cfg cfg;
    const int n = s->cols * s->rows;
    double worst = 0, sum = 0;
    int k;
    memset(&cfg, 0, sizeof cfg);
    cfg.asymmetric = s->asym;
    cfg.bright = s->bright;
    if (ccal_circles_find(uv, res, &ws, img, W, H, STRIDE, s->cols, s->rows, &cfg) != CCAL_OK) {
        return -1;
    }
    for (k = 0; k < n; k++) {
        const int t = turned ? n - 1 - k : k;
        const double d = hypot((double)(uv[2 * k] - truth[2 * t]), (double)(uv[2 * k + 1] - truth[2 * t + 1]));
        worst = d > worst ? d : worst;
        sum += d;
    }
    if (mean != NULL) {
        *mean = sum / n;
    }
    return worst;
}

/* views of 7 x 5 and 5 x 4 symmetric grids: upright (rows to the right:
 * the board's own order) and turned half round (reversed), tilted 25 deg
 * either way and rolled 30; sharp, then blurred, noisy, the light falling
 * by 40 % */
static void test_symmetric_views(void **state)
{
    static const double pose[][4] = {
        /* r0, r1, r2, turned */
        {0, 0, 0, 0},       {0.44, 0, 0, 0},       {0, -0.44, 0, 0}, {0.3, 0.3, 0.52, 0},
        {0, 0, 3.14159, 1}, {0.4, 0.2, -2.8, 1},
    };
    test_rng rng = {11};
    int p, hard, g;
    (void)state;
    for (g = 0; g < 2; g++) {
        for (hard = 0; hard < 2; hard++) {
            for (p = 0; p < (int)(sizeof pose / sizeof pose[0]); p++) {
                scene s = make_scene(g ? 5 : 7, g ? 4 : 5, 0, pose[p][0], pose[p][1], pose[p][2]);
                ccal_circles_result res;
                double worst, mean = 0;
                if (hard) {
                    s.blur = 2;
                    s.noise = 4;
                    s.light = 0.4;
                }
                render(&s, &rng);
                worst = find_worst(&s, (int)pose[p][3], &res, &mean);
                print_message("symmetric %dx%d pose %d %s: worst %.3f mean %.3f px, level %d, %d levels, %d seeds\n",
                              s.cols, s.rows, p, hard ? "hard" : "sharp", worst, mean, res.threshold, res.levels,
                              res.seeds);
                assert_true(worst >= 0);
                TEST_TOL(worst, 0.25);
                TEST_TOL(mean, 0.12);
                assert_int_equal(res.symmetric, 1);
                assert_int_equal(res.found, s.cols * s.rows);
                assert_status(res.status, CCAL_OK);
            }
        }
    }
}

/* OpenCV's 4 x 11 and a 5 x 7 asymmetric grid (odd rows: one reading)
 * turned every quarter and between, tilted: always the pattern's own
 * order; 4 x 6 (even rows) looks the same turned half round: either
 * order, reported symmetric */
static void test_asymmetric_views(void **state)
{
    static const double roll[] = {0, 0.65, 1.5708, 3.14159, -1.5708, -2.4};
    test_rng rng = {12};
    int p, g;
    (void)state;
    for (g = 0; g < 3; g++) {
        for (p = 0; p < (int)(sizeof roll / sizeof roll[0]); p++) {
            const int cols = g == 0 ? 4 : g == 1 ? 5 : 4, rows = g == 0 ? 11 : g == 1 ? 7 : 6;
            scene s = make_scene(cols, rows, 1, 0.35 * (p % 2), -0.25 * (p % 3 == 1), roll[p]);
            ccal_circles_result res;
            double worst, other, mean = 0, omean = 0;
            s.blur = 1;
            s.noise = 3;
            s.light = 0.3;
            render(&s, &rng);
            worst = find_worst(&s, 0, &res, &mean);
            other = find_worst(&s, 1, &res, &omean);
            print_message("asymmetric %dx%d roll %.2f: worst %.3f (reversed %.3f) mean %.3f px, %d levels\n", cols,
                          rows, roll[p], worst, other, mean, res.levels);
            if (rows % 2 == 0) {
                assert_int_equal(res.symmetric, 1);
                if (other < worst) {
                    worst = other;
                    mean = omean;
                }
            } else {
                assert_int_equal(res.symmetric, 0);
            }
            assert_true(worst >= 0);
            TEST_TOL(worst, 0.25);
            TEST_TOL(mean, 0.12);
        }
    }
}

/* light circles on a dark ground found with bright set, not without */
static void test_bright(void **state)
{
    scene s = make_scene(6, 4, 0, 0.2, 0.1, 0.1);
    ccal_circles_cfg cfg;
    ccal_circles_result res;
    test_rng rng = {13};
    (void)state;
    s.bright = 1;
    s.noise = 2;
    render(&s, &rng);
    TEST_TOL(find_worst(&s, 0, &res, NULL), 0.25);
    memset(&cfg, 0, sizeof cfg);
    assert_status(ccal_circles_find(uv, &res, &ws, img, W, H, STRIDE, 6, 4, &cfg), CCAL_E_NO_SOLUTION);
    assert_int_equal(res.levels, 8);
}

/* A dim board under a bright window: the top 70 rows at 250, the rest at
 * 55 % (ground 129, circles 14, beyond the board 70). Otsu's level splits
 * the window from the rest, and the board is one dark blob; a level
 * further on finds the grid. With one level, or a fixed level below the
 * circles' grey, it is not found; with that level fixed, it is. */
static void test_levels(void **state)
{
    scene s = make_scene(7, 5, 0, 0, 0, 0);
    ccal_circles_cfg cfg;
    ccal_circles_result res;
    test_rng rng = {14};
    int x, y, level;
    (void)state;
    s.noise = 2;
    render(&s, &rng);
    for (y = 0; y < H; y++) {
        for (x = 0; x < W; x++) {
            uint8_t *p = img + STRIDE * y + x;
            *p = (uint8_t)(y < 70 ? 250 : (*p * 55 + 50) / 100);
        }
    }
    TEST_TOL(find_worst(&s, 0, &res, NULL), 0.25);
    print_message("dim board, bright window: found at level %d, the %d-th level tried\n", res.threshold,
                  res.levels);
    assert_true(res.levels > 1);
    level = res.threshold;
    memset(&cfg, 0, sizeof cfg);
    cfg.max_thresholds = 1;
    assert_status(ccal_circles_find(uv, &res, &ws, img, W, H, STRIDE, 7, 5, &cfg), CCAL_E_NO_SOLUTION);
    assert_int_equal(res.levels, 1);
    assert_true(res.threshold > 129); /* Otsu's: above the board's ground */
    cfg.threshold = 6;
    assert_status(ccal_circles_find(uv, &res, &ws, img, W, H, STRIDE, 7, 5, &cfg), CCAL_E_NO_SOLUTION);
    assert_int_equal(res.levels, 1);
    assert_int_equal(res.threshold, 6);
    cfg.threshold = level;
    assert_status(ccal_circles_find(uv, &res, &ws, img, W, H, STRIDE, 7, 5, &cfg), CCAL_OK);
    assert_int_equal(res.levels, 1);
}

/* a dark square of side sz at (x, y) (stride STRIDE), on a light ground
 * of ground px around it */
static void square(int x, int y, int sz, int ground)
{
    int a, b;
    for (a = -ground; a < sz + ground; a++) {
        for (b = -ground; b < sz + ground; b++) {
            if (y + a >= 0 && y + a < H && x + b >= 0 && x + b < W) {
                img[STRIDE * (y + a) + x + b] = (uint8_t)(a >= 0 && a < sz && b >= 0 && b < sz ? 20 : 235);
            }
        }
    }
}

/* 200 specks of 3 x 3 dark pixels on light bands at the top and bottom:
 * the blob buffer fills at the smallest area of 9 px; doubling it drops
 * them and the grid is found. Four 6 x 6 squares 1 px from each edge of
 * the frame (not touching it) are dropped as cut circles would be. */
static void test_specks(void **state)
{
    scene s = make_scene(7, 5, 0, 0.1, 0, 0);
    ccal_circles_result res;
    test_rng rng = {15};
    int k, x, y;
    (void)state;
    render(&s, &rng);
    for (y = 0; y < H; y++) {
        for (x = 0; x < W && (y < 24 || y >= 196); x++) {
            img[STRIDE * y + x] = 235;
        }
    }
    for (k = 0; k < 200; k++) {
        square(12 + 5 * (k % 60), 4 + 4 * ((k / 60) % 2) + (k >= 120 ? 196 : 0) + 4 * (k >= 180), 3, 0);
    }
    square(1, 14, 6, 0);
    square(140, 1, 6, 0);
    square(W - 7, 204, 6, 0);
    square(200, H - 7, 6, 0);
    TEST_TOL(find_worst(&s, 0, &res, NULL), 0.25);
    assert_int_equal(res.blobs, 35);
}

/* a dark disc five times a circle's area (on a light patch off the board)
 * and one a third of it (on the board's margin): blobs, but not alike
 * the circles, so not taken into the lattice */
static void test_stray_blobs(void **state)
{
    scene s = make_scene(7, 5, 0, 0.1, 0, 0);
    ccal_circles_result res;
    test_rng rng = {17};
    int x, y;
    (void)state;
    render(&s, &rng);
    square(220, 50, 0, 14); /* a light patch for the large one */
    for (y = -8; y <= 8; y++) {
        for (x = -8; x <= 8; x++) {
            if (x * x + y * y <= 64) {
                img[STRIDE * (50 + y) + 220 + x] = 25;
            }
            if (x * x + y * y <= 4) {
                img[STRIDE * (87 + y) + 140 + x] = 25;
            }
        }
    }
    TEST_TOL(find_worst(&s, 0, &res, NULL), 0.25);
    assert_int_equal(res.blobs, 37);
}

/* refused: a circle missing, a larger grid than asked for, the grid cut
 * by the frame's edge, an empty frame, a grid asked for the wrong way */
static void test_not_found(void **state)
{
    ccal_circles_cfg cfg;
    ccal_circles_result res;
    test_rng rng = {16};
    scene s = make_scene(7, 5, 0, 0.1, 0.1, 0);
    (void)state;
    memset(&cfg, 0, sizeof cfg);
    s.hole = 17;
    render(&s, &rng);
    assert_status(ccal_circles_find(uv, &res, &ws, img, W, H, STRIDE, 7, 5, &cfg), CCAL_E_NO_SOLUTION);
    assert_int_equal(res.found, 34);
    assert_int_equal(res.status, CCAL_E_NO_SOLUTION);
    assert_int_equal(res.seeds, 8 * 16);
    s.hole = -1;
    s.extra = 1;
    render(&s, &rng);
    assert_status(ccal_circles_find(uv, &res, &ws, img, W, H, STRIDE, 7, 5, &cfg), CCAL_E_NO_SOLUTION);
    assert_int_equal(res.found, 40);
    assert_status(ccal_circles_find(uv, &res, &ws, img, W, H, STRIDE, 8, 5, &cfg), CCAL_OK);
    /* asked as 5 x 7: the one reading with 5 a row has its rows running
     * down (or up) the frame */
    s.extra = 0;
    render(&s, &rng);
    assert_status(ccal_circles_find(uv, &res, &ws, img, W, H, STRIDE, 5, 7, &cfg), CCAL_OK);
    assert_true(fabs((double)(uv[8] - uv[0])) < 0.2 * fabs((double)(uv[9] - uv[1])));
    assert_int_equal(res.symmetric, 1);
    /* a symmetric grid is not an asymmetric one */
    cfg.asymmetric = 1;
    assert_status(ccal_circles_find(uv, &res, &ws, img, W, H, STRIDE, 7, 5, &cfg), CCAL_E_NO_SOLUTION);
    cfg.asymmetric = 0;
    /* moved left until its first column is cut by the edge (centred on x = 0) */
    s.cam.t[0] = (ccal_real)((double)s.cam.t[0] - 0.7 * (159.5 - 3 * 0.025 * 300 / 0.7) / 300);
    render(&s, &rng);
    assert_status(ccal_circles_find(uv, &res, &ws, img, W, H, STRIDE, 7, 5, &cfg), CCAL_E_NO_SOLUTION);
    assert_int_equal(res.found, 30);
    /* one circle moved from the end of row 2 to before its start: 35
     * circles, not the pattern */
    s = make_scene(7, 5, 0, 0.1, 0.1, 0);
    s.hole = 2 * 7 + 6;
    s.left_row = 2;
    render(&s, &rng);
    assert_status(ccal_circles_find(uv, &res, &ws, img, W, H, STRIDE, 7, 5, &cfg), CCAL_E_NO_SOLUTION);
    assert_int_equal(res.found, 35);
    /* a fine checkerboard: more runs than the detector holds at every level */
    {
        int x, y;
        for (y = 0; y < H; y++) {
            for (x = 0; x < W; x++) {
                img[STRIDE * y + x] = (uint8_t)(((x / 2 + y / 2) % 2) ? 230 : 20);
            }
        }
        assert_status(ccal_circles_find(uv, &res, &ws, img, W, H, STRIDE, 7, 5, &cfg), CCAL_E_NO_SOLUTION);
        assert_int_equal(res.blobs, 0);
        /* four grey levels: the levels repeat, fewer are tried */
        for (y = 0; y < H; y++) {
            for (x = 0; x < W; x++) {
                img[STRIDE * y + x] = (uint8_t)(100 + (x * 7 + y * 13) % 4);
            }
        }
        assert_status(ccal_circles_find(uv, &res, &ws, img, W, H, STRIDE, 7, 5, &cfg), CCAL_E_NO_SOLUTION);
        assert_true(res.levels >= 2 && res.levels < 8);
    }
    /* no contrast: one level, no blobs */
    memset(img, 90, sizeof img);
    assert_status(ccal_circles_find(uv, &res, &ws, img, W, H, STRIDE, 7, 5, &cfg), CCAL_E_NO_SOLUTION);
    assert_int_equal(res.levels, 1);
    assert_int_equal(res.blobs, 0);
    assert_int_equal(res.found, 0);
    /* max_seeds caps the seeds per level */
    s = make_scene(7, 5, 0, 0.1, 0.1, 0);
    s.hole = 3;
    render(&s, &rng);
    cfg.max_seeds = 5;
    cfg.max_thresholds = 3;
    assert_status(ccal_circles_find(uv, &res, &ws, img, W, H, STRIDE, 7, 5, &cfg), CCAL_E_NO_SOLUTION);
    assert_int_equal(res.levels, 3);
    assert_int_equal(res.seeds, 15);
}

/* a 3 x 3 grid of discs (radius 4 px) drawn on white, its first column
 * centred on x = cx: found while the discs' boxes start 2 px in from the
 * frame's edge (x0 = 2), not when 1 px (a blob so near the edge may be a
 * circle cut by it) */
static int edge_grid(double cx)
{
    ccal_circles_cfg cfg;
    ccal_circles_result res;
    int x, y, i, j;
    memset(img, 7, sizeof img);
    for (y = 0; y < H; y++) {
        for (x = 0; x < W; x++) {
            int g = 230;
            for (i = 0; i < 3; i++) {
                for (j = 0; j < 3; j++) {
                    const double dx = x - (cx + 24 * j), dy = y - (100 + 24 * i);
                    g = dx * dx + dy * dy <= 16 ? 20 : g;
                }
            }
            img[STRIDE * y + x] = (uint8_t)g;
        }
    }
    memset(&cfg, 0, sizeof cfg);
    return ccal_circles_find(uv, &res, &ws, img, W, H, STRIDE, 3, 3, &cfg) == CCAL_OK;
}

static void test_edge_margin(void **state)
{
    (void)state;
    assert_true(edge_grid(6));  /* x0 = 2 */
    assert_false(edge_grid(5)); /* x0 = 1 */
}

static void test_bad_input(void **state)
{
    ccal_circles_cfg cfg;
    ccal_circles_result res;
    (void)state;
    memset(&cfg, 0, sizeof cfg);
    memset(img, 200, sizeof img);
    assert_status(ccal_circles_find(NULL, &res, &ws, img, W, H, W, 4, 4, &cfg), CCAL_E_INVALID);
    assert_int_equal(res.status, CCAL_E_INVALID);
    assert_status(ccal_circles_find(uv, &res, NULL, img, W, H, W, 4, 4, &cfg), CCAL_E_INVALID);
    assert_status(ccal_circles_find(uv, &res, &ws, NULL, W, H, W, 4, 4, &cfg), CCAL_E_INVALID);
    assert_status(ccal_circles_find(uv, NULL, &ws, img, 0, H, W, 4, 4, &cfg), CCAL_E_INVALID);
    assert_status(ccal_circles_find(uv, NULL, &ws, img, W, 0, W, 4, 4, &cfg), CCAL_E_INVALID);
    assert_status(ccal_circles_find(uv, NULL, &ws, img, 65536, 1, 65536, 4, 4, &cfg), CCAL_E_INVALID);
    assert_status(ccal_circles_find(uv, NULL, &ws, img, 1, 65536, 1, 4, 4, &cfg), CCAL_E_INVALID);
    assert_status(ccal_circles_find(uv, NULL, &ws, img, W, H, W - 1, 4, 4, &cfg), CCAL_E_INVALID);
    assert_status(ccal_circles_find(uv, NULL, &ws, img, W, H, W, 2, 4, &cfg), CCAL_E_INVALID);
    assert_status(ccal_circles_find(uv, NULL, &ws, img, W, H, W, 4, 2, &cfg), CCAL_E_INVALID);
    assert_status(ccal_circles_find(uv, NULL, &ws, img, W, H, W, 3, CCAL_DETECT_MAX_BLOBS / 3 + 1, &cfg),
                  CCAL_E_INVALID);
    assert_status(ccal_circles_find(uv, NULL, &ws, img, W, H, W, CCAL_DETECT_MAX_BLOBS / 3 + 1, 3, &cfg),
                  CCAL_E_INVALID);
    assert_status(ccal_circles_find(uv, NULL, &ws, img, W, H, W, 8, 9, &cfg), CCAL_E_INVALID); /* 72 > 64 */
    assert_status(ccal_circles_find(uv, NULL, &ws, img, W, H, W, 8, 8, &cfg), CCAL_E_NO_SOLUTION);
    cfg.asymmetric = 2;
    assert_status(ccal_circles_find(uv, NULL, &ws, img, W, H, W, 4, 4, &cfg), CCAL_E_INVALID);
    cfg.asymmetric = 0;
    cfg.bright = -1;
    assert_status(ccal_circles_find(uv, NULL, &ws, img, W, H, W, 4, 4, &cfg), CCAL_E_INVALID);
    cfg.bright = 0;
    cfg.threshold = 256;
    assert_status(ccal_circles_find(uv, NULL, &ws, img, W, H, W, 4, 4, &cfg), CCAL_E_INVALID);
    cfg.threshold = -1;
    assert_status(ccal_circles_find(uv, NULL, &ws, img, W, H, W, 4, 4, &cfg), CCAL_E_INVALID);
    cfg.threshold = 0;
    cfg.max_thresholds = 33;
    assert_status(ccal_circles_find(uv, NULL, &ws, img, W, H, W, 4, 4, &cfg), CCAL_E_INVALID);
    cfg.max_thresholds = -1;
    assert_status(ccal_circles_find(uv, NULL, &ws, img, W, H, W, 4, 4, &cfg), CCAL_E_INVALID);
    cfg.max_thresholds = 0;
    cfg.max_seeds = CCAL_DETECT_MAX_BLOBS + 1;
    assert_status(ccal_circles_find(uv, NULL, &ws, img, W, H, W, 4, 4, &cfg), CCAL_E_INVALID);
    cfg.max_seeds = -1;
    assert_status(ccal_circles_find(uv, NULL, &ws, img, W, H, W, 4, 4, &cfg), CCAL_E_INVALID);
    cfg.max_seeds = 0;
    cfg.min_roundness = (ccal_real)1.5;
    assert_status(ccal_circles_find(uv, NULL, &ws, img, W, H, W, 4, 4, &cfg), CCAL_E_INVALID);
    cfg.min_roundness = (ccal_real)-0.1;
    assert_status(ccal_circles_find(uv, NULL, &ws, img, W, H, W, 4, 4, &cfg), CCAL_E_INVALID);
    cfg.min_roundness = (ccal_real)NAN;
    assert_status(ccal_circles_find(uv, NULL, &ws, img, W, H, W, 4, 4, &cfg), CCAL_E_INVALID);
    cfg.min_roundness = 0;
    /* a 1 x 1 frame is valid: nothing in it */
    assert_status(ccal_circles_find(uv, &res, &ws, img, 1, 1, 1, 4, 4, NULL), CCAL_E_NO_SOLUTION);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_symmetric_views), cmocka_unit_test(test_asymmetric_views),
        cmocka_unit_test(test_bright),          cmocka_unit_test(test_levels),
        cmocka_unit_test(test_specks),          cmocka_unit_test(test_not_found),
        cmocka_unit_test(test_stray_blobs),     cmocka_unit_test(test_edge_margin),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
