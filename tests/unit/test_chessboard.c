/* SPDX-License-Identifier: MIT */
/* The chessboard detector on rendered frames of a known camera (320 x 240,
 * the Cortex-M4F's size): every corner found, in the stated order, within
 * a stated distance of its true projection -- sharp, blurred and noisy
 * under uneven light, through a barrel lens, turned half round; a board
 * drawn symmetric about every corner to the rounding -- and the
 * statuses of a board partly out of the frame, an empty frame, a board
 * that looks the same turned round, and bad input; the lattice's seed
 * test and growth on candidates placed by hand. */
#include <string.h>

#include "test_util.h"
#include "ccal/chessboard.h"
#include "ccal/camera.h"
#include "ccal/geom.h"
#include "ccal_chessboard_internal.h"
#include "ray_cast.h"

enum { W = 320, H = 240, MAXC = 9 * 6 };

static ccal_chessboard_ws ws;
static uint8_t img[H * W];
static uint8_t tmp[H * W];
static ccal_real uv[2 * MAXC], truth[2 * MAXC];

typedef struct scene {
    ccal_camera cam;
    int cols, rows;    /* inner corners */
    double sq;         /* square side (m) */
    double blur;       /* box blurs of 3 x 3 */
    double noise;      /* grey levels, sd */
    double light;      /* brightness falls from 1 to 1 - light across the frame */
} scene;

static ccal_camera base_camera(void)
{
    ccal_camera c;
    memset(&c, 0, sizeof c);
    c.cu = (ccal_real)159.5;
    c.cv = (ccal_real)119.5;
    c.f = (ccal_real)300;
    c.p = 1;
    c.width = W;
    c.height = H;
    return c;
}

/* renders the board (cols + 1) x (rows + 1) squares with a white margin of
 * one square on grey, 16 samples a pixel, then light, blur and noise;
 * truth[] the inner corners' projections in row-major board order */
/* what the ray of pixel (x, y) meets: square (qi, qj) as 1 + qi + 64 qj,
 * the margin 0, anything else -1 */
static int surface(const scene *s, const test_rays *rays, double x, double y)
{
    const double bw = (s->cols + 1) * s->sq, bh = (s->rows + 1) * s->sq;
    double X, Y;
    if (test_ray_z0(rays, x, y, &X, &Y) && X >= -s->sq && X < bw + s->sq && Y >= -s->sq && Y < bh + s->sq) {
        if (X >= 0 && X < bw && Y >= 0 && Y < bh) {
            return 1 + (int)floor(X / s->sq) + 64 * (int)floor(Y / s->sq);
        }
        return 0;
    }
    return -1;
}

/* its grey: square (0, 0) dark, the margin white, grey beyond */
static double surface_grey(int id)
{
    return id > 0 ? (((id - 1) % 64 + (id - 1) / 64) % 2 == 0 ? 25 : 235) : id == 0 ? 235 : 128;
}

static void render(const scene *s, test_rng *rng)
{
    static int16_t corner[(H + 1) * (W + 1)]; /* the surface at each pixel corner */
    test_rays rays;
    int x, y, i, j, k;
    assert_true(test_rays_init(&rays, &s->cam));
    for (y = 0; y <= H; y++) {
        for (x = 0; x <= W; x++) {
            corner[(W + 1) * y + x] = (int16_t)surface(s, &rays, x - 0.5, y - 0.5);
        }
    }
    for (y = 0; y < H; y++) {
        for (x = 0; x < W; x++) {
            const int16_t *c = corner + (W + 1) * y + x;
            double acc = 0;
            /* a pixel whose four corners see one square (squares are
             * convex) is that square's grey; any other gets 16 samples,
             * one in each sixteenth of the pixel along u and along v (an
             * edge along either axis is quantised to 1/16 px, not to 1/4
             * as on a 4 x 4 grid) */
            if (c[0] == c[1] && c[0] == c[W + 1] && c[0] == c[W + 2]) {
                acc = 16 * surface_grey(c[0]);
            } else {
                for (k = 0; k < 16; k++) {
                    const double ox = (k + 0.5) / 16 - 0.5, oy = ((5 * k + 3) % 16 + 0.5) / 16 - 0.5;
                    acc += surface_grey(surface(s, &rays, x + ox, y + oy));
                }
            }
            acc = acc / 16 * (1 - s->light * (double)x / W);
            tmp[W * y + x] = (uint8_t)(acc < 0 ? 0 : acc > 255 ? 255 : acc + 0.5);
        }
    }
    test_box_blur(tmp, img, W, W, H, (int)s->blur);
    test_image_noise(img, W, tmp, W, H, s->noise, &rng->s);
    for (j = 0; j < s->rows; j++) {
        for (i = 0; i < s->cols; i++) {
            ccal_real X[3];
            X[0] = (ccal_real)((i + 1) * s->sq);
            X[1] = (ccal_real)((j + 1) * s->sq);
            X[2] = 0;
            assert_status(ccal_camera_project(&s->cam, X, truth + 2 * (i + s->cols * j), NULL, NULL, NULL), CCAL_OK);
        }
    }
}

/* a board of cols x rows inner corners, 25 mm squares, its centre dist m
 * in front, turned by r (rad) */
static scene make_scene_at(int cols, int rows, double r0, double r1, double r2, double dist)
{
    scene s;
    ccal_real R[9];
    int k;
    memset(&s, 0, sizeof s);
    s.cam = base_camera();
    s.cols = cols;
    s.rows = rows;
    s.sq = 0.025;
    s.cam.r[0] = (ccal_real)r0;
    s.cam.r[1] = (ccal_real)r1;
    s.cam.r[2] = (ccal_real)r2;
    assert_status(ccal_rodrigues(R, NULL, s.cam.r), CCAL_OK);
    for (k = 0; k < 3; k++) { /* the board's centre at (0, 0, 0.6) */
        const double cx = 0.5 * (cols + 1) * s.sq, cy = 0.5 * (rows + 1) * s.sq;
        s.cam.t[k] = (ccal_real)((k == 2 ? dist : 0.0) - ((double)R[3 * k] * cx + (double)R[3 * k + 1] * cy));
    }
    return s;
}

/* the same 0.6 m away (squares of 7-12 px) */
static scene make_scene(int cols, int rows, double r0, double r1, double r2)
{
    return make_scene_at(cols, rows, r0, r1, r2, 0.6);
}

/* blurred twice, noise of 4 grey levels, the light falling by half */
static void make_hard(scene *s)
{
    s->blur = 2;
    s->noise = 4;
    s->light = 0.5;
}

/* a cheap lens's barrel distortion (k1 -0.35: corners 9 px in), a little
 * blur and noise */
static void make_lens(scene *s)
{
    s->cam.lens.model = CCAL_LENS_RADTAN;
    s->cam.lens.k[0] = (ccal_real)-0.35;
    s->cam.lens.k[1] = (ccal_real)0.1;
    s->noise = 2;
    s->blur = 1;
}

/* detects and returns the worst distance to the truth (px), -1 when not found */
static double detect_worst(const scene *s, ccal_chessboard_result *res)
{
    double worst = 0;
    int k;
    if (ccal_chessboard_find(uv, res, &ws, img, W, H, W, s->cols, s->rows, NULL) != CCAL_OK) {
        return -1;
    }
    for (k = 0; k < s->cols * s->rows; k++) {
        worst = fmax(worst, hypot((double)(uv[2 * k] - truth[2 * k]), (double)(uv[2 * k + 1] - truth[2 * k + 1])));
    }
    return worst;
}

static void test_sharp_views(void **state)
{
    /* the last one rolled by an eighth of a turn, the board's rows then
     * diagonal in the image */
    static const double turns[7][3] = {{0, 0, 0}, {0.35, 0, 0}, {0, -0.4, 0.2}, {0.3, 0.3, -0.5}, {-0.45, 0.2, 1.2},
                                       {0.2, -0.25, 3.0}, {0, 0, 0.7853981634}};
    test_rng rng = {1};
    int q;
    (void)state;
    for (q = 0; q < 7; q++) {
        scene s = make_scene(9, 6, turns[q][0], turns[q][1], turns[q][2]);
        ccal_chessboard_result res;
        double worst;
        render(&s, &rng);
        worst = detect_worst(&s, &res);
        print_message("view %d: worst %.3f px, %d candidates, pass %d\n", q, worst, res.candidates, res.pass);
        /* found, in the board's own order (corner 0 stays the board's
         * whatever the roll: the view turned by 3 rad too), each corner
         * within 0.25 px: the renderer's 1/16 px steps, and the edges of
         * the neighbouring squares inside the 11 px window, which under
         * perspective do not cancel (squares of 7-12 px here; seen 0.02
         * fronto-parallel, 0.18 at the worst slant; cv::cornerSubPix with
         * the same window, started at the truth, leaves 0.08-0.12 on the
         * first four of these frames, where ours leave 0.02-0.13) */
        assert_status(res.status, CCAL_OK);
        assert_true(worst >= 0 && worst < 0.25);
        assert_int_equal(res.symmetric, 0);
    }
}

static void test_hard_views(void **state)
{
    test_rng rng = {2};
    scene s = make_scene(9, 6, 0.3, -0.35, 0.15);
    ccal_chessboard_result res;
    double worst;
    (void)state;
    make_hard(&s);
    render(&s, &rng);
    worst = detect_worst(&s, &res);
    print_message("blur, noise, light: worst %.3f px\n", worst);
    assert_true(worst >= 0 && worst < 0.25);
    s = make_scene(9, 6, 0.2, 0.3, -0.1);
    make_lens(&s);
    render(&s, &rng);
    worst = detect_worst(&s, &res);
    print_message("barrel lens: worst %.3f px\n", worst);
    assert_true(worst >= 0 && worst < 0.15);
}

/* the worst distance (px) between the corners of a and b */
static double worst_apart(const ccal_real *a, const ccal_real *b, int n)
{
    double worst = 0;
    int k;
    for (k = 0; k < n; k++) {
        worst = fmax(worst, hypot((double)(a[2 * k] - b[2 * k]), (double)(a[2 * k + 1] - b[2 * k + 1])));
    }
    return worst;
}

static void test_coarse_pass(void **state)
{
    /* squares of 16-22 px (the board 0.34-0.36 m away): the coarse pass
     * finds the board -- sharp, slanted, rolled, blurred and noisy under
     * uneven light, through a barrel lens -- with the corners of the full
     * pass run alone to 0.005 px (both end in the same refinement, from
     * starts a pixel or two apart) */
    static const double views[6][5] = {{0, 0, 0, 0.34, 0},       {0.45, 0, 0, 0.34, 0},      {0, -0.5, 0.3, 0.36, 0},
                                       {0.3, 0.3, -0.6, 0.36, 0}, {0.3, -0.35, 0.15, 0.36, 1}, {0.2, 0.3, -0.1, 0.36, 2}};
    test_rng rng = {7};
    ccal_real full[2 * MAXC];
    int q;
    (void)state;
    for (q = 0; q < 6; q++) {
        scene s = make_scene_at(9, 6, views[q][0], views[q][1], views[q][2], views[q][3]);
        ccal_chessboard_result res, res2;
        double worst, apart;
        if (views[q][4] == 1) {
            make_hard(&s);
        } else if (views[q][4] == 2) {
            make_lens(&s);
        }
        render(&s, &rng);
        worst = detect_worst(&s, &res);
        print_message("coarse view %d: pass %d, worst %.3f px\n", q, res.pass, worst);
        assert_status(res.status, CCAL_OK);
        assert_int_equal(res.pass, 1);
        assert_true(worst >= 0 && worst < 0.25);
        assert_status(ccal_chessboard_find_passes_(full, &res2, &ws, img, W, H, W, 9, 6, NULL, 2), CCAL_OK);
        apart = worst_apart(uv, full, MAXC);
        print_message("  the full pass's corners within %.4f px\n", apart);
        assert_int_equal(res2.pass, 2);
        assert_true(apart < 0.005);
        /* the coarse pass alone finds the same */
        assert_status(ccal_chessboard_find_passes_(full, &res2, &ws, img, W, H, W, 9, 6, NULL, 1), CCAL_OK);
        assert_true(worst_apart(uv, full, MAXC) == 0);
    }
    /* a view whose full response has two maxima 2-3 px apart about some
     * corners (squares of about 17 px, slanted): the full pass alone finds
     * it, those merged */
    {
        scene s = make_scene_at(9, 6, 0, -0.5, 0.3, 0.42);
        ccal_chessboard_result res;
        render(&s, &rng);
        assert_status(ccal_chessboard_find_passes_(full, &res, &ws, img, W, H, W, 9, 6, NULL, 2), CCAL_OK);
    }
    /* squares of 12 px, fronto-parallel, are under twice the coarse ring's
     * radius, whose maxima there merge: the full pass finds them (the
     * coarse one does some slanted views of such squares: their growth
     * fills what the grid missed) */
    {
        scene s = make_scene(9, 6, 0, 0, 0);
        ccal_chessboard_result res;
        render(&s, &rng);
        assert_true(detect_worst(&s, &res) >= 0);
        assert_int_equal(res.pass, 2);
        assert_status(ccal_chessboard_find_passes_(full, &res, &ws, img, W, H, W, 9, 6, NULL, 1),
                      CCAL_E_NO_SOLUTION);
        assert_int_equal(res.pass, 0);
    }
}

static void test_strength_bars(void **state)
{
    /* beside the board (contrast 210), a column of low-contrast squares of
     * 20 px: at a fifth of the board's contrast its corners are under the
     * coarse pass's bar (a third of the middle of the board's) and over
     * the full pass's (a tenth); at a twentieth under both */
    static const int contrast[3] = {0, 42, 10};
    test_rng rng = {10};
    ccal_real c[2 * MAXC];
    int coarse[3], full[3], lvl;
    (void)state;
    for (lvl = 0; lvl < 3; lvl++) {
        scene s = make_scene_at(9, 6, 0, 0, 0, 0.34);
        ccal_chessboard_result res;
        int x, y;
        render(&s, &rng);
        for (y = 20; y < 220; y++) {
            for (x = 8; x < 56; x++) {
                const int dark = ((x - 8) / 20 + (y - 20) / 20) % 2;
                img[W * y + x] = (uint8_t)(128 + (dark ? -contrast[lvl] / 2 : contrast[lvl] / 2));
            }
        }
        assert_status(ccal_chessboard_find_passes_(c, &res, &ws, img, W, H, W, 9, 6, NULL, 1), CCAL_OK);
        coarse[lvl] = res.candidates;
        assert_status(ccal_chessboard_find_passes_(c, &res, &ws, img, W, H, W, 9, 6, NULL, 2), CCAL_OK);
        full[lvl] = res.candidates;
        print_message("contrast %d beside the board: %d candidates in the coarse pass, %d in the full\n",
                      contrast[lvl], coarse[lvl], full[lvl]);
    }
    assert_int_equal(coarse[1], coarse[0]);
    assert_int_equal(coarse[2], coarse[0]);
    assert_true(full[1] >= full[0] + 8); /* the column's 8 corners, and its rim's */
    assert_int_equal(full[2], full[0]);
}

static void test_refine_start(void **state)
{
    /* the refinement ends where it ends whatever its start: from every
     * pixel within 2 px of each corner the results agree to 0.004 px with
     * the 11 px window (0.015 with the 7 px one), the steps stopped under
     * 0.01 px and the rest extrapolated; from the truth a step's
     * stopping alone leaves up to 0.01 */
    test_rng rng = {8};
    scene s = make_scene_at(9, 6, 0.3, -0.3, 0.2, 0.4);
    static const struct {
        int win;
        double tol;
    } wins[2] = {{5, 0.004}, {3, 0.015}};
    int w, k;
    (void)state;
    s.blur = 1;
    s.noise = 2;
    render(&s, &rng);
    for (w = 0; w < 2; w++) {
        double spread = 0;
        for (k = 0; k < MAXC; k += 5) {
            double lo_u = 1e9, hi_u = -1e9, lo_v = 1e9, hi_v = -1e9;
            int dx, dy;
            for (dy = -2; dy <= 2; dy++) {
                for (dx = -2; dx <= 2; dx++) {
                    ccal_real u = (ccal_real)floor((double)truth[2 * k] + 0.5) + (ccal_real)dx;
                    ccal_real v = (ccal_real)floor((double)truth[2 * k + 1] + 0.5) + (ccal_real)dy;
                    assert_int_equal(ccal_chessboard_refine_(&u, &v, &ws, img, W, H, W, wins[w].win), 1);
                    lo_u = fmin(lo_u, (double)u);
                    hi_u = fmax(hi_u, (double)u);
                    lo_v = fmin(lo_v, (double)v);
                    hi_v = fmax(hi_v, (double)v);
                }
            }
            spread = fmax(spread, fmax(hi_u - lo_u, hi_v - lo_v));
        }
        print_message("refinement, win %d: results from 25 starts within %.4f px\n", wins[w].win, spread);
        assert_true(spread < wins[w].tol);
    }
    /* a start 4 px from a corner along both axes with the 5 px window:
     * the estimate moves to the corner, 5.7 px away, out of the window
     * along one axis at least, and fails */
    {
        ccal_real u = (ccal_real)floor((double)truth[2 * 20] + 0.5) + 4;
        ccal_real v = (ccal_real)floor((double)truth[2 * 20 + 1] + 0.5) + 4;
        ccal_real u2 = u, v2 = v;
        assert_int_equal(ccal_chessboard_refine_(&u2, &v2, &ws, img, W, H, W, 9), 1);
        assert_true(hypot((double)u2 - (double)truth[40], (double)v2 - (double)truth[41]) < 0.2);
        assert_int_equal(ccal_chessboard_refine_(&u, &v, &ws, img, W, H, W, 2), 0);
        /* and along each axis alone */
        u = (ccal_real)floor((double)truth[2 * 20] + 0.5) + 4;
        v = (ccal_real)floor((double)truth[2 * 20 + 1] + 0.5);
        assert_int_equal(ccal_chessboard_refine_(&u, &v, &ws, img, W, H, W, 2), 0);
        u = (ccal_real)floor((double)truth[2 * 20] + 0.5);
        v = (ccal_real)floor((double)truth[2 * 20 + 1] + 0.5) + 4;
        assert_int_equal(ccal_chessboard_refine_(&u, &v, &ws, img, W, H, W, 2), 0);
    }
    /* a start whose window leaves the frame at any edge, or a start in a
     * flat field (a singular system), fails */
    {
        static const ccal_real at[4][2] = {{5, 100}, {100, 5}, {W - 7, 100}, {100, H - 7}};
        ccal_real u, v;
        int e;
        for (e = 0; e < 4; e++) {
            u = at[e][0];
            v = at[e][1];
            assert_int_equal(ccal_chessboard_refine_(&u, &v, &ws, img, W, H, W, 5), 0);
        }
        memset(img, 90, sizeof img);
        u = 100;
        v = 100;
        assert_int_equal(ccal_chessboard_refine_(&u, &v, &ws, img, W, H, W, 5), 0);
    }
}

static void test_not_found(void **state)
{
    test_rng rng = {3};
    scene s = make_scene(9, 6, 0.1, 0.1, 0);
    ccal_chessboard_result res;
    (void)state;
    /* a column of corners out of the frame */
    s.cam.t[0] += (ccal_real)0.24;
    render(&s, &rng);
    assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, 9, 6, NULL), CCAL_E_NO_SOLUTION);
    print_message("partly visible: %d corners in the lattice\n", res.found);
    assert_true(res.found >= 30 && res.found < 54);
    /* the right board asked for the wrong size: too large, or too small
     * (two windows of 8 x 6 in it, alike: which one is not known) */
    s = make_scene(9, 6, 0.1, 0.1, 0);
    render(&s, &rng);
    assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, 8, 6, NULL), CCAL_E_NO_SOLUTION);
    assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, 10, 6, NULL), CCAL_E_NO_SOLUTION);
    /* a board one column or row larger than asked, the light falling across
     * the frame so that the strongest corner (the first seed) lies at one
     * end of it, the board turned four ways: the lattice grown from an end
     * spans the whole board (cols - 1 cells), so the two windows are
     * alike and the board is refused whichever end the seed is at */
    {
        int q;
        for (q = 0; q < 4; q++) {
            s = make_scene(9, 6, 0.1, 0.1, q * PI_D / 2);
            s.light = 0.6;
            render(&s, &rng);
            assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, 9, 6, NULL), CCAL_OK);
            assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, 8, 6, NULL), CCAL_E_NO_SOLUTION);
            assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, 9, 5, NULL), CCAL_E_NO_SOLUTION);
        }
    }
    /* the board shifted right until its last column lies 6.5 px from the
     * frame's edge: the full pass's lattice holds it (the response's ring
     * fits), but those corners' refinement window does not: refused */
    {
        double right = 0;
        int x, y, k, dx;
        s = make_scene(9, 6, 0, 0, 0);
        render(&s, &rng);
        for (k = 0; k < MAXC; k++) {
            right = fmax(right, (double)truth[2 * k]);
        }
        dx = (int)floor(W - 6.5 - right + 0.5);
        memcpy(tmp, img, sizeof tmp);
        for (y = 0; y < H; y++) {
            for (x = 0; x < W; x++) {
                img[W * y + x] = x - dx >= 0 && x - dx < W ? tmp[W * y + x - dx] : 235;
            }
        }
        assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, 9, 6, NULL), CCAL_E_NO_SOLUTION);
        print_message("board at the edge: a lattice of %d\n", res.found);
        assert_true(res.found >= MAXC);
        /* a frame 4 rings wide (20 px): the coarse pass does not fit */
        assert_status(ccal_chessboard_find(uv, &res, &ws, img, 4 * CCAL_CHESSBOARD_RADIUS, H, W, 9, 6, NULL),
                      CCAL_E_NO_SOLUTION);
        assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, 4 * CCAL_CHESSBOARD_RADIUS, W, 9, 6, NULL),
                      CCAL_E_NO_SOLUTION);
    }
    /* frames of 20-31 px a side, each in a buffer of exactly its size (the
     * sanitizer builds see any read past it), cut from the board: too
     * small for a board, and no pass reads outside them */
    {
        int w, h;
        for (w = 4 * CCAL_CHESSBOARD_RADIUS; w < 32; w++) {
            for (h = 4 * CCAL_CHESSBOARD_RADIUS; h < 32; h++) {
                uint8_t *small = (uint8_t *)test_malloc((size_t)(w * h));
                int y;
                for (y = 0; y < h; y++) {
                    memcpy(small + w * y, img + W * (100 + y) + 150, (size_t)w);
                }
                assert_status(ccal_chessboard_find(uv, &res, &ws, small, w, h, w, 3, 3, NULL), CCAL_E_NO_SOLUTION);
                test_free(small);
            }
        }
    }
    /* an empty frame */
    memset(img, 128, sizeof img);
    assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, 9, 6, NULL), CCAL_E_NO_SOLUTION);
    assert_int_equal(res.candidates, 0);
    /* a frame of noise: more saddles than the list holds (the strongest kept) */
    {
        int k;
        for (k = 0; k < W * H; k++) {
            const double g = 128 + 60 * test_gauss(&rng);
            img[k] = (uint8_t)(g < 0 ? 0 : g > 255 ? 255 : g);
        }
        assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, 9, 6, NULL), CCAL_E_NO_SOLUTION);
        assert_true(res.candidates <= CCAL_CHESSBOARD_MAX_CAND);
    }
    /* one inner corner (a 2 x 2 board) asked as 9 x 6: too few candidates for a seed */
    s = make_scene(1, 1, 0.1, 0.1, 0);
    render(&s, &rng);
    assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, 9, 6, NULL), CCAL_E_NO_SOLUTION);
    assert_int_equal(res.found, 0);
}

static void test_symmetric_and_strides(void **state)
{
    test_rng rng = {4};
    scene s = make_scene(8, 6, 0.2, -0.2, 0.3);
    ccal_chessboard_result res;
    double worst;
    static uint8_t wide[H * (W + 13)];
    int y, k;
    (void)state;
    /* 9 x 7 squares: the same turned half round */
    render(&s, &rng);
    assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, 8, 6, NULL), CCAL_OK);
    assert_int_equal(res.symmetric, 1);
    /* a stride wider than the rows gives the same corners */
    s = make_scene(9, 6, 0.2, -0.2, 0.3);
    render(&s, &rng);
    worst = detect_worst(&s, &res);
    assert_true(worst >= 0);
    for (y = 0; y < H; y++) {
        memcpy(wide + (size_t)y * (W + 13), img + (size_t)y * W, W);
        memset(wide + (size_t)y * (W + 13) + W, 255, 13);
    }
    memcpy(truth, uv, sizeof uv);
    assert_status(ccal_chessboard_find(uv, &res, &ws, wide, W, H, W + 13, 9, 6, NULL), CCAL_OK);
    for (k = 0; k < 2 * 54; k++) {
        assert_true(uv[k] == truth[k]);
    }
    /* so does a workspace full of garbage (all bytes 0x5a, or 0xff) */
    for (y = 0; y < 2; y++) {
        memset(&ws, y ? 0xff : 0x5a, sizeof ws);
        assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, 9, 6, NULL), CCAL_OK);
        for (k = 0; k < 2 * 54; k++) {
            assert_true(uv[k] == truth[k]);
        }
    }
}

/* An axis-aligned board of 20 px squares drawn in two grey levels, every
 * corner on the pixel grid's boundaries (at x.5, y.5): the frame about each
 * corner is the same turned half round, so the refinement's condition is
 * met exactly at the corner (the window, its weights and the bilinear
 * resampling are all symmetric there) and nowhere else near. Every corner
 * must come back to within the iteration's rounding (seen: 2e-6 px in
 * double, 0 in float; the bounds, 1e-4 and 1e-3 px, are far below the
 * 1/16 px the rendered frames' truth rests on, and above float's rounding
 * of the resampled window, about 255 x 6e-8 grey levels over a 210-level
 * edge). */
static void test_exact_corners(void **state)
{
    enum { S = 20, COLS = 7, ROWS = 5 };
    const double ox = 70.5, oy = 60.5; /* the first inner corner */
    ccal_chessboard_result res;
    double worst = 0;
    int x, y, k;
    (void)state;
    for (y = 0; y < H; y++) {
        for (x = 0; x < W; x++) {
            const double bx = (x - (ox - S)) / S, by = (y - (oy - S)) / S;
            int g = 235;
            if (bx >= 0 && bx < COLS + 1 && by >= 0 && by < ROWS + 1) {
                g = (((int)floor(bx) + (int)floor(by)) % 2 == 0) ? 25 : 235;
            }
            img[W * y + x] = (uint8_t)g;
        }
    }
    assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, COLS, ROWS, NULL), CCAL_OK);
    for (k = 0; k < COLS * ROWS; k++) {
        /* the nearest lattice point (the order is tested elsewhere) */
        const double i = floor(((double)uv[2 * k] - ox) / S + 0.5), j = floor(((double)uv[2 * k + 1] - oy) / S + 0.5);
        assert_in_range((long)i, 0, COLS - 1);
        assert_in_range((long)j, 0, ROWS - 1);
        worst = fmax(worst, hypot((double)uv[2 * k] - (ox + S * i), (double)uv[2 * k + 1] - (oy + S * j)));
    }
    print_message("exact corners: worst %.2g px\n", worst);
    assert_true(worst < TOL(1e-4, 1e-3));
    {
        /* cfg.min_response keeps a candidate whose response equals it: the
         * documented response (5 SR - 5 DR - |5 sum ring - 16 sum cross|,
         * the ring's 16 samples a sixteenth of a turn apart at radius 5,
         * rounded to whole pixels), computed here at each corner's saddle
         * pixel (of the four about a corner on pixel boundaries, which
         * respond alike, the one up and left is the 3 x 3 maximum); the
         * weakest decides whether the board is found */
        static const int ring[16][2] = {{5, 0},  {5, 2},   {4, 4},   {2, 5},   {0, 5},  {-2, 5}, {-4, 4}, {-5, 2},
                                        {-5, 0}, {-5, -2}, {-4, -4}, {-2, -5}, {0, -5}, {2, -5}, {4, -4}, {5, -2}};
        ccal_chessboard_cfg cfg;
        long weakest = -1;
        int i, j, n;
        for (j = 0; j < ROWS; j++) {
            for (i = 0; i < COLS; i++) {
                const int px = (int)floor(ox) + S * i, py = (int)floor(oy) + S * j;
                long I[16], sum = 0, sr = 0, dr = 0, cross, mr, resp;
                for (n = 0; n < 16; n++) {
                    I[n] = img[W * (py + ring[n][1]) + px + ring[n][0]];
                    sum += I[n];
                }
                for (n = 0; n < 4; n++) {
                    sr += labs(I[n] + I[n + 8] - I[n + 4] - I[n + 12]);
                }
                for (n = 0; n < 8; n++) {
                    dr += labs(I[n] - I[n + 8]);
                }
                cross = (long)img[W * py + px] + img[W * py + px - 1] + img[W * py + px + 1] +
                        img[W * (py - 1) + px] + img[W * (py + 1) + px];
                mr = labs(5 * sum - 16 * cross);
                resp = 5 * sr - 5 * dr - mr;
                weakest = (weakest < 0 || resp < weakest) ? resp : weakest;
            }
        }
        print_message("exact corners: the weakest response %ld\n", weakest);
        assert_true(weakest > 0 && weakest < INT32_MAX);
        memset(&cfg, 0, sizeof cfg);
        cfg.min_response = (int32_t)weakest;
        assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, COLS, ROWS, &cfg), CCAL_OK);
        cfg.min_response = (int32_t)weakest + 1;
        assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, COLS, ROWS, &cfg), CCAL_E_NO_SOLUTION);
    }
}

/* ws holds the n candidates (u, v) pairs of c, the workspace filled with
 * 0x5a bytes first (a caller's workspace holds anything: nothing may be
 * read that the detector did not write) */
static void set_cands(const double *c, int n)
{
    int k;
    memset(&ws, 0x5a, sizeof ws);
    ws.n = n;
    for (k = 0; k < n; k++) {
        ws.cand[k].u = (ccal_real)c[2 * k];
        ws.cand[k].v = (ccal_real)c[2 * k + 1];
        ws.cand[k].score = 1000 - k;
    }
}

/* The seed's two steps must be more than 30 degrees apart, strictly: a
 * seed at (0, 0) with pairs +-(x, y) and +-(4, 0), where x and y (near
 * sqrt 3 and 1) are searched so that the detector's own arithmetic meets
 * sin^2 = 1/4 exactly (cr^2 = 16 fl(y^2) against l0 l1 / 4 = 4 fl(x^2 +
 * y^2), all in powers of two but the one sum), is refused, and x a
 * rounding less is taken. */
static void test_seed_angle_boundary(void **state)
{
    ccal_real st[2][2];
    ccal_real x = 0, y = 0;
    int a, b, found = 0;
    (void)state;
    for (a = -64; a <= 64 && !found; a++) {
        for (b = -64; b <= 64 && !found; b++) {
            volatile ccal_real yy = (ccal_real)1 + (ccal_real)a * (ccal_real)EPS;
            volatile ccal_real xx = (ccal_real)sqrt(3.0) * yy + (ccal_real)b * (ccal_real)EPS;
            volatile ccal_real y2 = yy * yy, x2 = xx * xx, l0 = x2 + y2;
            if ((ccal_real)16 * y2 == (ccal_real)4 * l0) {
                x = xx;
                y = yy;
                found = 1;
            }
        }
    }
    assert_true(found);
    {
        const double c[10] = {0, 0, (double)x, (double)y, -(double)x, -(double)y, 4, 0, -4, 0};
        set_cands(c, 5);
        assert_int_equal(ccal_chessboard_seed_steps_(&ws, 0, st), 0);
    }
    {
        volatile ccal_real xs = x - x * (ccal_real)EPS; /* l0 a little smaller: sin^2 above 1/4 */
        const double c[10] = {0, 0, (double)xs, (double)y, -(double)xs, -(double)y, 4, 0, -4, 0};
        set_cands(c, 5);
        assert_int_equal(ccal_chessboard_seed_steps_(&ws, 0, st), 1);
        assert_true(st[0][0] == xs && st[0][1] == y && st[1][0] == 4 && st[1][1] == 0);
    }
}

/* Growth on exact lattices (candidate 0 the seed at cell (0, 0), as in use:
 * the first seed is the strongest candidate), the workspace's queue full
 * of garbage beforehand (set_cands). */
static void test_lattice_growth(void **state)
{
    double c[2 * 40];
    ccal_real st[2][2] = {{10, 0}, {0, 10}};
    int i, j, k, n;
    (void)state;
    /* a 9 x 3 grid of 10 px, grown at most 3 cells each way: the cells
     * at exactly -3 and 3 are taken, those at -4 and 4 not */
    n = 1;
    c[0] = 0;
    c[1] = 0;
    for (i = -4; i <= 4; i++) {
        for (j = -1; j <= 1; j++) {
            if (i != 0 || j != 0) {
                c[2 * n] = 10 * i;
                c[2 * n + 1] = 10 * j;
                n++;
            }
        }
    }
    set_cands(c, n);
    assert_int_equal(ccal_chessboard_grow_(&ws, 0, st, 3), 7 * 3);
    for (k = 0; k < n; k++) {
        const int ci = (int)(c[2 * k] / 10), cj = (int)(c[2 * k + 1] / 10);
        if (ci < -3 || ci > 3) {
            assert_int_equal(ws.cand[k].gi, INT16_MIN);
        } else {
            assert_int_equal(ws.cand[k].gi, ci);
            assert_int_equal(ws.cand[k].gj, cj);
        }
    }
    /* two candidates at the same distance (1 px) from the prediction of
     * cell (1, 0): the earlier (the stronger) takes it, the other stays out */
    {
        const double t[20] = {0, 0, 10, 1, 10, -1, -10, 0, 0, 10, 0, -10, 10, 10, -10, 10, 10, -10, -10, -10};
        const double m[20] = {0, 0, 10, -1, 10, 1, -10, 0, 0, 10, 0, -10, 10, 10, -10, 10, 10, -10, -10, -10};
        set_cands(t, 10);
        assert_int_equal(ccal_chessboard_grow_(&ws, 0, st, 3), 9);
        assert_int_equal(ws.cand[1].gi, 1);
        assert_int_equal(ws.cand[1].gj, 0);
        assert_int_equal(ws.cand[2].gi, INT16_MIN);
        /* the same mirrored (the search meets the two in the other order) */
        set_cands(m, 10);
        assert_int_equal(ccal_chessboard_grow_(&ws, 0, st, 3), 9);
        assert_int_equal(ws.cand[1].gi, 1);
        assert_int_equal(ws.cand[1].gj, 0);
        assert_int_equal(ws.cand[2].gi, INT16_MIN);
    }
    /* the step towards a cell comes from the node behind, else from a
     * neighbour across that has its own step -- here the seed itself,
     * candidate 0 -- and only then from the seed's steps: on a grid of 2
     * columns and 3 rows whose cell (1, 1) lies 3 px off, with the seed's
     * steps given 20 % short, (1, 1) is predicted within reach (0.4
     * steps) from (1, 0) and from (0, 1) by the steps across the seed,
     * but from neither by the seed's own */
    {
        const double t[12] = {0, 0, 10, 0, 0, 10, 0, -10, 10, 13, 10, -10};
        ccal_real sh[2][2] = {{8, 0}, {0, 8}};
        set_cands(t, 6);
        assert_int_equal(ccal_chessboard_grow_(&ws, 0, sh, 3), 6);
        assert_int_equal(ws.cand[4].gi, 1);
        assert_int_equal(ws.cand[4].gj, 1);
    }
}

static void test_lattice_hash_and_reach(void **state)
{
    ccal_real st[2][2] = {{10, 0}, {0, 10}};
    double c[2 * 13], x = 0, step = 10;
    int k;
    (void)state;
    /* 1024 cells in the 2048-slot table, two rows of 512: cells that hash
     * alike share probes, and each is still found, an absent one not */
    memset(&ws, 0x5a, sizeof ws);
    memset(ws.cell, 0xff, sizeof ws.cell);
    ws.n = CCAL_CHESSBOARD_MAX_CAND;
    for (k = 0; k < CCAL_CHESSBOARD_MAX_CAND; k++) {
        ccal_chessboard_take_(&ws, k, k / 512, k % 512 - 256);
    }
    for (k = 0; k < CCAL_CHESSBOARD_MAX_CAND; k++) {
        assert_int_equal(ccal_chessboard_at_(&ws, k / 512, k % 512 - 256), k);
    }
    assert_int_equal(ccal_chessboard_at_(&ws, 2, 0), -1);
    assert_int_equal(ccal_chessboard_at_(&ws, 0, 300), -1);
    /* a row whose steps grow by a quarter a cell (within the growth's 0.4
     * steps of each prediction): taken to its end, 12 cells on; beyond it
     * the reach (0.4 of a 116 px step) spans more buckets of the seed's
     * step than the search visits one by one, so it looks at every
     * candidate */
    for (k = 0; k < 13; k++) {
        c[2 * k] = x;
        c[2 * k + 1] = 0;
        x += step;
        step *= 1.25;
    }
    set_cands(c, 13);
    assert_int_equal(ccal_chessboard_grow_(&ws, 0, st, 13), 13);
    for (k = 0; k < 13; k++) {
        assert_int_equal(ws.cand[k].gi, k);
        assert_int_equal(ws.cand[k].gj, 0);
    }
    /* the same down a column */
    for (k = 0; k < 13; k++) {
        c[2 * k + 1] = c[2 * k];
        c[2 * k] = 0;
    }
    set_cands(c, 13);
    assert_int_equal(ccal_chessboard_grow_(&ws, 0, st, 13), 13);
    for (k = 0; k < 13; k++) {
        assert_int_equal(ws.cand[k].gi, 0);
        assert_int_equal(ws.cand[k].gj, k);
    }
}

static void test_lattice_fill(void **state)
{
    /* the coarse pass's second growth on a rendered board whose candidates
     * (the true corners rounded) lack corner 22: filled from the response
     * there, within 1 px of the truth; refused when the candidates are
     * full; the plain growth leaves the hole */
    test_rng rng = {9};
    scene s = make_scene_at(9, 6, 0, 0, 0, 0.36);
    double c[2 * MAXC];
    ccal_real st[2][2];
    int k, n = 0, seed = 0;
    (void)state;
    render(&s, &rng);
    for (k = 0; k < MAXC; k++) {
        if (k != 22) {
            seed = k == 31 ? n : seed;
            c[2 * n] = floor((double)truth[2 * k] + 0.5);
            c[2 * n + 1] = floor((double)truth[2 * k + 1] + 0.5);
            n++;
        }
    }
    st[0][0] = truth[2 * 32] - truth[2 * 31];
    st[0][1] = truth[2 * 32 + 1] - truth[2 * 31 + 1];
    st[1][0] = truth[2 * 40] - truth[2 * 31];
    st[1][1] = truth[2 * 40 + 1] - truth[2 * 31 + 1];
    set_cands(c, n);
    assert_int_equal(ccal_chessboard_grow_(&ws, seed, st, 9), MAXC - 1);
    set_cands(c, n);
    assert_int_equal(ccal_chessboard_grow_fill_(&ws, seed, st, 9, img, W, H, W, 64), MAXC);
    assert_int_equal(ws.n, n + 1);
    assert_true(hypot((double)ws.cand[n].u - (double)truth[44], (double)ws.cand[n].v - (double)truth[45]) < 1);
    assert_int_equal(ws.cand[n].gi - ws.cand[seed].gi, 22 % 9 - 31 % 9);
    assert_int_equal(ws.cand[n].gj - ws.cand[seed].gj, 22 / 9 - 31 / 9);
    /* corner 22's candidate back, 2.5 px off the truth, and the seed corner
     * 21 with a step to 22 put 6.5 px off the other way: the seed's first
     * prediction (the cell right of it) misses the candidate (9 px, the
     * reach 0.4 steps or 8.5 px), so the fill finds the corner there and
     * moves that candidate to it; the plain growth takes the candidate
     * where it lies, from a neighbour's prediction later */
    {
        double c2[2 * MAXC], e[2], l;
        int m = 0, c22 = -1, s21 = -1;
        ccal_real sp[2][2];
        sp[0][0] = truth[2 * 22] - truth[2 * 21];
        sp[0][1] = truth[2 * 22 + 1] - truth[2 * 21 + 1];
        sp[1][0] = truth[2 * 30] - truth[2 * 21];
        sp[1][1] = truth[2 * 30 + 1] - truth[2 * 21 + 1];
        l = hypot((double)sp[0][0], (double)sp[0][1]);
        e[0] = (double)sp[0][1] / l; /* across the step */
        e[1] = -(double)sp[0][0] / l;
        sp[0][0] += (ccal_real)(6.5 * e[0]);
        sp[0][1] += (ccal_real)(6.5 * e[1]);
        for (k = 0; k < MAXC; k++) {
            c2[2 * m] = k == 21 ? (double)truth[2 * k] : floor((double)truth[2 * k] + 0.5);
            c2[2 * m + 1] = k == 21 ? (double)truth[2 * k + 1] : floor((double)truth[2 * k + 1] + 0.5);
            if (k == 22) {
                c2[2 * m] = (double)truth[2 * k] - 2.5 * e[0];
                c2[2 * m + 1] = (double)truth[2 * k + 1] - 2.5 * e[1];
                c22 = m;
            }
            s21 = k == 21 ? m : s21;
            m++;
        }
        set_cands(c2, m);
        assert_int_equal(ccal_chessboard_grow_(&ws, s21, sp, 9), MAXC);
        assert_true(ws.cand[c22].u == (ccal_real)c2[2 * c22] && ws.cand[c22].v == (ccal_real)c2[2 * c22 + 1]);
        set_cands(c2, m);
        assert_int_equal(ccal_chessboard_grow_fill_(&ws, s21, sp, 9, img, W, H, W, 64), MAXC);
        assert_int_equal(ws.n, m);
        assert_true(hypot((double)ws.cand[c22].u - (double)truth[44], (double)ws.cand[c22].v - (double)truth[45]) < 1);
        assert_int_equal(ws.cand[c22].gi - ws.cand[s21].gi, 1);
        assert_int_equal(ws.cand[c22].gj - ws.cand[s21].gj, 0);
    }
    set_cands(c, n);
    for (k = n; k < CCAL_CHESSBOARD_MAX_CAND; k++) { /* the rest full, far away */
        ws.cand[k].u = (ccal_real)(-1000 - k);
        ws.cand[k].v = (ccal_real)-1000;
        ws.cand[k].score = 1;
    }
    ws.n = CCAL_CHESSBOARD_MAX_CAND;
    assert_int_equal(ccal_chessboard_grow_fill_(&ws, seed, st, 9, img, W, H, W, 64), MAXC - 1);
    /* a prediction whose search would leave the response's domain (each
     * edge of the frame): not filled */
    {
        static const double edge[4][4] = {{28, 100, -10, 0}, {100, 28, 0, -10}, {W - 29, 100, 10, 0},
                                          {100, H - 29, 0, 10}};
        int e;
        for (e = 0; e < 4; e++) {
            const double t[4] = {edge[e][0], edge[e][1], edge[e][0] + edge[e][2], edge[e][1] + edge[e][3]};
            ccal_real se[2][2];
            se[0][0] = (ccal_real)edge[e][2];
            se[0][1] = (ccal_real)edge[e][3];
            se[1][0] = (ccal_real)-edge[e][3];
            se[1][1] = (ccal_real)edge[e][2];
            set_cands(t, 2);
            assert_int_equal(ccal_chessboard_grow_fill_(&ws, 0, se, 9, img, W, H, W, 1), 2);
            assert_int_equal(ws.n, 2);
        }
    }
}

static void test_bad_input(void **state)
{
    ccal_chessboard_result res;
    ccal_chessboard_cfg cfg;
    (void)state;
    memset(&cfg, 0, sizeof cfg);
    assert_status(ccal_chessboard_find(NULL, &res, &ws, img, W, H, W, 9, 6, NULL), CCAL_E_INVALID);
    assert_status(res.status, CCAL_E_INVALID);
    assert_status(ccal_chessboard_find(uv, &res, NULL, img, W, H, W, 9, 6, NULL), CCAL_E_INVALID);
    assert_status(ccal_chessboard_find(uv, &res, &ws, NULL, W, H, W, 9, 6, NULL), CCAL_E_INVALID);
    assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W - 1, 9, 6, NULL), CCAL_E_INVALID);
    assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, 1, 6, NULL), CCAL_E_INVALID);
    /* a seed needs a corner with neighbours on all four sides: 3 x 3 at least */
    assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, 2, 6, NULL), CCAL_E_INVALID);
    assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, 6, 2, NULL), CCAL_E_INVALID);
    assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, 30, 30, NULL), CCAL_E_INVALID);
    assert_status(ccal_chessboard_find(uv, &res, &ws, img, 19, H, 19, 9, 6, NULL), CCAL_E_INVALID);
    assert_status(ccal_chessboard_find(uv, &res, &ws, img, CCAL_CHESSBOARD_MAX_WIDTH + 1, 1, CCAL_CHESSBOARD_MAX_WIDTH + 1, 9, 6, NULL),
                  CCAL_E_INVALID);
    cfg.win = 16;
    assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, 9, 6, &cfg), CCAL_E_INVALID);
    cfg.win = 0;
    cfg.min_response = -1;
    assert_status(ccal_chessboard_find(uv, &res, &ws, img, W, H, W, 9, 6, &cfg), CCAL_E_INVALID);
    /* res may be NULL */
    assert_status(ccal_chessboard_find(uv, NULL, &ws, img, W, H, W, 1, 6, NULL), CCAL_E_INVALID);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sharp_views),
        cmocka_unit_test(test_hard_views),
        cmocka_unit_test(test_coarse_pass),
        cmocka_unit_test(test_strength_bars),
        cmocka_unit_test(test_refine_start),
        cmocka_unit_test(test_not_found),
        cmocka_unit_test(test_symmetric_and_strides),
        cmocka_unit_test(test_exact_corners),
        cmocka_unit_test(test_seed_angle_boundary),
        cmocka_unit_test(test_lattice_growth),
        cmocka_unit_test(test_lattice_hash_and_reach),
        cmocka_unit_test(test_lattice_fill),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests_name("chessboard", tests, NULL, NULL);
}
