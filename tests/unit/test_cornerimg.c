/* SPDX-License-Identifier: MIT */
/* The corner photo path on room corners rendered by ray casting
 * (corner_scene.h) at 320 x 240, the Cortex-M4F's size: the vertex, the
 * three edges and the marks against their projections; which edge is
 * which axis and which detection which mark; then today's path on what
 * was found (the pair screening and the refinement over every mark) to
 * the camera, against the rendering camera; a box's bottom corner among
 * its other junctions. And the statuses: no corner,
 * one edge only, the vertex outside the frame, too few marks, bad input,
 * the caps. */
#include <string.h>

#include "test_util.h"
#include "ccal/cornerimg.h"
#include "ccal/refine.h"
#include "corner_scene.h"

enum { W = 320, H = 240 };

static ccal_cornerimg_ws ws;
static ccal_refine_ws rws;
static uint8_t img[W * H], tmp[W * H], edge[(W + 1) * (H + 1)];
static ccal_corner_pair_t pairs[CCAL_CORNERIMG_MAX_MARKS * CCAL_CORNERIMG_MAX_MARKS / 2];

static double angle_deg(const double a[2], const ccal_real b[2])
{
    const double c = (a[0] * (double)b[0] + a[1] * (double)b[1]) / (hypot(a[0], a[1]) * hypot((double)b[0], (double)b[1]));
    return acos(c > 1 ? 1 : c < -1 ? -1 : c) * 180 / PI_D;
}

/* a room corner, or (box) cs_box's box */
static corner_scene scene_of(int box, double ex, double ey, double ez, double roll_deg)
{
    const double eye[3] = {ex, ey, ez};
    corner_scene s = box ? cs_box(W, H, 280, eye) : cs_default(W, H, 280, eye);
    cs_look_at(&s.cam, eye, s.target, roll_deg * PI_D / 180);
    s.blur = 1;
    s.noise = 2;
    s.vignette = 0.3;
    return s;
}

static corner_scene scene(double ex, double ey, double ez, double roll_deg)
{
    return scene_of(0, ex, ey, ez, roll_deg);
}

/* three views of a room corner and one of a box, blurred, noisy,
 * vignetted: found, matched, and the camera from the marks found (f and
 * the lens centre within 1 %; 2 % for the box, whose marks span less
 * depth: 0.1 px on a mark moves its f 1 %). The box shows other
 * junctions of three edges (its top corners, its silhouette's); the
 * matching chooses the bottom corner by the marks. */
static void test_views(void **state)
{
    /* box, eye (mm), roll (deg), tolerance */
    static const double views[4][6] = {{0, 2600, 2000, 1500, 5, 0.01},
                                       {0, 3000, 1500, 1200, 10, 0.01},
                                       {0, 1800, 2600, 2000, -15, 0.01},
                                       {1, -1800, -1400, 1300, 0, 0.02}};
    int v;
    (void)state;
    for (v = 0; v < 4; v++) {
        corner_scene s = scene_of((int)views[v][0], views[v][1], views[v][2], views[v][3], views[v][4]);
        const ccal_cornerimg_junction *J;
        ccal_cornerimg_result res;
        ccal_cornerimg_match_t m;
        ccal_corner_setup setup;
        ccal_corner_refined_t ref;
        ccal_real X[3 * CS_MAX_MARKS], uv4[2 * CS_MAX_MARKS], Xm[3 * CS_MAX_MARKS];
        double tv[2] = {0, 0}, td[3][2], tm[2 * CS_MAX_MARKS], worst_edge = 0, worst_mark = 0, dC = 0;
        const double cu = 0.5 * (W - 1), cv = 0.5 * (H - 1);
        int a, k, n = 0, cand[CS_MAX_MARKS], npairs = 0, best = -1;
        assert_true(cs_render(&s, img, tmp, edge));
        assert_true(cs_truth(&s, tv, td, tm));
        assert_status(ccal_cornerimg_find(&res, &ws, img, W, H, W, NULL), CCAL_OK);
        assert_status(res.status, CCAL_OK);
        assert_true(res.njunctions >= 1 && res.njunctions <= CCAL_CORNERIMG_MAX_JUNCTIONS);
        assert_int_equal(res.nmarks, 6);
        assert_true(res.iterations <= CCAL_CORNERIMG_MAX_LINES * 400 && res.lines >= 3);
        for (k = 0; k < 3 * s.nmarks; k++) {
            X[k] = (ccal_real)s.mark[k / 3][k % 3];
        }
        assert_status(ccal_cornerimg_match(&m, &ws, &res, X, s.nmarks, (ccal_real)cu, (ccal_real)cv, 1, 10, 0),
                      CCAL_OK);
        J = &res.junction[m.junction];
        assert_near(J->vertex[0], tv[0], 0.5);
        assert_near(J->vertex[1], tv[1], 0.5);
        /* each axis's edge within 0.5 deg of its true image direction */
        for (a = 0; a < 3; a++) {
            const double e = angle_deg(td[a], J->edge[m.axis_edge[a]]);
            worst_edge = e > worst_edge ? e : worst_edge;
        }
        assert_near(worst_edge, 0, 0.5);
        /* every mark matched, within 0.5 px of its centre's projection */
        assert_int_equal(m.matched, 6);
        for (k = 0; k < s.nmarks; k++) {
            double d;
            assert_true(m.det[k] >= 0);
            d = hypot((double)res.mark[m.det[k]][0] - tm[2 * k], (double)res.mark[m.det[k]][1] - tm[2 * k + 1]);
            worst_mark = d > worst_mark ? d : worst_mark;
            assert_true(m.next[k] > m.err[k]);
        }
        assert_near(worst_mark, 0, 0.5);
        assert_true(m.cost < m.cost_axes && m.cost < m.cost_marks && m.cost < m.cost_junction);
        if (res.njunctions == 1) { /* no other junction: the gate */
            assert_true(m.cost_junction == 10);
        }
        assert_near(m.f / 280, 1, 5 * views[v][5]); /* the pair's closed form: rough */
        /* today's path on the marks: screening over every pair, then the
         * refinement of the best over all of them */
        n = cs_setup(&setup, Xm, uv4, cand, &res, &m, X, s.nmarks, cu, cv);
        {
            ccal_corner_screen_cfg cfg;
            memset(&cfg, 0, sizeof cfg);
            cfg.t_min_mm = (ccal_real)1e-3;
            assert_status(ccal_corner_screen(pairs, (int)(sizeof pairs / sizeof pairs[0]), &npairs, &best, &setup,
                                             cand, n, &cfg),
                          CCAL_OK);
        }
        assert_true(best >= 0);
        assert_status(ccal_corner_refine(&ref, &rws, &setup, &pairs[best], 4, NULL), CCAL_OK);
        for (k = 0; k < 3; k++) {
            const double e = (double)ref.fk.pose.T[k] - views[v][1 + k];
            dC += e * e;
        }
        dC = sqrt(dC) / sqrt(views[v][1] * views[v][1] + views[v][2] * views[v][2] + views[v][3] * views[v][3]);
        print_message("view %d: vertex %.3f px (junction %d of %d), edges %.3f deg, marks %.3f px; f %.2f (280), "
                      "lens centre %.3f %% of its distance off; cost %.2f, runners-up %.2f / %.2f / %.2f px, "
                      "%d hypotheses\n",
                      v, hypot((double)J->vertex[0] - tv[0], (double)J->vertex[1] - tv[1]), m.junction + 1,
                      res.njunctions, worst_edge, worst_mark, (double)ref.fk.fx, 100 * dC, (double)m.cost,
                      (double)m.cost_axes, (double)m.cost_marks, (double)m.cost_junction, m.hypotheses);
        assert_near((double)ref.fk.fx / 280, 1, views[v][5]);
        assert_near(dC, 0, views[v][5]);
    }
}

/* known marks listed in another order: the matching follows them */
static void test_match_order(void **state)
{
    corner_scene s = scene(2600, 2000, 1500, 5);
    ccal_cornerimg_result res;
    ccal_cornerimg_match_t m, r;
    ccal_real X[3 * CS_MAX_MARKS], Xr[3 * CS_MAX_MARKS];
    int k;
    (void)state;
    assert_true(cs_render(&s, img, tmp, edge));
    assert_status(ccal_cornerimg_find(&res, &ws, img, W, H, W, NULL), CCAL_OK);
    for (k = 0; k < 3 * s.nmarks; k++) {
        X[k] = (ccal_real)s.mark[k / 3][k % 3];
        Xr[k] = (ccal_real)s.mark[s.nmarks - 1 - k / 3][k % 3];
    }
    assert_status(ccal_cornerimg_match(&m, &ws, &res, X, 6, (ccal_real)159.5, (ccal_real)119.5, 1, 10, 0), CCAL_OK);
    assert_status(ccal_cornerimg_match(&r, &ws, &res, Xr, 6, (ccal_real)159.5, (ccal_real)119.5, 1, 10, 0), CCAL_OK);
    for (k = 0; k < 6; k++) {
        assert_int_equal(r.det[k], m.det[5 - k]);
    }
    assert_memory_equal(r.axis_edge, m.axis_edge, sizeof m.axis_edge);
    /* three known marks are enough (the pair and one to confirm it); two are not */
    assert_status(ccal_cornerimg_match(&r, &ws, &res, X, 3, (ccal_real)159.5, (ccal_real)119.5, 1, 10, 1), CCAL_OK);
    assert_int_equal(r.matched, 3);
    for (k = 0; k < 3; k++) {
        assert_int_equal(r.det[k], m.det[k]);
    }
    assert_status(ccal_cornerimg_match(&r, &ws, &res, X, 2, (ccal_real)159.5, (ccal_real)119.5, 1, 10, 0),
                  CCAL_E_INVALID);
    /* two detections: a pair, nothing to confirm it */
    res.nmarks = 2;
    assert_status(ccal_cornerimg_match(&r, &ws, &res, X, 6, (ccal_real)159.5, (ccal_real)119.5, 1, 10, 0),
                  CCAL_E_NO_SOLUTION);
    assert_int_equal(r.status, CCAL_E_NO_SOLUTION);
    res.nmarks = 6;
    /* marks not where the corner puts them (x stretched 2.5 times, y
     * shrunk to 0.4, which no camera undoes; a gate of 0.5 px): no
     * hypothesis matches three */
    for (k = 0; k < 3 * 6; k++) {
        Xr[k] = X[k] * (k % 3 == 0 ? (ccal_real)2.5 : k % 3 == 1 ? (ccal_real)0.4 : 1);
    }
    assert_status(ccal_cornerimg_match(&r, &ws, &res, Xr, 6, (ccal_real)159.5, (ccal_real)119.5, 1, (ccal_real)0.5, 0),
                  CCAL_E_NO_SOLUTION);
    /* three marks, more pairs asked for than they have: all three pairs */
    assert_status(ccal_cornerimg_match(&r, &ws, &res, X, 3, (ccal_real)159.5, (ccal_real)119.5, 1, 10, 4), CCAL_OK);
    assert_int_equal(r.matched, 3);
    /* a detection twice: the pairs on the same pixel are degenerate, the
     * others still match */
    res.mark[6][0] = res.mark[0][0];
    res.mark[6][1] = res.mark[0][1];
    res.nmarks = 7;
    assert_status(ccal_cornerimg_match(&r, &ws, &res, X, 6, (ccal_real)159.5, (ccal_real)119.5, 1, 10, 0), CCAL_OK);
    assert_int_equal(r.matched, 6);
    res.nmarks = 6;
    /* two edges the same: no assignment gives a rotation */
    {
        ccal_cornerimg_result par = res;
        par.njunctions = 1;
        par.junction[0].edge[1][0] = par.junction[0].edge[0][0];
        par.junction[0].edge[1][1] = par.junction[0].edge[0][1];
        assert_status(ccal_cornerimg_match(&r, &ws, &par, X, 6, (ccal_real)159.5, (ccal_real)119.5, 1, 10, 0),
                      CCAL_E_NO_SOLUTION);
    }
    /* a junction that is not the corner put first: the corner still chosen,
     * and the other's cost is the junction runner-up */
    {
        ccal_cornerimg_result two = res;
        two.njunctions = 2;
        two.junction[1] = res.junction[m.junction];
        two.junction[0] = res.junction[m.junction];
        two.junction[0].vertex[0] += 40;
        two.junction[0].vertex[1] -= 25;
        assert_status(ccal_cornerimg_match(&r, &ws, &two, X, 6, (ccal_real)159.5, (ccal_real)119.5, 1, 10, 0),
                      CCAL_OK);
        assert_int_equal(r.junction, 1);
        assert_true(r.cost < m.cost + (ccal_real)1e-3 && r.cost_junction > r.cost + 1);
        assert_true(r.cost_axes == m.cost_axes && r.cost_marks == m.cost_marks);
        assert_memory_equal(r.det, m.det, sizeof m.det);
    }
    /* bad input */
    assert_status(ccal_cornerimg_match(NULL, &ws, &res, X, 6, 0, 0, 1, 10, 0), CCAL_E_INVALID);
    assert_status(ccal_cornerimg_match(&r, NULL, &res, X, 6, 0, 0, 1, 10, 0), CCAL_E_INVALID);
    assert_status(ccal_cornerimg_match(&r, &ws, NULL, X, 6, 0, 0, 1, 10, 0), CCAL_E_INVALID);
    assert_status(ccal_cornerimg_match(&r, &ws, &res, NULL, 6, 0, 0, 1, 10, 0), CCAL_E_INVALID);
    assert_status(ccal_cornerimg_match(&r, &ws, &res, X, CCAL_CORNERIMG_MAX_MARKS + 1, 0, 0, 1, 10, 0),
                  CCAL_E_INVALID);
    assert_status(ccal_cornerimg_match(&r, &ws, &res, X, 6, 0, 0, 0, 10, 0), CCAL_E_INVALID);
    assert_status(ccal_cornerimg_match(&r, &ws, &res, X, 6, 0, 0, 1, 0, 0), CCAL_E_INVALID);
    assert_status(ccal_cornerimg_match(&r, &ws, &res, X, 6, 0, 0, 1, 10, 9), CCAL_E_INVALID);
    assert_status(ccal_cornerimg_match(&r, &ws, &res, X, 6, 0, 0, 1, 10, -1), CCAL_E_INVALID);
    assert_status(ccal_cornerimg_match(&r, &ws, &res, X, 6, (ccal_real)NAN, 0, 1, 10, 0), CCAL_E_INVALID);
    X[4] = (ccal_real)INFINITY;
    assert_status(ccal_cornerimg_match(&r, &ws, &res, X, 6, 0, 0, 1, 10, 0), CCAL_E_INVALID);
    X[4] = 0;
    /* non-finite or out-of-range results (a caller's own, not the finder's) */
    {
        ccal_cornerimg_result bad = res;
        bad.junction[0].vertex[1] = (ccal_real)NAN;
        assert_status(ccal_cornerimg_match(&r, &ws, &bad, X, 6, 0, 0, 1, 10, 0), CCAL_E_INVALID);
        bad = res;
        bad.junction[bad.njunctions - 1].edge[2][0] = (ccal_real)INFINITY;
        assert_status(ccal_cornerimg_match(&r, &ws, &bad, X, 6, 0, 0, 1, 10, 0), CCAL_E_INVALID);
        bad = res;
        bad.mark[5][0] = (ccal_real)-INFINITY;
        assert_status(ccal_cornerimg_match(&r, &ws, &bad, X, 6, 0, 0, 1, 10, 0), CCAL_E_INVALID);
        bad = res;
        bad.njunctions = 0;
        assert_status(ccal_cornerimg_match(&r, &ws, &bad, X, 6, 0, 0, 1, 10, 0), CCAL_E_INVALID);
        bad.njunctions = CCAL_CORNERIMG_MAX_JUNCTIONS + 1;
        assert_status(ccal_cornerimg_match(&r, &ws, &bad, X, 6, 0, 0, 1, 10, 0), CCAL_E_INVALID);
        bad = res;
        bad.nmarks = CCAL_CORNERIMG_MAX_MARKS + 1;
        assert_status(ccal_cornerimg_match(&r, &ws, &bad, X, 6, 0, 0, 1, 10, 0), CCAL_E_INVALID);
    }
    res.status = CCAL_E_NO_SOLUTION;
    assert_status(ccal_cornerimg_match(&r, &ws, &res, X, 6, 0, 0, 1, 10, 0), CCAL_E_INVALID);
}

/* no corner: a plain frame (no line), one edge between two faces (one
 * line), the vertex 200 px outside the frame (left, right, below) */
static void test_not_found(void **state)
{
    ccal_cornerimg_result res;
    corner_scene s;
    int x, y;
    (void)state;
    memset(img, 150, sizeof img);
    assert_status(ccal_cornerimg_find(&res, &ws, img, W, H, W, NULL), CCAL_E_NO_SOLUTION);
    assert_int_equal(res.lines, 0);
    assert_int_equal(res.points, 0);
    assert_int_equal(res.nmarks, 0);
    for (y = 0; y < H; y++) {
        for (x = 0; x < W; x++) {
            img[W * y + x] = (uint8_t)(2 * x + y < 400 ? 200 : 120);
        }
    }
    assert_status(ccal_cornerimg_find(&res, &ws, img, W, H, W, NULL), CCAL_E_NO_SOLUTION);
    assert_int_equal(res.lines, 1);
    /* looking past the corner: the vertex 200 px left of the frame, then
     * right of it, then below it */
    {
        static const double shift[3][2] = {{360, 0}, {-360, 0}, {0, -260}};
        int q;
        for (q = 0; q < 3; q++) {
            s = scene(2600, 2000, 1500, 0);
            s.cam.cu = (ccal_real)(159.5 + shift[q][0]);
            s.cam.cv = (ccal_real)(119.5 + shift[q][1]);
            assert_true(cs_render(&s, img, tmp, edge));
            assert_status(ccal_cornerimg_find(&res, &ws, img, W, H, W, NULL), CCAL_E_NO_SOLUTION);
            assert_int_equal(res.status, CCAL_E_NO_SOLUTION);
        }
    }
    /* every pixel 255: no level below it, no marks */
    memset(img, 255, sizeof img);
    assert_status(ccal_cornerimg_find(&res, &ws, img, W, H, W, NULL), CCAL_E_NO_SOLUTION);
    assert_int_equal(res.nmarks, 0);
    assert_int_equal(res.mark_level, 0);
    /* four dark discs on white, 2 px from each edge of the frame: marks
     * (their surroundings partly outside the frame), no corner */
    memset(img, 230, sizeof img);
    for (y = -4; y <= 4; y++) {
        for (x = -4; x <= 4; x++) {
            if (x * x + y * y <= 16) {
                img[W * (60 + y) + 6 + x] = 20;
                img[W * (6 + y) + 100 + x] = 20;
                img[W * (150 + y) + W - 7 + x] = 20;
                img[W * (H - 7 + y) + 200 + x] = 20;
            }
        }
    }
    assert_status(ccal_cornerimg_find(&res, &ws, img, W, H, W, NULL), CCAL_E_NO_SOLUTION);
    assert_int_equal(res.nmarks, 4);
}

/* four faces meeting at one point (four rays), then five, then six: each
 * three of them a junction there (4 triples, then 10 and 20, more than the
 * 8 refined: a later triple outscoring one held), kept once */
static void test_four_rays(void **state)
{
    /* no two in line: 4 rays; 5 at 72 deg; 6, no two within 30 deg of a line */
    static const double edge_deg[3][6] = {
        {-10, 50, 120, 200, 0, 0}, {10, 82, 154, 226, 298, 0}, {5, 65, 125, 215, 275, 335}};
    static const int grey[6] = {40, 75, 110, 145, 180, 215};
    /* the six off-centre: rays of unequal length (50 to 250 px) */
    static const double vx[3] = {158.6, 158.6, 70.6}, vy[3] = {121.3, 121.3, 60.3};
    ccal_cornerimg_result res;
    int x, y, n;
    (void)state;
    for (n = 4; n <= 6; n++) {
        const double *e = edge_deg[n - 4];
        for (y = 0; y < H; y++) {
            for (x = 0; x < W; x++) {
                double a = atan2(y - vy[n - 4], x - vx[n - 4]) * 180 / PI_D;
                int q = n - 1;
                a = a < e[0] ? a + 360 : a;
                while (q > 0 && a < e[q]) {
                    q--;
                }
                img[W * y + x] = (uint8_t)grey[q];
            }
        }
        (void)ccal_cornerimg_find(&res, &ws, img, W, H, W, NULL);
        print_message("%d rays: %d points, %d lines, %d junctions, vertex (%.3f, %.3f)\n", n, res.points, res.lines,
                      res.njunctions, (double)res.junction[0].vertex[0], (double)res.junction[0].vertex[1]);
        assert_status(res.status, CCAL_OK);
        assert_int_equal(res.lines, n);
        assert_int_equal(res.njunctions, 1);
        assert_near(res.junction[0].vertex[0], vx[n - 4], 0.5);
        assert_near(res.junction[0].vertex[1], vy[n - 4], 0.5);
    }
}

/* p on the left of the edge a -> b (u right, v down: counter-clockwise on screen) */
static int left_of(const double a[2], const double b[2], double x, double y)
{
    return (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]) < 0;
}

/* two triangles, each cut into three by the spokes from its centre, on a
 * plain ground: eight junctions (the centres, the corners) of 12 lines,
 * more than the finder keeps of either (10 lines, 8 triples); the strongest
 * CCAL_CORNERIMG_MAX_JUNCTIONS of them, each at a true junction, once */
static void test_many_junctions(void **state)
{
    double tri[2][3][2], truth[8][2];
    ccal_cornerimg_result res;
    ccal_cornerimg_cfg cfg;
    int x, y, t, k, j, q;
    (void)state;
    for (t = 0; t < 2; t++) {
        const double cx = t ? 257.3 : 98.7, cy = t ? 126.4 : 118.2, r = t ? 50 : 85;
        truth[4 * t][0] = cx;
        truth[4 * t][1] = cy;
        for (k = 0; k < 3; k++) {
            const double a = (t ? 0.4 : -0.2) + k * 2 * PI_D / 3;
            tri[t][k][0] = cx + r * cos(a);
            tri[t][k][1] = cy - r * sin(a); /* counter-clockwise on screen */
            truth[4 * t + 1 + k][0] = tri[t][k][0];
            truth[4 * t + 1 + k][1] = tri[t][k][1];
        }
    }
    for (y = 0; y < H; y++) {
        for (x = 0; x < W; x++) {
            int g = 215;
            for (t = 0; t < 2; t++) {
                for (k = 0; k < 3; k++) { /* the sub-triangle centre, corner k, corner k + 1 */
                    const double *a = tri[t][k], *b = tri[t][(k + 1) % 3], *c = truth[4 * t];
                    if (left_of(c, a, x, y) && left_of(a, b, x, y) && left_of(b, c, x, y)) {
                        g = 50 + 55 * k;
                    }
                }
            }
            img[W * y + x] = (uint8_t)g;
        }
    }
    memset(&cfg, 0, sizeof cfg);
    cfg.max_iter = 1200; /* the last lines are short and their points few among the taken */
    assert_status(ccal_cornerimg_find(&res, &ws, img, W, H, W, &cfg), CCAL_OK);
    print_message("two triangles: %d points (gradient %d), %d lines, %d junctions\n", res.points, res.gradient,
                  res.lines, res.njunctions);
    assert_true(res.lines >= 8 && res.lines <= CCAL_CORNERIMG_MAX_LINES);
    assert_int_equal(res.njunctions, CCAL_CORNERIMG_MAX_JUNCTIONS);
    for (j = 0; j < res.njunctions; j++) {
        double best = 1e9;
        for (q = 0; q < 8; q++) {
            const double d = hypot((double)res.junction[j].vertex[0] - truth[q][0],
                                   (double)res.junction[j].vertex[1] - truth[q][1]);
            best = d < best ? d : best;
        }
        print_message("  junction %d at (%.2f, %.2f), %.3f px from a true one\n", j,
                      (double)res.junction[j].vertex[0], (double)res.junction[j].vertex[1], best);
        assert_true(best < 1);
        for (q = 0; q < j; q++) {
            assert_true(hypot((double)(res.junction[j].vertex[0] - res.junction[q].vertex[0]),
                              (double)(res.junction[j].vertex[1] - res.junction[q].vertex[1])) > 10);
        }
    }
}

/* faces that end inside the frame (1.5 m squares): more lines than the
 * corner's three, the three rays still chosen */
static void test_more_lines(void **state)
{
    corner_scene s = scene(2600, 2000, 1500, 5);
    ccal_cornerimg_result res;
    double tv[2] = {0, 0}, td[3][2], tm[2 * CS_MAX_MARKS];
    (void)state;
    s.size_mm = 1500;
    assert_true(cs_render(&s, img, tmp, edge));
    assert_true(cs_truth(&s, tv, td, tm));
    assert_status(ccal_cornerimg_find(&res, &ws, img, W, H, W, NULL), CCAL_OK);
    print_message("faces of 1.5 m: %d lines, %d junctions, the strongest's vertex %.3f px off\n", res.lines,
                  res.njunctions,
                  hypot((double)res.junction[0].vertex[0] - tv[0], (double)res.junction[0].vertex[1] - tv[1]));
    assert_true(res.lines > 3);
    assert_near(res.junction[0].vertex[0], tv[0], 0.5);
    assert_near(res.junction[0].vertex[1], tv[1], 0.5);
}

/* a wider buffer (stride), the caps on the samples and refinements */
static void test_stride_and_caps(void **state)
{
    static uint8_t wide[(W + 7) * H];
    corner_scene s = scene(2600, 2000, 1500, 5);
    ccal_cornerimg_result a, b;
    ccal_cornerimg_cfg cfg;
    int y;
    (void)state;
    assert_true(cs_render(&s, img, tmp, edge));
    memset(wide, 0, sizeof wide);
    for (y = 0; y < H; y++) {
        memcpy(wide + (W + 7) * y, img + W * y, W);
    }
    assert_status(ccal_cornerimg_find(&a, &ws, img, W, H, W, NULL), CCAL_OK);
    assert_status(ccal_cornerimg_find(&b, &ws, wide, W, H, W + 7, NULL), CCAL_OK);
    assert_memory_equal(&a, &b, sizeof a);
    memset(&cfg, 0, sizeof cfg);
    cfg.max_iter = 1;
    (void)ccal_cornerimg_find(&b, &ws, img, W, H, W, &cfg);
    assert_true(b.iterations <= CCAL_CORNERIMG_MAX_LINES);
    cfg.max_iter = 0;
    cfg.refine_iter = 1;
    assert_status(ccal_cornerimg_find(&b, &ws, img, W, H, W, &cfg), CCAL_OK);
    assert_near(b.junction[0].vertex[0], a.junction[0].vertex[0], 0.5);
    cfg.refine_iter = 0;
    cfg.min_gradient = 2040; /* nothing is that steep */
    assert_status(ccal_cornerimg_find(&b, &ws, img, W, H, W, &cfg), CCAL_E_NO_SOLUTION);
    assert_int_equal(b.points, 0);
    cfg.min_gradient = 0;
    cfg.mark_min_area = 100000;
    cfg.mark_max_area = 200000;
    assert_status(ccal_cornerimg_find(&b, &ws, img, W, H, W, &cfg), CCAL_OK);
    assert_int_equal(b.nmarks, 0);
}

static void test_bad_input(void **state)
{
    ccal_cornerimg_result res;
    ccal_cornerimg_cfg cfg;
    (void)state;
    memset(&cfg, 0, sizeof cfg);
    memset(img, 100, sizeof img);
    assert_status(ccal_cornerimg_find(NULL, &ws, img, W, H, W, NULL), CCAL_E_INVALID);
    assert_status(ccal_cornerimg_find(&res, NULL, img, W, H, W, NULL), CCAL_E_INVALID);
    assert_int_equal(res.status, CCAL_E_INVALID);
    assert_status(ccal_cornerimg_find(&res, &ws, NULL, W, H, W, NULL), CCAL_E_INVALID);
    assert_status(ccal_cornerimg_find(&res, &ws, img, 15, H, W, NULL), CCAL_E_INVALID);
    assert_status(ccal_cornerimg_find(&res, &ws, img, W, 15, W, NULL), CCAL_E_INVALID);
    assert_status(ccal_cornerimg_find(&res, &ws, img, CCAL_CORNERIMG_MAX_WIDTH + 1, 16, CCAL_CORNERIMG_MAX_WIDTH + 1,
                                      NULL),
                  CCAL_E_INVALID);
    assert_status(ccal_cornerimg_find(&res, &ws, img, 16, 65536, 16, NULL), CCAL_E_INVALID);
    assert_status(ccal_cornerimg_find(&res, &ws, img, W, H, W - 1, NULL), CCAL_E_INVALID);
    cfg.min_gradient = -1;
    assert_status(ccal_cornerimg_find(&res, &ws, img, W, H, W, &cfg), CCAL_E_INVALID);
    cfg.min_gradient = 2041;
    assert_status(ccal_cornerimg_find(&res, &ws, img, W, H, W, &cfg), CCAL_E_INVALID);
    cfg.min_gradient = 0;
    cfg.max_iter = -1;
    assert_status(ccal_cornerimg_find(&res, &ws, img, W, H, W, &cfg), CCAL_E_INVALID);
    cfg.max_iter = 100001;
    assert_status(ccal_cornerimg_find(&res, &ws, img, W, H, W, &cfg), CCAL_E_INVALID);
    cfg.max_iter = 0;
    cfg.refine_iter = 51;
    assert_status(ccal_cornerimg_find(&res, &ws, img, W, H, W, &cfg), CCAL_E_INVALID);
    cfg.refine_iter = -1;
    assert_status(ccal_cornerimg_find(&res, &ws, img, W, H, W, &cfg), CCAL_E_INVALID);
    cfg.refine_iter = 0;
    cfg.mark_min_roundness = (ccal_real)1.01;
    assert_status(ccal_cornerimg_find(&res, &ws, img, W, H, W, &cfg), CCAL_E_INVALID);
    cfg.mark_min_roundness = (ccal_real)-0.01;
    assert_status(ccal_cornerimg_find(&res, &ws, img, W, H, W, &cfg), CCAL_E_INVALID);
    cfg.mark_min_roundness = (ccal_real)NAN;
    assert_status(ccal_cornerimg_find(&res, &ws, img, W, H, W, &cfg), CCAL_E_INVALID);
    cfg.mark_min_roundness = 0;
    cfg.mark_min_area = 50;
    cfg.mark_max_area = 49;
    assert_status(ccal_cornerimg_find(&res, &ws, img, W, H, W, &cfg), CCAL_E_INVALID);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_views),           cmocka_unit_test(test_match_order),
        cmocka_unit_test(test_not_found),       cmocka_unit_test(test_stride_and_caps),
        cmocka_unit_test(test_more_lines),      cmocka_unit_test(test_four_rays),
        cmocka_unit_test(test_many_junctions),  cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
