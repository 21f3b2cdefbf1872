/* SPDX-License-Identifier: MIT */
/* Marker detection on frames rendered here (discs of known sub-pixel
 * centres, soft edges, Gaussian noise, fixed seed) and correspondence. */
#include <string.h>

#include "test_util.h"
#include "ccal/detect.h"

#define W 320
#define H 240

static uint8_t img[H * W];
static ccal_detect_ws ws;

typedef struct disc {
    double x, y, rx, ry;
} disc;

/* Background bg, discs of brightness bg + amp with a soft edge 1.5 px wide,
 * 4 x 4 supersampling, then Gaussian noise sigma (grey levels), rounded. */
static void render(const disc *d, int n, double bg, double amp, double sigma, test_rng *rng)
{
    int x, y, k, sx, sy;
    for (y = 0; y < H; y++) {
        for (x = 0; x < W; x++) {
            double v = 0;
            int near = 0;
            for (k = 0; k < n; k++) { /* supersample only next to a disc */
                double reach = (d[k].rx > d[k].ry ? d[k].rx : d[k].ry) + 2;
                near |= fabs(x - d[k].x) < reach && fabs(y - d[k].y) < reach;
            }
            for (sy = 0; near && sy < 4; sy++) {
                for (sx = 0; sx < 4; sx++) {
                    double px = x - 0.375 + 0.25 * sx, py = y - 0.375 + 0.25 * sy, cover = 0;
                    for (k = 0; k < n; k++) {
                        double dx = (px - d[k].x) / d[k].rx, dy = (py - d[k].y) / d[k].ry;
                        double r = sqrt(dx * dx + dy * dy) * d[k].rx; /* distance in px (for rx = ry) */
                        double c = (d[k].rx + 0.75 - r) / 1.5;
                        c = c < 0 ? 0 : (c > 1 ? 1 : c);
                        cover = c > cover ? c : cover;
                    }
                    v += cover;
                }
            }
            v = bg + amp * v / 16.0 + (sigma > 0 ? sigma * test_gauss(rng) : 0);
            v = floor(v + 0.5);
            img[W * y + x] = (uint8_t)(v < 0 ? 0 : (v > 255 ? 255 : v));
        }
    }
}

static double match_error(const ccal_blob *b, int nb, const disc *d, int n)
{
    double worst = 0;
    int k, j;
    for (k = 0; k < n; k++) {
        double best = 1e9;
        for (j = 0; j < nb; j++) {
            double e = hypot((double)b[j].cx - d[k].x, (double)b[j].cy - d[k].y);
            best = e < best ? e : best;
        }
        worst = best > worst ? best : worst;
    }
    return worst;
}

static int make_discs(disc *d, int n, test_rng *r)
{
    int k;
    for (k = 0; k < n; k++) {
        double rad = 3 + 3 * test_uniform(r);
        d[k].x = 20 + (k % 6) * 50 + test_uniform(r);
        d[k].y = 30 + (k / 6) * 90 + test_uniform(r);
        d[k].rx = d[k].ry = rad;
    }
    return n;
}

static void test_centroids_noise_free_and_noisy(void **state)
{
    test_rng r = {2718};
    disc d[12];
    ccal_blob b[CCAL_DETECT_MAX_BLOBS];
    ccal_detect_cfg cfg;
    int n = make_discs(d, 12, &r), nb, thr, pass;
    (void)state;
    memset(&cfg, 0, sizeof cfg);
    for (pass = 0; pass < 2; pass++) {
        double e;
        render(d, n, 20, 200, pass ? 2.0 : 0.0, &r);
        assert_status(ccal_detect(b, CCAL_DETECT_MAX_BLOBS, &nb, &thr, &ws, img, W, H, W, &cfg), CCAL_OK);
        assert_int_equal(nb, n);
        e = match_error(b, nb, d, n);
        print_message("%s: 12 discs r 3-6 px, Otsu threshold %d, worst centroid error %.4f px\n",
                      pass ? "noise sigma 2" : "noise-free", thr, e);
        assert_true(e <= (pass ? 0.2 : 0.05));
        {
            int j;
            for (j = 0; j < nb; j++) {
                assert_true((double)b[j].roundness > 0.9);
                assert_false(b[j].on_border);
            }
        }
    }
    /* a fixed threshold, too */
    cfg.threshold = 120;
    assert_status(ccal_detect(b, CCAL_DETECT_MAX_BLOBS, &nb, &thr, &ws, img, W, H, W, &cfg), CCAL_OK);
    assert_int_equal(nb, n);
    assert_int_equal(thr, 120);
    assert_true(match_error(b, nb, d, n) <= 0.2);
}

static void test_touching_border_dark_and_shape(void **state)
{
    disc d[4] = {{100.3, 100.6, 5, 5}, {109.1, 100.2, 5, 5}, {1.5, 60.0, 4, 4}, {200.0, 150.0, 8, 4}};
    ccal_blob b[CCAL_DETECT_MAX_BLOBS];
    ccal_detect_cfg cfg;
    int nb, k, seen_border = 0;
    (void)state;
    memset(&cfg, 0, sizeof cfg);
    render(d, 4, 20, 200, 0, NULL);
    assert_status(ccal_detect(b, CCAL_DETECT_MAX_BLOBS, &nb, NULL, &ws, img, W, H, W, &cfg), CCAL_OK);
    assert_int_equal(nb, 3); /* the two touching discs are one blob */
    for (k = 0; k < nb; k++) {
        if (b[k].on_border) {
            seen_border = 1;
            assert_true(b[k].x0 == 0);
        }
        if ((double)b[k].cx > 190) { /* the 2:1 ellipse */
            assert_near(b[k].roundness, 0.5, 0.08);
        }
    }
    assert_true(seen_border);
    cfg.reject_border = 1;
    cfg.min_roundness = (ccal_real)0.8;
    assert_status(ccal_detect(b, CCAL_DETECT_MAX_BLOBS, &nb, NULL, &ws, img, W, H, W, &cfg), CCAL_OK);
    assert_int_equal(nb, 0); /* merged pair (elongated), border disc and ellipse all filtered */
    /* dark marks on a bright ground */
    {
        disc e[1] = {{150.4, 80.7, 5, 5}};
        memset(&cfg, 0, sizeof cfg);
        cfg.dark = 1;
        render(e, 1, 230, -200, 0, NULL);
        assert_status(ccal_detect(b, CCAL_DETECT_MAX_BLOBS, &nb, NULL, &ws, img, W, H, W, &cfg), CCAL_OK);
        assert_int_equal(nb, 1);
        assert_near(b[0].cx, 150.4, 0.05);
        assert_near(b[0].cy, 80.7, 0.05);
    }
}

static void test_uniform_frames_and_limits(void **state)
{
    ccal_blob b[CCAL_DETECT_MAX_BLOBS];
    ccal_detect_cfg cfg;
    int nb, thr, x, y;
    (void)state;
    memset(&cfg, 0, sizeof cfg);
    memset(img, 255, sizeof img);
    assert_status(ccal_detect(b, CCAL_DETECT_MAX_BLOBS, &nb, &thr, &ws, img, W, H, W, &cfg), CCAL_OK);
    assert_int_equal(nb, 0); /* no contrast */
    cfg.threshold = 128;
    assert_status(ccal_detect(b, CCAL_DETECT_MAX_BLOBS, &nb, &thr, &ws, img, W, H, W, &cfg), CCAL_OK);
    assert_int_equal(nb, 1);
    assert_int_equal(b[0].area, W * H);
    assert_true(b[0].on_border);
    memset(img, 0, sizeof img);
    assert_status(ccal_detect(b, CCAL_DETECT_MAX_BLOBS, &nb, &thr, &ws, img, W, H, W, &cfg), CCAL_OK);
    assert_int_equal(nb, 0);
    /* more blobs than the limit: 100 single bright pixels */
    for (y = 0; y < 10; y++) {
        for (x = 0; x < 10; x++) {
            img[W * (10 + 20 * y) + 10 + 20 * x] = 200;
        }
    }
    assert_status(ccal_detect(b, CCAL_DETECT_MAX_BLOBS, &nb, &thr, &ws, img, W, H, W, &cfg), CCAL_E_RANGE);
    assert_int_equal(nb, CCAL_DETECT_MAX_BLOBS);
    assert_status(ccal_detect(b, 5, &nb, &thr, &ws, img, W, H, W, &cfg), CCAL_E_RANGE);
    assert_int_equal(nb, 5);
    /* more runs than the workspace holds: a fine checkerboard */
    for (y = 0; y < H; y++) {
        for (x = 0; x < W; x++) {
            img[W * y + x] = (uint8_t)(((x + y) & 1) ? 200 : 0);
        }
    }
    assert_status(ccal_detect(b, CCAL_DETECT_MAX_BLOBS, &nb, &thr, &ws, img, W, H, W, &cfg), CCAL_E_RANGE);
    assert_status(ccal_detect(b, CCAL_DETECT_MAX_BLOBS, &nb, &thr, &ws, img, W, H, W - 1, &cfg), CCAL_E_INVALID);
    assert_status(ccal_detect(b, CCAL_DETECT_MAX_BLOBS, &nb, &thr, &ws, NULL, W, H, W, &cfg), CCAL_E_INVALID);
    cfg.threshold = 300;
    assert_status(ccal_detect(b, CCAL_DETECT_MAX_BLOBS, &nb, &thr, &ws, img, W, H, W, &cfg), CCAL_E_INVALID);
}

/* Hard-edged two-level frames, where every number is known exactly: a
 * square of 200 on 20 with a fixed threshold 100 has mass 100 per pixel; a
 * blob on the bottom row is on the border; with the automatic threshold the
 * dark squares of a two-level frame (50 on 200) are all found (the dark
 * threshold is Otsu's split + 1, so the pixels at the split count). */
static void test_two_level_frames_exactly(void **state)
{
    ccal_blob b[8];
    ccal_detect_cfg cfg;
    int nb = 0, thr = 0, x, y;
    (void)state;
    memset(img, 20, sizeof img);
    for (y = 10; y < 15; y++) {
        for (x = 20; x < 26; x++) {
            img[y * W + x] = 200;
        }
    }
    for (y = H - 3; y < H; y++) { /* touching the bottom row */
        for (x = 50; x < 54; x++) {
            img[y * W + x] = 200;
        }
    }
    memset(&cfg, 0, sizeof cfg);
    cfg.threshold = 100;
    assert_status(ccal_detect(b, 8, &nb, &thr, &ws, img, W, H, W, &cfg), CCAL_OK);
    assert_int_equal(nb, 2);
    assert_int_equal(thr, 100);
    {
        const ccal_blob *sq = b[0].y0 == 10 ? &b[0] : &b[1], *bt = b[0].y0 == 10 ? &b[1] : &b[0];
        assert_int_equal(sq->area, 30);
        assert_near(sq->mass, 30 * 100, 1e-3);
        assert_near_rel(sq->cx, 22.5, TOLK(5));
        assert_near_rel(sq->cy, 12, TOLK(5));
        assert_int_equal(sq->on_border, 0);
        assert_int_equal(bt->on_border, 1);
        assert_int_equal(bt->y1, H - 1);
    }
    /* dark squares of 50 on 200, automatic threshold */
    memset(img, 200, sizeof img);
    for (y = 10; y < 15; y++) {
        for (x = 20; x < 26; x++) {
            img[y * W + x] = 50;
            img[(y + 20) * W + x + 30] = 50;
        }
    }
    memset(&cfg, 0, sizeof cfg);
    cfg.dark = 1;
    assert_status(ccal_detect(b, 8, &nb, &thr, &ws, img, W, H, W, &cfg), CCAL_OK);
    assert_int_equal(nb, 2);
    assert_int_equal(b[0].area + b[1].area, 60);
    assert_true(thr > 50 && thr <= 200);
}

static void test_match_gate_and_ambiguity(void **state)
{
    ccal_real pred[8] = {10, 10, 50, 50, 90, 20, 200, 200};
    ccal_real det[10] = {11, 10.5, 49, 51, 92, 20, 93.5, 21, 300, 300};
    int assign[4], m, amb;
    (void)state;
    assert_status(ccal_match(assign, &m, &amb, pred, 4, det, 5, 5), CCAL_OK);
    assert_int_equal(assign[0], 0);
    assert_int_equal(assign[1], 1);
    assert_int_equal(assign[2], -1); /* two detections within the gate */
    assert_int_equal(assign[3], -1); /* nothing within the gate */
    assert_int_equal(m, 2);
    assert_int_equal(amb, 1);
    /* one detection between two predictions: both left out */
    {
        ccal_real p2[4] = {0, 0, 6, 0}, d2[2] = {3, 0};
        int a2[2];
        assert_status(ccal_match(a2, &m, &amb, p2, 2, d2, 1, 5), CCAL_OK);
        assert_int_equal(a2[0], -1);
        assert_int_equal(a2[1], -1);
        assert_int_equal(amb, 2);
    }
    assert_status(ccal_match(assign, &m, &amb, pred, 4, det, 5, 0), CCAL_E_INVALID);
    det[3] = (ccal_real)NAN;
    assert_status(ccal_match(assign, &m, &amb, pred, 4, det, 5, 5), CCAL_E_INVALID);
    assert_status(ccal_match(assign, &m, &amb, pred, CCAL_DETECT_MAX_BLOBS + 1, det, 5, 5), CCAL_E_RANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_centroids_noise_free_and_noisy),
        cmocka_unit_test(test_touching_border_dark_and_shape),
        cmocka_unit_test(test_uniform_frames_and_limits),
        cmocka_unit_test(test_match_gate_and_ambiguity),
        cmocka_unit_test(test_two_level_frames_exactly),
    };
    return cmocka_run_group_tests_name("detect", tests, NULL, NULL);
}
