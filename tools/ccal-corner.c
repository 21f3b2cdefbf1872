/* SPDX-License-Identifier: MIT */
/* ccal-corner: camera calibration from a room corner (Fukada 1991) on an
 * observation file: rotation from the corner's edges, translation and focal
 * length from every pair of reference points, screening, ranking, residuals.
 * Host tool (stdio). The file format is docs/corner-file.md. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ccal/ccal.h"
#include "camera_file.h"
#include "corner_file.h"
#include "csv.h"
#include "image_file.h"
#include "args.h"
#include "out.h"
#include "plot.h"

#define MAXPAIRS (CF_MAX_POINTS * (CF_MAX_POINTS - 1) / 2)
/* residuals above this many times the expected noise: the data do not fit
 * the model (axes swapped or reversed, wrong ids, wrong rat) */
#define CONSISTENCY_MAX 5.0
/* solve(): 0 ok; 1 failed with a message printed; NO_PAIR: no pair accepted
 * and none named (the pair table is still shown) */
#define NO_PAIR 3
#define RAD2DEG (180.0 / 3.14159265358979323846)
#define DEG2RAD (3.14159265358979323846 / 180.0)

static void usage(FILE *f)
{
    (void)fprintf(f,
        "usage: ccal-corner [--json] [--svg FILE] [--camera CAM.yaml] [--out CAMERA.yaml [--ros]]\n"
        "                   OBSERVATIONS\n"
        "       ccal-corner --image PHOTO --marks MARKS.csv [--gate PX] [--json] [--svg FILE]\n"
        "                   [--camera CAM.yaml] [--out CAMERA.yaml [--ros]]\n"
        "\n"
        "Calibrates a camera from a room or building corner (Fukada 1991): the\n"
        "rotation from the images of the corner's three edges (8 candidates, one\n"
        "chosen by the signs of the edge directions), then translation and focal\n"
        "length from every pair of candidate reference points, in frame 4 (the\n"
        "corner on the optical axis) and, when image 3 is given, in frame 3. Pairs\n"
        "are screened as in §7 (both f > 0, f ratio, translation size) and ranked\n"
        "by the mean absolute reprojection residual over all points.\n"
        "\n"
        "  OBSERVATIONS  a 'ccal-corner 1' file (docs/corner-file.md): rat, psi/phi,\n"
        "                the axis point pairs, thresholds, and the points with their\n"
        "                world coordinates and image-4 (optionally image-3) pixels\n"
        "  --image PHOTO one photo (PGM, PNG, JPEG) of the corner with dark round marks\n"
        "                instead (docs/corner-photo.md): the vertex, the three edges and\n"
        "                the marks are found in it (up to 4 vertices: a box shows\n"
        "                several), the vertex chosen, each edge given its world axis and\n"
        "                each mark its id by trying every assignment, then the path\n"
        "                above runs with the photo as image 4 and the vertex as the\n"
        "                origin's image. Pixels: u right, v down, (0, 0) the centre of\n"
        "                the top-left pixel\n"
        "  --marks MARKS.csv\n"
        "                with --image: id,X,Y,Z (mm) of 3 to 32 marks, the world frame\n"
        "                at the vertex: X along the floor edge of the wall y = 0, Y along\n"
        "                the floor edge of the wall x = 0, Z up the vertical edge (a\n"
        "                box: its bottom corner, X and Y along its bottom edges with\n"
        "                X x Y = Z up, the box at x, y >= 0)\n"
        "  --gate PX     with --image: a mark matches a prediction within PX (default\n"
        "                3 %% of the photo's larger side)\n"
        "  --json        print one JSON object (keys in docs/corner-file.md; with\n"
        "                --image also vertex_px, edges_px, marks, assignment and the\n"
        "                camera in OpenCV's convention, docs/corner-photo.md)\n"
        "  --svg FILE    draw measured (o) and calculated (+) points and their\n"
        "                differences (x10) for the reported pair, as Figs. 11-14\n"
        "  --camera CAM.yaml\n"
        "                a calibrated camera (camera file: intrinsics and lens; its\n"
        "                pose is not used) whose image pixels the file's points are:\n"
        "                each point is undistorted and centred on the principal point\n"
        "                before the closed forms (rat becomes fx / fy); then f and the\n"
        "                pose are refined once more on the raw pixels through the\n"
        "                camera's lens ('with lens' in the report, 'lens' in --json)\n"
        "  --out CAMERA.yaml\n"
        "                write the image-4 camera refined over every point (f, pose;\n"
        "                no lens, pixel coordinates as in the file; with --camera: its\n"
        "                lens and pixels) as an OpenCV\n"
        "                FileStorage YAML camera file with rvec/tvec (world units mm),\n"
        "                for ccal-project --camera; with --ros, ROS camera_info YAML\n"
        "  --help        this text\n"
        "\n"
        "Exit status: 0 ok; 1 no solution (no rotation, or no pair accepted and none\n"
        "named; with --image also no corner found or the marks not matched); 2 bad\n"
        "usage or input file (the message names file:line).\n"
        "Example: ccal-corner data/fukada1991/exp1.corner\n");
}

typedef struct run {
    corner_file cf;
    ccal_real X[CF_MAX_POINTS * 3], uv4[CF_MAX_POINTS * 2], uv3[CF_MAX_POINTS * 2];
    ccal_corner_rotation_t rot;
    ccal_real a3[3]; /* frame-3 angles, rad */
    ccal_corner_setup setup;
    ccal_corner_pair_t pairs[MAXPAIRS];
    int npairs, best;
    ccal_corner_pair_t chosen; /* the reported pair */
    int chosen_named;          /* 1: named in the file; 0: best-ranked */
    ccal_corner_summary_t summary;
    int have_summary;
    ccal_real calc4[CF_MAX_POINTS * 2], diff4[CF_MAX_POINTS * 2];
    ccal_real calc3[CF_MAX_POINTS * 2], diff3[CF_MAX_POINTS * 2];
    /* the reported pair refined over every point (7 parameters) */
    ccal_refine_ws ws;
    ccal_corner_refined_t ref4, ref3;
    ccal_status ref4_status, ref3_status;
    double consistency; /* mean |residual| / expected mean |noise| */
    int consistent;
    /* --camera: the file's raw pixels, the camera, and f and the pose refined
     * through its lens on those pixels */
    int has_cal;
    camfile cal;
    ccal_real raw4[CF_MAX_POINTS * 2];
    ccal_camera lens_cam;
    ccal_refine_result lens_res;
    ccal_status lens_status;
    /* --image: the photo's corner found, MARKS.csv's marks matched to its
     * detections (docs/corner-photo.md); the raw coordinates are centred
     * on centre[] (the image centre, or the camera's principal point) */
    int photo;
    const char *image_path;
    int w, h;
    double centre[2];
    ccal_cornerimg_result img;
    ccal_cornerimg_match_t match;
    int nknown;
    int known_id[CCAL_CORNERIMG_MAX_MARKS];
    ccal_real known_X[3 * CCAL_CORNERIMG_MAX_MARKS];
    ccal_real photo_dirs[6]; /* X, Y, Z image directions, working coordinates */
    double gate;             /* the matching's gate (px) */
} run;

static run R; /* large: static storage */
static ccal_cornerimg_ws CWS;

static const char *status_name(ccal_status s)
{
    return ccal_status_str(s);
}

/* --camera: every pixel of the file (both images, and an origin given as
 * pixels) becomes the ideal pinhole's, centred on the principal point:
 * (fx xn, fy yn) with xn the undistorted ray; the working v scale rat is
 * then fx / fy = 1 / p. Returns 0, or 2 with a message. */
/* one pixel q of the file made the ideal pinhole's, centred: (fx xn, fy yn) */
static ccal_status undistort_one(double q[2], const ccal_camera_prep *prep)
{
    const ccal_camera *c = &prep->cam;
    ccal_real uv[2], xn[2];
    ccal_status st;
    uv[0] = (ccal_real)q[0];
    uv[1] = (ccal_real)q[1];
    st = ccal_camera_normalise(prep, uv, xn, 50, NULL);
    if (st == CCAL_OK) {
        q[0] = (double)c->f * (double)xn[0];
        q[1] = (double)c->f * (double)c->p * (double)xn[1];
    }
    return st;
}

static int undistort_points(run *r, const char *campath, const char *path)
{
    corner_file *cf = &r->cf;
    const ccal_camera *c = &r->cal.cam;
    ccal_camera_prep prep;
    ccal_status st;
    int k, im;
    if (ccal_camera_prepare(&prep, c) != CCAL_OK) {
        (void)fprintf(stderr, "ccal-corner: %s: the camera is not usable\n", campath);
        return 2;
    }
    for (k = 0; k < cf->npts; k++) {
        r->raw4[2 * k] = (ccal_real)cf->uv4[k][0];
        r->raw4[2 * k + 1] = (ccal_real)cf->uv4[k][1];
    }
    for (im = 4; im >= 3; im--) {
        for (k = 0; k < cf->npts && (im == 4 || cf->has_image3); k++) {
            double *q = im == 4 ? cf->uv4[k] : cf->uv3[k];
            const double q0 = q[0], q1 = q[1];
            st = undistort_one(q, &prep);
            if (st != CCAL_OK) {
                (void)fprintf(stderr, "%s: point %d, image %d: (%g, %g) cannot be undistorted through %s: %s\n",
                              path, cf->id[k], im, q0, q1, campath, ccal_status_str(st));
                return 2;
            }
        }
    }
    if (cf->has_origin && !cf->origin_is_point) {
        const double q0 = cf->origin_uv[0], q1 = cf->origin_uv[1];
        st = undistort_one(cf->origin_uv, &prep);
        if (st != CCAL_OK) {
            (void)fprintf(stderr, "%s: the origin's pixel (%g, %g) cannot be undistorted through %s: %s\n", path,
                          q0, q1, campath, ccal_status_str(st));
            return 2;
        }
    }
    if (cf->has_rat && fabs(cf->rat * (double)c->p - 1) > 1e-6) {
        (void)fprintf(stderr, "%s: rat %.9g replaced by the camera's fx / fy = %.9g (%s)\n", path, cf->rat,
                      1 / (double)c->p, campath);
    }
    cf->rat = 1 / (double)c->p;
    return 0;
}

/* --camera: the image-4 camera refined (f and the pose) in the camera's own
 * pixels, projecting through its lens; the start is the refinement on the
 * undistorted points, moved to the principal point */
static void refine_through_lens(run *r)
{
    ccal_camera c = r->ref4.cam;
    c.cu = r->cal.cam.cu;
    c.cv = r->cal.cam.cv;
    c.lens = r->cal.cam.lens;
    c.width = r->cal.cam.width;
    c.height = r->cal.cam.height;
    r->lens_status = ccal_refine(&c, &r->lens_res, &r->ws, r->X, r->raw4, NULL, r->cf.npts, CCAL_MASK_FUKADA7,
                                 NULL, NULL);
    r->lens_cam = c;
}

/* --image: MARKS.csv (id,X,Y,Z in mm) into r->known_* */
static int read_marks(run *r, const char *path)
{
    static const char *cols[4] = {"id", "X", "Y", "Z"};
    csv_table t;
    int ci[4], k;
    size_t row, q;
    if (csv_read(&t, path) != 0) {
        return 2;
    }
    if (csv_cols(&t, cols, 4, ci, "ccal-corner", "id,X,Y,Z") != 0) {
        csv_free(&t);
        return 2;
    }
    if (t.nrows < 3 || t.nrows > CCAL_CORNERIMG_MAX_MARKS) {
        (void)fprintf(stderr, "ccal-corner: %s: %zu marks; need 3 to %d\n", path, t.nrows, CCAL_CORNERIMG_MAX_MARKS);
        csv_free(&t);
        return 2;
    }
    for (row = 0; row < t.nrows; row++) {
        double v[3];
        if (csv_int(&t, row, ci[0], -1000000000L, 1000000000L, &r->known_id[row]) != 0) {
            csv_free(&t);
            return 2;
        }
        for (k = 0; k < 3; k++) {
            if (csv_double(&t, row, ci[1 + k], &v[k]) != 0) {
                csv_free(&t);
                return 2;
            }
            r->known_X[3 * row + (size_t)k] = (ccal_real)v[k];
        }
        for (q = 0; q < row; q++) {
            if (r->known_id[q] == r->known_id[row]) {
                (void)fprintf(stderr, "ccal-corner: %s:%d: id %d repeated\n", path, t.lineno[row], r->known_id[row]);
                csv_free(&t);
                return 2;
            }
        }
    }
    r->nknown = (int)t.nrows;
    csv_free(&t);
    return 0;
}

/* --image: the corner found in the photo, its marks matched to the known
 * ones, and the observation file those make (the origin the vertex's
 * image, every matched mark a point, psi = phi = 0: the photo is image
 * 4). Pixels stay the camera's own with --camera (undistort_points
 * centres them), else are centred on the image centre. 0, 1 (no corner,
 * no match) or 2 (bad input), with a message. */
static int photo_load(run *r, const char *ipath, const char *mpath, double gate)
{
    corner_file *cf = &r->cf;
    image im;
    ccal_status st;
    double rat = 1, off[2];
    int k, rc;
    memset(&im, 0, sizeof im);
    rc = read_marks(r, mpath);
    if (rc != 0) {
        return rc;
    }
    if (!image_load(&im, "ccal-corner", ipath)) {
        return 2;
    }
    r->w = im.w;
    r->h = im.h;
    if (im.w < 16 || im.h < 16 || im.w > CCAL_CORNERIMG_MAX_WIDTH) {
        (void)fprintf(stderr, "ccal-corner: %s: %dx%d px; the corner finder takes 16 to %d px a side\n", ipath,
                      im.w, im.h, CCAL_CORNERIMG_MAX_WIDTH);
        free(im.px);
        return 2;
    }
    st = ccal_cornerimg_find(&r->img, &CWS, im.px, im.w, im.h, (size_t)im.w, NULL);
    free(im.px);
    if (st != CCAL_OK) {
        (void)fprintf(stderr, "ccal-corner: %s: no corner found: %s (%d edge lines, %d marks)\n", ipath,
                      ccal_status_str(st), r->img.lines, r->img.nmarks);
        return 1;
    }
    if (r->has_cal) {
        r->centre[0] = (double)r->cal.cam.cu;
        r->centre[1] = (double)r->cal.cam.cv;
        rat = 1 / (double)r->cal.cam.p;
    } else {
        r->centre[0] = 0.5 * (im.w - 1);
        r->centre[1] = 0.5 * (im.h - 1);
    }
    if (!(gate > 0)) {
        gate = 0.03 * (im.w > im.h ? im.w : im.h);
    }
    r->gate = gate;
    st = ccal_cornerimg_match(&r->match, &CWS, &r->img, r->known_X, r->nknown, (ccal_real)r->centre[0],
                              (ccal_real)r->centre[1], (ccal_real)rat, (ccal_real)gate, 0);
    if (st != CCAL_OK) {
        (void)fprintf(stderr, "ccal-corner: %s: the %d marks found could not be matched to %s's %d: %s\n", ipath,
                      r->img.nmarks, mpath, r->nknown, ccal_status_str(st));
        return 1;
    }
    off[0] = r->has_cal ? 0 : r->centre[0];
    off[1] = r->has_cal ? 0 : r->centre[1];
    memset(cf, 0, sizeof *cf);
    cf->version = CF_VERSION;
    cf->rat = rat;
    cf->has_rat = cf->has_psi = cf->has_phi = 1;
    cf->has_origin = 1;
    cf->origin_uv[0] = (double)r->img.junction[r->match.junction].vertex[0] - off[0];
    cf->origin_uv[1] = (double)r->img.junction[r->match.junction].vertex[1] - off[1];
    for (k = 0; k < r->nknown; k++) {
        const int d = r->match.det[k];
        if (d >= 0) {
            cf->id[cf->npts] = r->known_id[k];
            cf->X[cf->npts][0] = (double)r->known_X[3 * k];
            cf->X[cf->npts][1] = (double)r->known_X[3 * k + 1];
            cf->X[cf->npts][2] = (double)r->known_X[3 * k + 2];
            cf->uv4[cf->npts][0] = (double)r->img.mark[d][0] - off[0];
            cf->uv4[cf->npts][1] = (double)r->img.mark[d][1] - off[1];
            cf->cand[cf->npts] = r->known_id[k];
            cf->npts++;
        }
    }
    cf->ncand = cf->npts;
    cf->fratio = 1.5;
    cf->t_min_mm = 1e-3; /* no size test: a box corner is as good as a room's */
    cf->t_min_count = 2;
    cf->sigma_px = 1;
    r->photo = 1;
    r->image_path = ipath;
    return 0;
}

/* --image: each axis's image direction in working coordinates; with
 * --camera, the vertex and a point 20 px along the edge undistorted */
static int photo_dirs(run *r)
{
    const ccal_cornerimg_junction *J = &r->img.junction[r->match.junction];
    ccal_camera_prep prep;
    int a;
    if (r->has_cal && ccal_camera_prepare(&prep, &r->cal.cam) != CCAL_OK) {
        return 2; /* not reached: undistort_points prepared it */
    }
    for (a = 0; a < 3; a++) {
        const ccal_real *e = J->edge[r->match.axis_edge[a]];
        double q0[2], q1[2];
        q0[0] = (double)J->vertex[0];
        q0[1] = (double)J->vertex[1];
        q1[0] = q0[0] + 20 * (double)e[0];
        q1[1] = q0[1] + 20 * (double)e[1];
        if (r->has_cal && (undistort_one(q0, &prep) != CCAL_OK || undistort_one(q1, &prep) != CCAL_OK)) {
            (void)fprintf(stderr, "ccal-corner: %s: the vertex or an edge beside it cannot be undistorted\n",
                          r->image_path);
            return 2;
        }
        r->photo_dirs[2 * a] = (ccal_real)(q1[0] - q0[0]);
        r->photo_dirs[2 * a + 1] = (ccal_real)(r->cf.rat * (q1[1] - q0[1]));
    }
    return 0;
}

/* the camera in OpenCV's convention and pixels: through the lens with
 * --camera, else the refined pinhole moved to the image centre; NULL when
 * its refinement failed */
static const ccal_camera *photo_camera(const run *r, ccal_camera *c)
{
    if (r->has_cal) {
        if (r->ref4_status != CCAL_OK || r->lens_status != CCAL_OK) {
            return NULL;
        }
        *c = r->lens_cam;
        return c;
    }
    if (r->ref4_status != CCAL_OK) {
        return NULL;
    }
    *c = r->ref4.cam;
    c->cu += (ccal_real)r->centre[0];
    c->cv += (ccal_real)r->centre[1];
    c->width = r->w;
    c->height = r->h;
    return c;
}

/* the lens centre -R^T t (mm) */
static void lens_centre(const ccal_camera *c, double C[3])
{
    ccal_real Rm[9];
    int k;
    (void)ccal_rodrigues(Rm, NULL, c->r);
    for (k = 0; k < 3; k++) {
        C[k] = -((double)Rm[k] * (double)c->t[0] + (double)Rm[3 + k] * (double)c->t[1] +
                 (double)Rm[6 + k] * (double)c->t[2]);
    }
}

static int solve(run *r, const char *path)
{
    corner_file *cf = &r->cf;
    ccal_real d[6];
    ccal_corner_screen_cfg cfg;
    int cand[CF_MAX_POINTS], k;
    ccal_status s;
    for (k = 0; k < cf->npts; k++) {
        r->X[3 * k] = (ccal_real)cf->X[k][0];
        r->X[3 * k + 1] = (ccal_real)cf->X[k][1];
        r->X[3 * k + 2] = (ccal_real)cf->X[k][2];
        r->uv4[2 * k] = (ccal_real)cf->uv4[k][0];
        r->uv4[2 * k + 1] = (ccal_real)cf->uv4[k][1];
        r->uv3[2 * k] = (ccal_real)cf->uv3[k][0];
        r->uv3[2 * k + 1] = (ccal_real)cf->uv3[k][1];
    }
    /* axis directions in working coordinates (v scaled by rat): from the
     * axis point pairs, or the photo's edges */
    for (k = 0; k < 3 && r->photo; k++) {
        d[2 * k] = r->photo_dirs[2 * k];
        d[2 * k + 1] = r->photo_dirs[2 * k + 1];
    }
    for (k = 0; k < 3 && !r->photo; k++) {
        int a = corner_file_index(cf, cf->axes[2 * k]), b = corner_file_index(cf, cf->axes[2 * k + 1]);
        d[2 * k] = (ccal_real)(cf->uv4[b][0] - cf->uv4[a][0]);
        d[2 * k + 1] = (ccal_real)(cf->rat * (cf->uv4[b][1] - cf->uv4[a][1]));
    }
    s = ccal_corner_rotation(&r->rot, d);
    if (s != CCAL_OK) {
        (void)fprintf(stderr, "%s: rotation from the axis images: %s\n", path, status_name(s));
        return 1;
    }
    {
        ccal_real R3[9];
        s = ccal_corner_r1w(R3, r->rot.R, (ccal_real)(cf->psi_deg * DEG2RAD),
                            (ccal_real)(cf->phi_deg * DEG2RAD), 0, 0);
        if (s == CCAL_OK) {
            s = ccal_fukada_angles(&r->a3[0], &r->a3[1], &r->a3[2], R3);
        }
        if (s != CCAL_OK) {
            (void)fprintf(stderr, "%s: frame-3 rotation: %s\n", path, status_name(s));
            return 1;
        }
    }
    memset(&r->setup, 0, sizeof r->setup);
    r->setup.n = cf->npts;
    r->setup.X = r->X;
    r->setup.uv4 = r->uv4;
    r->setup.uv3 = cf->has_image3 ? r->uv3 : NULL;
    r->setup.rat = (ccal_real)cf->rat;
    if (cf->has_origin && cf->origin_is_point) {
        int o = corner_file_index(cf, cf->origin_id);
        r->setup.origin4[0] = r->uv4[2 * o];
        r->setup.origin4[1] = r->uv4[2 * o + 1];
    } else if (cf->has_origin) {
        r->setup.origin4[0] = (ccal_real)cf->origin_uv[0];
        r->setup.origin4[1] = (ccal_real)cf->origin_uv[1];
    }
    memcpy(r->setup.R4w, r->rot.R, sizeof r->setup.R4w);
    r->setup.psi = (ccal_real)(cf->psi_deg * DEG2RAD);
    r->setup.phi = (ccal_real)(cf->phi_deg * DEG2RAD);
    r->setup.method = cf->radial ? CCAL_TWOPOINT_RADIAL : CCAL_TWOPOINT_FULL;
    memset(&cfg, 0, sizeof cfg);
    cfg.fratio_max = (ccal_real)cf->fratio;
    cfg.t_min_mm = (ccal_real)cf->t_min_mm;
    cfg.t_min_count = cf->t_min_count;
    cfg.rcond_min = 0; /* the library's default */
    for (k = 0; k < cf->ncand; k++) {
        cand[k] = corner_file_index(cf, cf->cand[k]);
    }
    s = ccal_corner_screen(r->pairs, MAXPAIRS, &r->npairs, &r->best, &r->setup, cand, cf->ncand, &cfg);
    if (s != CCAL_OK && s != CCAL_E_NO_SOLUTION) {
        (void)fprintf(stderr, "%s: pair screening: %s\n", path, status_name(s));
        return 1;
    }
    r->have_summary = ccal_corner_summarise(&r->summary, r->pairs, r->npairs) == CCAL_OK;
    if (cf->has_pair) {
        int i = corner_file_index(cf, cf->pair[0]), j = corner_file_index(cf, cf->pair[1]);
        s = ccal_corner_pair_solve(&r->chosen, &r->setup, i, j, &cfg);
        if (s != CCAL_OK) {
            (void)fprintf(stderr, "%s: the named pair (%d,%d): %s\n", path, cf->pair[0], cf->pair[1],
                    status_name(s));
            return 1;
        }
        r->chosen_named = 1;
    } else if (r->best >= 0) {
        r->chosen = r->pairs[r->best];
        r->chosen_named = 0;
    } else {
        return NO_PAIR; /* reported by the caller after the pair table */
    }
    s = ccal_corner_reproject(r->calc4, r->diff4, cf->has_image3 ? r->calc3 : NULL,
                              cf->has_image3 ? r->diff3 : NULL, &r->setup, &r->chosen);
    if (s != CCAL_OK) {
        (void)fprintf(stderr, "%s: reprojection of the reported pair: %s\n", path, status_name(s));
        return 1;
    }
    /* consistency: the reported pair's mean |residual| against the mean
     * |error| of Gaussian noise of the stated sigma, E|e| = sigma sqrt(2/pi) */
    {
        const ccal_corner_pair_t *p = &r->chosen;
        double m = ((double)p->mean4[0] + (double)p->mean4[1]) / 2.0;
        if (cf->has_image3) {
            m = (m + ((double)p->mean3[0] + (double)p->mean3[1]) / 2.0) / 2.0;
        }
        r->consistency = m / (cf->sigma_px * sqrt(2.0 / 3.14159265358979323846));
        r->consistent = r->consistency <= CONSISTENCY_MAX;
    }
    /* refinement of f and pose over all points (reported, never fatal) */
    r->ref4_status = ccal_corner_refine(&r->ref4, &r->ws, &r->setup, &r->chosen, 4, NULL);
    r->ref3_status = cf->has_image3 ? ccal_corner_refine(&r->ref3, &r->ws, &r->setup, &r->chosen, 3, NULL)
                                    : CCAL_E_INVALID;
    return 0;
}

static int pid(const run *r, int index)
{
    return r->cf.id[index];
}

/* ---- JSON ---- */

static void jnum(double v)
{
    tool_jnum(stdout, v);
}

static void jvec(const ccal_real *v, int n)
{
    int k;
    printf("[");
    for (k = 0; k < n; k++) {
        if (k) {
            printf(", ");
        }
        jnum((double)v[k]);
    }
    printf("]");
}

static void json_pair(const run *r, const ccal_corner_pair_t *p, int full)
{
    printf("{\"i\": %d, \"j\": %d, \"status\": \"%s\", \"T4\": ", pid(r, p->i), pid(r, p->j),
           status_name(p->status));
    jvec(p->f4.T, 3);
    printf(", \"f4\": ");
    jnum((double)p->f4.f);
    if (r->cf.has_image3) {
        printf(", \"T3\": ");
        jvec(p->f3.T, 3);
        printf(", \"f3\": ");
        jnum((double)p->f3.f);
    } else {
        printf(", \"T3\": null, \"f3\": null");
    }
    printf(", \"accepted\": %s, \"conditioning\": {\"denom37_4\": ", p->accepted ? "true" : "false");
    jnum((double)p->f4.denom37);
    printf(", \"denom37_rel_4\": ");
    jnum((double)p->f4.denom37_rel);
    printf(", \"rcond4\": ");
    jnum((double)p->f4.rcond);
    if (r->cf.has_image3) {
        printf(", \"denom37_rel_3\": ");
        jnum((double)p->f3.denom37_rel);
        printf(", \"rcond3\": ");
        jnum((double)p->f3.rcond);
    }
    printf("}, \"mean_abs_px\": {\"image4\": ");
    jvec(p->mean4, 2);
    if (r->cf.has_image3) {
        printf(", \"image3\": ");
        jvec(p->mean3, 2);
    }
    printf("}, \"score\": ");
    jnum((double)p->score);
    if (full) {
        printf(", \"Tr4\": ");
        jvec(p->f4.Tr, 3);
        if (r->cf.has_image3) {
            printf(", \"s3\": ");
            jvec(p->f3.s, 3);
            printf(", \"t3\": ");
            jvec(p->f3.t3, 3);
            printf(", \"t3_residual\": ");
            jnum((double)p->f3.t3_residual);
            printf(", \"t4_world\": ");
            jvec(p->f3.t4w, 3);
            printf(", \"t3_world\": ");
            jvec(p->f3.t3w, 3);
        }
    }
    printf("}");
}

static void json_refined(ccal_status st, const ccal_corner_refined_t *q)
{
    printf("{\"status\": \"%s\"", status_name(st));
    if (st == CCAL_OK || st == CCAL_E_NOT_CONVERGED) {
        printf(", \"parameters\": \"f, pose (centre 0 0 and rat fixed)\", \"iterations\": %d",
               q->res.iterations);
        printf(", \"f\": ");
        jnum((double)q->fk.fx);
        printf(", \"T\": ");
        jvec(q->fk.pose.T, 3);
        printf(", \"R\": ");
        jvec(q->fk.pose.R, 9);
        printf(", \"mean_abs_px\": ");
        jvec(q->mean_abs, 2);
        printf(", \"rms_px\": ");
        jnum((double)q->res.rms_px);
        if (st == CCAL_OK) {
            printf(", \"sigma_f\": ");
            jnum((double)q->sigma_f);
            printf(", \"sigma_T\": [");
            jnum(sqrt((double)q->covT[0]));
            printf(", ");
            jnum(sqrt((double)q->covT[4]));
            printf(", ");
            jnum(sqrt((double)q->covT[8]));
            printf("], \"cov_T\": ");
            jvec(q->covT, 9);
            printf(", \"residual_variance_px2\": ");
            jnum((double)q->s2);
            printf(", \"covariance\": \"estimated from the residuals\"");
        }
    }
    printf("}");
}

/* --image: what was found in the photo, how it was matched, and the
 * camera in OpenCV's convention */
static void json_photo(const run *r)
{
    static const char *axis[3] = {"x", "y", "z"};
    const ccal_cornerimg_result *im = &r->img;
    const ccal_cornerimg_match_t *m = &r->match;
    const ccal_cornerimg_junction *J = &im->junction[m->junction];
    ccal_camera c;
    const ccal_camera *cam = photo_camera(r, &c);
    int a, k, first = 1;
    printf(", \"image\": {\"file\": ");
    tool_jstr(stdout, r->image_path);
    printf(", \"width\": %d, \"height\": %d}, \"vertex_px\": ", r->w, r->h);
    jvec(J->vertex, 2);
    printf(", \"edges_px\": {");
    for (a = 0; a < 3; a++) {
        printf("%s\"%s\": ", a ? ", " : "", axis[a]);
        jvec(J->edge[m->axis_edge[a]], 2);
    }
    printf("}, \"edge_points\": {");
    for (a = 0; a < 3; a++) {
        printf("%s\"%s\": %d", a ? ", " : "", axis[a], J->edge_points[m->axis_edge[a]]);
    }
    printf("}, \"edge_rms_px\": {");
    for (a = 0; a < 3; a++) {
        printf("%s\"%s\": ", a ? ", " : "", axis[a]);
        jnum((double)J->edge_rms[m->axis_edge[a]]);
    }
    printf("}, \"marks\": [");
    for (k = 0; k < r->nknown; k++) {
        if (m->det[k] < 0) {
            continue;
        }
        printf("%s{\"id\": %d, \"u\": ", first ? "" : ", ", r->known_id[k]);
        first = 0;
        jnum((double)im->mark[m->det[k]][0]);
        printf(", \"v\": ");
        jnum((double)im->mark[m->det[k]][1]);
        printf(", \"predicted_px\": ");
        jnum((double)m->err[k]);
        printf(", \"next_px\": ");
        if (m->next[k] < (ccal_real)4 * (ccal_real)r->gate) {
            jnum((double)m->next[k]);
        } else {
            printf("null"); /* none within 4 gates */
        }
        printf("}");
    }
    printf("], \"unmatched_ids\": [");
    for (k = 0, first = 1; k < r->nknown; k++) {
        if (m->det[k] < 0) {
            printf("%s%d", first ? "" : ", ", r->known_id[k]);
            first = 0;
        }
    }
    printf("], \"detections_px\": [");
    for (k = 0; k < im->nmarks; k++) {
        printf("%s", k ? ", " : "");
        jvec(im->mark[k], 2);
    }
    printf("], \"assignment\": {\"cost_px\": ");
    jnum((double)m->cost);
    printf(", \"axes_runner_up_px\": ");
    jnum((double)m->cost_axes);
    printf(", \"marks_runner_up_px\": ");
    jnum((double)m->cost_marks);
    printf(", \"junction_runner_up_px\": ");
    jnum((double)m->cost_junction);
    printf(", \"junction\": %d, \"junctions\": %d, \"hypotheses\": %d, \"matched\": %d}, \"camera\": ",
           m->junction, im->njunctions, m->hypotheses, m->matched);
    if (cam != NULL) {
        double C[3];
        printf("{\"fx\": ");
        jnum((double)cam->f);
        printf(", \"fy\": ");
        jnum((double)cam->f * (double)cam->p);
        printf(", \"cx\": ");
        jnum((double)cam->cu);
        printf(", \"cy\": ");
        jnum((double)cam->cv);
        printf(", \"rvec\": ");
        jvec(cam->r, 3);
        printf(", \"tvec\": ");
        jvec(cam->t, 3);
        lens_centre(cam, C);
        printf("}, \"lens_centre_mm\": [");
        jnum(C[0]);
        printf(", ");
        jnum(C[1]);
        printf(", ");
        jnum(C[2]);
        printf("]");
    } else {
        printf("null, \"lens_centre_mm\": null");
    }
}

static void print_json(const run *r)
{
    const corner_file *cf = &r->cf;
    int k, i;
    printf("{\"format\": \"ccal-corner 1\", \"rat\": ");
    jnum(cf->rat);
    printf(", \"psi_deg\": ");
    jnum(cf->psi_deg);
    printf(", \"phi_deg\": ");
    jnum(cf->phi_deg);
    printf(", \"method\": \"%s\"", cf->radial ? "radial" : "full");
    printf(", \"rotation4_deg\": {\"alpha\": ");
    jnum((double)r->rot.alpha * RAD2DEG);
    printf(", \"beta\": ");
    jnum((double)r->rot.beta * RAD2DEG);
    printf(", \"gamma\": ");
    jnum((double)r->rot.gamma * RAD2DEG);
    printf("}, \"rotation3_deg\": ");
    if (cf->has_image3) {
        printf("{\"alpha\": ");
        jnum((double)r->a3[0] * RAD2DEG);
        printf(", \"beta\": ");
        jnum((double)r->a3[1] * RAD2DEG);
        printf(", \"gamma\": ");
        jnum((double)r->a3[2] * RAD2DEG);
        printf("}");
    } else {
        printf("null");
    }
    printf(", \"R4w\": ");
    jvec(r->rot.R, 9);
    printf(", \"image_unit_vectors\": ");
    jvec(r->rot.dirs, 6);
    printf(", \"candidates\": [");
    for (k = 0; k < r->rot.ncand; k++) {
        const ccal_corner_candidate *c = &r->rot.cand[k];
        printf("%s{\"alpha\": ", k ? ", " : "");
        jnum((double)c->alpha * RAD2DEG);
        printf(", \"beta\": ");
        jnum((double)c->beta * RAD2DEG);
        printf(", \"gamma\": ");
        jnum((double)c->gamma * RAD2DEG);
        printf(", \"projected_unit_vectors\": ");
        jvec(c->proj, 6);
        printf(", \"min_cos\": ");
        jnum((double)c->min_cos);
        printf(", \"chosen\": %s}", k == r->rot.chosen ? "true" : "false");
    }
    printf("], \"chosen_candidate\": %d, \"rotation_conditioning\": {\"sign_margin\": ",
           r->rot.chosen + 1);
    jnum((double)r->rot.sign_margin);
    printf(", \"runner_up\": ");
    jnum((double)r->rot.runner_up);
    printf(", \"min_sine\": ");
    jnum((double)r->rot.min_sine);
    printf("}, \"pairs\": [");
    for (k = 0; k < r->npairs; k++) {
        if (k) {
            printf(", ");
        }
        json_pair(r, &r->pairs[k], 0);
    }
    printf("], \"best\": ");
    if (r->chosen_named || r->best >= 0) {
        json_pair(r, &r->chosen, 1);
        printf(", \"best_is\": \"%s\"", r->chosen_named ? "named in the file" : "best-ranked accepted pair");
        printf(", \"residual_mean_px\": {\"image4\": ");
        jvec(r->chosen.mean4, 2);
        printf(", \"image3\": ");
        if (cf->has_image3) {
            jvec(r->chosen.mean3, 2);
        } else {
            printf("null");
        }
        printf("}, \"residuals\": [");
        for (i = 0; i < cf->npts; i++) {
            printf("%s{\"id\": %d, \"calc4\": ", i ? ", " : "", cf->id[i]);
            jvec(r->calc4 + 2 * i, 2);
            printf(", \"meas4\": ");
            jvec(r->uv4 + 2 * i, 2);
            printf(", \"diff4\": ");
            jvec(r->diff4 + 2 * i, 2);
            if (cf->has_image3) {
                printf(", \"calc3\": ");
                jvec(r->calc3 + 2 * i, 2);
                printf(", \"meas3\": ");
                jvec(r->uv3 + 2 * i, 2);
                printf(", \"diff3\": ");
                jvec(r->diff3 + 2 * i, 2);
            }
            printf("}");
        }
        printf("]");
    } else {
        printf("null, \"residual_mean_px\": null, \"residuals\": null");
    }
    printf(", \"consistency\": {\"sigma_px\": ");
    jnum(cf->sigma_px);
    printf(", \"ratio\": ");
    jnum(r->consistency);
    printf(", \"limit\": ");
    jnum(CONSISTENCY_MAX);
    printf(", \"consistent\": %s}", r->consistent ? "true" : "false");
    printf(", \"refined\": {\"image4\": ");
    json_refined(r->ref4_status, &r->ref4);
    printf(", \"image3\": ");
    if (cf->has_image3) {
        json_refined(r->ref3_status, &r->ref3);
    } else {
        printf("null");
    }
    printf("}");
    printf(", \"lens\": ");
    if (r->has_cal && r->ref4_status == CCAL_OK) {
        const ccal_camera *c = &r->lens_cam;
        printf("{\"status\": \"%s\", \"parameters\": \"f, pose (principal point, fy / fx and the lens "
               "from the camera file)\", \"iterations\": %d, \"f\": ",
               status_name(r->lens_status), r->lens_res.iterations);
        jnum((double)c->f);
        printf(", \"rvec\": ");
        jvec(c->r, 3);
        printf(", \"tvec\": ");
        jvec(c->t, 3);
        printf(", \"rms_px\": ");
        jnum((double)r->lens_res.rms_px);
        printf("}");
    } else {
        printf("null");
    }
    printf(", \"accepted_summary\": ");
    if (r->have_summary) {
        printf("{\"naccepted\": %d, \"mean_abs_px\": {\"image4\": ", r->summary.naccepted);
        jvec(r->summary.mean4, 2);
        printf(", \"image3\": ");
        if (cf->has_image3) {
            jvec(r->summary.mean3, 2);
        } else {
            printf("null");
        }
        printf("}, \"most_near\": ");
        if (r->summary.most_near >= 0) {
            const ccal_corner_pair_t *mn = &r->pairs[r->summary.most_near];
            printf("{\"i\": %d, \"j\": %d, \"ratio\": ", pid(r, mn->i), pid(r, mn->j));
            jnum((double)r->summary.most_near_ratio);
            printf("}, \"mean_abs_T4_minus_T3\": ");
            jvec(r->summary.mean_dT, 3);
        } else {
            printf("null, \"mean_abs_T4_minus_T3\": null");
        }
        printf("}");
    } else {
        printf("null");
    }
    if (r->photo) {
        json_photo(r);
    }
    printf("}\n");
}

/* ---- text report ---- */

static void print_refined(const char *name, ccal_status st, const ccal_corner_refined_t *q)
{
    if (st != CCAL_OK && st != CCAL_E_NOT_CONVERGED) {
        printf("  %s: %s\n", name, status_name(st));
        return;
    }
    printf("  %s: %s after %d iterations; mean |residual| (%.4f, %.4f) px, RMS %.4f px\n", name,
           status_name(st), q->res.iterations, (double)q->mean_abs[0], (double)q->mean_abs[1],
           (double)q->res.rms_px);
    if (st == CCAL_OK) {
        printf("           f %.3f +- %.3f px; T (%.3f, %.3f, %.3f) +- (%.3f, %.3f, %.3f) mm\n",
               (double)q->fk.fx, (double)q->sigma_f, (double)q->fk.pose.T[0],
               (double)q->fk.pose.T[1], (double)q->fk.pose.T[2], sqrt((double)q->covT[0]),
               sqrt((double)q->covT[4]), sqrt((double)q->covT[8]));
    } else {
        printf("           f %.3f px; T (%.3f, %.3f, %.3f) mm (iteration cap reached)\n",
               (double)q->fk.fx, (double)q->fk.pose.T[0], (double)q->fk.pose.T[1],
               (double)q->fk.pose.T[2]);
    }
}

/* --image: the photo's corner, the matching and its clarity, the camera */
static void text_photo(const run *r)
{
    static const char axis[3] = {'X', 'Y', 'Z'};
    const ccal_cornerimg_result *im = &r->img;
    const ccal_cornerimg_match_t *m = &r->match;
    const ccal_cornerimg_junction *J = &im->junction[m->junction];
    ccal_camera c;
    const ccal_camera *cam = photo_camera(r, &c);
    int a, k;
    printf("  photo %s (%dx%d): vertex (%.2f, %.2f) px (junction %d of %d found); %d edge points, %d lines\n",
           r->image_path, r->w, r->h, (double)J->vertex[0], (double)J->vertex[1], m->junction + 1, im->njunctions,
           im->points, im->lines);
    for (a = 0; a < 3; a++) {
        const int e = m->axis_edge[a];
        printf("  edge %c: direction (%.5f, %.5f), %d points, rms %.3f px\n", axis[a], (double)J->edge[e][0],
               (double)J->edge[e][1], J->edge_points[e], (double)J->edge_rms[e]);
    }
    printf("  %d dark marks found (below grey %d), %d of %d known marks matched; cost %.3f px, the best\n"
           "  with the edges given to the axes otherwise %.3f px, with other marks %.3f px, at another\n"
           "  junction %.3f px (%d hypotheses)\n",
           im->nmarks, im->mark_level, m->matched, r->nknown, (double)m->cost, (double)m->cost_axes,
           (double)m->cost_marks, (double)m->cost_junction, m->hypotheses);
    for (k = 0; k < r->nknown; k++) {
        if (m->det[k] >= 0 && m->next[k] < (ccal_real)4 * (ccal_real)r->gate) { /* the library's cap */
            printf("    mark %d at (%.2f, %.2f) px, %.2f px from its prediction (the next detection %.2f)\n",
                   r->known_id[k], (double)im->mark[m->det[k]][0], (double)im->mark[m->det[k]][1],
                   (double)m->err[k], (double)m->next[k]);
        } else if (m->det[k] >= 0) {
            printf("    mark %d at (%.2f, %.2f) px, %.2f px from its prediction (no other detection within %.2f)\n",
                   r->known_id[k], (double)im->mark[m->det[k]][0], (double)im->mark[m->det[k]][1],
                   (double)m->err[k], 4 * r->gate);
        } else {
            printf("    mark %d not found\n", r->known_id[k]);
        }
    }
    if (cam != NULL) {
        double C[3];
        lens_centre(cam, C);
        printf("  camera (OpenCV): fx %.3f fy %.3f cx %.3f cy %.3f px, rvec (%.6f, %.6f, %.6f),\n"
               "  tvec (%.3f, %.3f, %.3f) mm; lens centre (%.2f, %.2f, %.2f) mm\n",
               (double)cam->f, (double)cam->f * (double)cam->p, (double)cam->cu, (double)cam->cv,
               (double)cam->r[0], (double)cam->r[1], (double)cam->r[2], (double)cam->t[0], (double)cam->t[1],
               (double)cam->t[2], C[0], C[1], C[2]);
    }
    printf("\n");
}

static void print_text(const run *r, const char *path)
{
    const corner_file *cf = &r->cf;
    int k, i;
    const ccal_corner_pair_t *p = &r->chosen;
    printf("ccal-corner: %s\n", path);
    if (r->photo) {
        text_photo(r);
    }
    printf("  %d points, rat %.4f, psi %.6f deg, phi %.6f deg, method %s%s\n\n", cf->npts, cf->rat,
           cf->psi_deg, cf->phi_deg, cf->radial ? "radial (eq 24)" : "full (4 unknowns)",
           cf->has_image3 ? ", image 3 given" : "");
    printf("Rotation from the corner (App. B)\n");
    printf("  image unit vectors (u, rat v): X (%.6f, %.6f)  Y (%.6f, %.6f)  Z (%.6f, %.6f)\n",
           (double)r->rot.dirs[0], (double)r->rot.dirs[1], (double)r->rot.dirs[2],
           (double)r->rot.dirs[3], (double)r->rot.dirs[4], (double)r->rot.dirs[5]);
    printf("  cand   alpha'      beta'      gamma'    min cos   projected unit vectors X, Y, Z\n");
    for (k = 0; k < r->rot.ncand; k++) {
        const ccal_corner_candidate *c = &r->rot.cand[k];
        printf("  A%d%s %10.6f %10.6f %10.6f  %+8.5f  (%+.6f %+.6f) (%+.6f %+.6f) (%+.6f %+.6f)\n",
               k + 1, k == r->rot.chosen ? "*" : " ", (double)c->alpha * RAD2DEG,
               (double)c->beta * RAD2DEG, (double)c->gamma * RAD2DEG, (double)c->min_cos,
               (double)c->proj[0], (double)c->proj[1], (double)c->proj[2], (double)c->proj[3],
               (double)c->proj[4], (double)c->proj[5]);
    }
    printf("  chosen A%d: frame 4 alpha' %.6f beta' %.6f gamma' %.6f deg\n", r->rot.chosen + 1,
           (double)r->rot.alpha * RAD2DEG, (double)r->rot.beta * RAD2DEG,
           (double)r->rot.gamma * RAD2DEG);
    if (cf->has_image3) {
        printf("            frame 3 alpha  %.6f beta  %.6f gamma  %.6f deg\n",
               (double)r->a3[0] * RAD2DEG, (double)r->a3[1] * RAD2DEG, (double)r->a3[2] * RAD2DEG);
    }
    printf("  conditioning: sign margin %.4f (1 = exact), runner-up %.4f, smallest axis-pair sine %.4f\n\n",
           (double)r->rot.sign_margin, (double)r->rot.runner_up, (double)r->rot.min_sine);

    printf("Pairs (§7; * accepted: f4, f3 > 0, f ratio <= %.3g, |T| >= %.0f mm in %d directions)\n",
           cf->fratio > 0 ? cf->fratio : 1.5, cf->t_min_mm > 0 ? cf->t_min_mm : 500.0,
           cf->t_min_count > 0 ? cf->t_min_count : 2);
    printf("    i   j         f4        T4x        T4y        T4z  rcond4");
    if (cf->has_image3) {
        printf("         f3        T3x        T3y        T3z  rcond3");
    }
    printf("   score\n");
    for (k = 0; k < r->npairs; k++) {
        const ccal_corner_pair_t *q = &r->pairs[k];
        if (q->status != CCAL_OK) {
            printf("  %3d %3d  %s\n", pid(r, q->i), pid(r, q->j), status_name(q->status));
            continue;
        }
        printf("%s %3d %3d %10.3f %10.3f %10.3f %10.3f %6.4f", q->accepted ? "*" : " ", pid(r, q->i),
               pid(r, q->j), (double)q->f4.f, (double)q->f4.T[0], (double)q->f4.T[1],
               (double)q->f4.T[2], (double)q->f4.rcond);
        if (cf->has_image3) {
            printf(" %10.3f %10.3f %10.3f %10.3f %6.4f", (double)q->f3.f, (double)q->f3.T[0],
                   (double)q->f3.T[1], (double)q->f3.T[2], (double)q->f3.rcond);
        }
        printf(" %7.3f\n", (double)q->score);
    }
    if (r->have_summary) {
        printf("  %d accepted; over them mean |diff| image 4 (%.6f, %.6f)", r->summary.naccepted,
               (double)r->summary.mean4[0], (double)r->summary.mean4[1]);
        if (cf->has_image3) {
            printf(", image 3 (%.6f, %.6f)", (double)r->summary.mean3[0], (double)r->summary.mean3[1]);
        }
        printf("\n");
        if (r->summary.most_near >= 0) {
            const ccal_corner_pair_t *mn = &r->pairs[r->summary.most_near];
            printf("  most near (f4, f3): (%d,%d) ratio %.6f; mean |T4 - T3| (%.6f, %.6f, %.6f)\n",
                   pid(r, mn->i), pid(r, mn->j), (double)r->summary.most_near_ratio,
                   (double)r->summary.mean_dT[0], (double)r->summary.mean_dT[1],
                   (double)r->summary.mean_dT[2]);
        }
    }
    printf("  ranking: accepted pairs by mean |diff| over all points, u and v, both images; best (%d,%d)\n\n",
           r->best >= 0 ? pid(r, r->pairs[r->best].i) : 0, r->best >= 0 ? pid(r, r->pairs[r->best].j) : 0);

    printf("Solution from pair (%d,%d) (%s)%s\n", pid(r, p->i), pid(r, p->j),
           r->chosen_named ? "named in the file" : "best-ranked", p->accepted ? "" : "  NOT ACCEPTED by the screening");
    printf("  frame 4: f4x %.6f px  T4 (%.6f, %.6f, %.6f) mm  (T.r1, T.r2, T.r3) (%.6f, %.6f, %.6f)\n",
           (double)p->f4.f, (double)p->f4.T[0], (double)p->f4.T[1], (double)p->f4.T[2],
           (double)p->f4.Tr[0], (double)p->f4.Tr[1], (double)p->f4.Tr[2]);
    printf("           reciprocal condition %.5f; eq (37) denominator %.4f (relative %+.4f)\n",
           (double)p->f4.rcond, (double)p->f4.denom37, (double)p->f4.denom37_rel);
    if (cf->has_image3) {
        printf("  frame 3: f3x %.6f px  T3 (%.6f, %.6f, %.6f) mm\n", (double)p->f3.f,
               (double)p->f3.T[0], (double)p->f3.T[1], (double)p->f3.T[2]);
        printf("           s = t3 (I - R43) fitted (%.4f, %.4f, %.4f); t3 (paper's choice s (I - R43)^T)"
               " (%.4f, %.4f, %.4f)\n",
               (double)p->f3.s[0], (double)p->f3.s[1], (double)p->f3.s[2], (double)p->f3.t3[0],
               (double)p->f3.t3[1], (double)p->f3.t3[2]);
        printf("           |t3 (I - R43) - s| / |s| = %.3f: t3's component along the rotation axis is"
               " not observable from one rotation\n",
               (double)p->f3.t3_residual);
        printf("           (t4) world (%.4f, %.4f, %.4f), (t3) world (%.4f, %.4f, %.4f)\n",
               (double)p->f3.t4w[0], (double)p->f3.t4w[1], (double)p->f3.t4w[2],
               (double)p->f3.t3w[0], (double)p->f3.t3w[1], (double)p->f3.t3w[2]);
    }
    printf("\nResiduals (calculated - measured, raw px)\n");
    printf("   id   calc u4   calc v4   meas u4   meas v4    du4     dv4");
    if (cf->has_image3) {
        printf("    calc u3   calc v3   meas u3   meas v3    du3     dv3");
    }
    printf("\n");
    for (i = 0; i < cf->npts; i++) {
        printf("  %3d %9.3f %9.3f %9.3f %9.3f %7.3f %7.3f", cf->id[i], (double)r->calc4[2 * i],
               (double)r->calc4[2 * i + 1], (double)r->uv4[2 * i], (double)r->uv4[2 * i + 1],
               (double)r->diff4[2 * i], (double)r->diff4[2 * i + 1]);
        if (cf->has_image3) {
            printf("  %9.3f %9.3f %9.3f %9.3f %7.3f %7.3f", (double)r->calc3[2 * i],
                   (double)r->calc3[2 * i + 1], (double)r->uv3[2 * i], (double)r->uv3[2 * i + 1],
                   (double)r->diff3[2 * i], (double)r->diff3[2 * i + 1]);
        }
        printf("\n");
    }
    printf("  mean |diff|: image 4 (%.6f, %.6f)", (double)p->mean4[0], (double)p->mean4[1]);
    if (cf->has_image3) {
        printf(", image 3 (%.6f, %.6f)", (double)p->mean3[0], (double)p->mean3[1]);
    }
    printf("\n");
    printf("  consistency: mean |diff| is %.2f times the mean |error| of noise with sigma %g px"
           " (limit %.0f)%s\n",
           r->consistency, cf->sigma_px, CONSISTENCY_MAX,
           r->consistent ? "" : ": INCONSISTENT, the data do not fit the model (axes, ids, rat?)");
    printf("\nRefined over all %d points (Gauss-Newton on f and pose; image centre (0, 0) and rat fixed;\n"
           "  standard deviations from the covariance, with the noise estimated from the residuals)\n",
           cf->npts);
    print_refined("image 4", r->ref4_status, &r->ref4);
    if (cf->has_image3) {
        print_refined("image 3", r->ref3_status, &r->ref3);
    }
    if (r->ref4_status == CCAL_OK) {
        /* which answer to use */
        const double f = (double)r->ref4.fk.fx, sf = (double)r->ref4.sigma_f, f4 = (double)r->chosen.f4.f;
        printf("\nUse the refined image-4 camera (what --out writes): it fits all %d points, the pair's\n"
               "  closed form only two of them exactly. Its f is %.0f +- %.0f px (%.0f %%); the closed-form\n"
               "  f4 = %.0f px of pair (%d,%d) lies %.1f sigma from it.\n",
               cf->npts, f, sf, 100 * sf / f, f4, pid(r, r->chosen.i), pid(r, r->chosen.j), fabs(f4 - f) / sf);
        if (sf > 0.1 * f) {
            printf("  f is poorly determined by these points: f and the distance trade off when the points\n"
                   "  span a small angle; points farther apart (or a known f) would fix it.\n");
        }
    }
    if (r->has_cal && r->ref4_status == CCAL_OK) {
        const ccal_camera *c = &r->lens_cam;
        printf("\nWith lens (image 4 on the file's raw pixels through the camera's lens; principal point,\n"
               "  fy / fx and the lens fixed): %s after %d iterations, RMS %.4f px\n",
               status_name(r->lens_status), r->lens_res.iterations, (double)r->lens_res.rms_px);
        printf("  f %.6f px; rvec (%.9f, %.9f, %.9f); tvec (%.6f, %.6f, %.6f) mm\n", (double)c->f,
               (double)c->r[0], (double)c->r[1], (double)c->r[2], (double)c->t[0], (double)c->t[1],
               (double)c->t[2]);
    }
}

/* ---- SVG ---- */

/* One image: measured (ring) and calculated (cross) points and the
 * difference magnified by a stated round factor, in a panel at one scale
 * fitted to the points, pixel axes (u right, v down, from the image
 * centre), a scale bar and point ids. */
static void svg_panel(FILE *f, const run *r, int image3, double bx, double by, double side)
{
    const corner_file *cf = &r->cf;
    const ccal_real *meas = image3 ? r->uv3 : r->uv4;
    const ccal_real *calc = image3 ? r->calc3 : r->calc4;
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300}, dmax = 0, mag = 1;
    char buf[96];
    plot_panel p;
    int i, k;
    for (i = 0; i < cf->npts; i++) {
        for (k = 0; k < 2; k++) {
            lo[k] = fmin(lo[k], fmin((double)meas[2 * i + k], (double)calc[2 * i + k]));
            hi[k] = fmax(hi[k], fmax((double)meas[2 * i + k], (double)calc[2 * i + k]));
        }
        dmax = fmax(dmax, hypot((double)(calc[2 * i] - meas[2 * i]), (double)(calc[2 * i + 1] - meas[2 * i + 1])));
    }
    plot_fit(&p, bx, by, side, side, lo, hi, 1, 1);
    /* the largest difference drawn at about 4 % of the panel, if smaller */
    if (dmax > 0 && dmax < 0.04 * (p.x1 - p.x0)) {
        mag = plot_round(0.04 * (p.x1 - p.x0) / dmax);
    }
    (void)snprintf(buf, sizeof buf, "image %d", image3 ? 3 : 4);
    plot_text(f, bx, by - 12, 14, "start", "title", buf);
    plot_axes(f, &p, "u (px, right of the image centre)", "v (px, below the image centre)");
    plot_scale_bar(f, &p, "px");
    for (i = 0; i < cf->npts; i++) {
        const double mu = plot_px(&p, (double)meas[2 * i]), mv = plot_py(&p, (double)meas[2 * i + 1]);
        const double cu = plot_px(&p, (double)calc[2 * i]), cv = plot_py(&p, (double)calc[2 * i + 1]);
        (void)fprintf(f, "<circle class='mark' cx='%.2f' cy='%.2f' r='3.5' fill='none' stroke='#1f5fbf'/>\n", mu, mv);
        (void)fprintf(f, "<path class='mark' d='M%.2f %.2fh8M%.2f %.2fv8' stroke='#000'/>\n", cu - 4, cv, cu,
                      cv - 4);
        (void)fprintf(f, "<line class='mark' x1='%.2f' y1='%.2f' x2='%.2f' y2='%.2f' stroke='#d22' "
                         "stroke-width='1.5'/>\n",
                      mu, mv, mu + mag * (cu - mu), mv + mag * (cv - mv));
        (void)snprintf(buf, sizeof buf, "%d", cf->id[i]);
        plot_text(f, mu + 5, mv - 5, 9, "start", "label", buf);
    }
    {
        plot_key keys[3] = {{"ring", "#1f5fbf", "measured (id)"}, {"cross", "#000", "calculated"}, {"line", "#d22", ""}};
        (void)snprintf(buf, sizeof buf, "calculated - measured, %g x", mag);
        keys[2].label = buf;
        plot_legend(f, bx, by + side + 55, keys, 3);
    }
}

static int write_svg(const run *r, const char *file)
{
    const double side = 420, gap = 90, top = 40;
    FILE *f = fopen(file, "w");
    int panels = r->cf.has_image3 ? 2 : 1;
    char buf[160];
    if (f == NULL) {
        perror(file);
        return -1;
    }
    plot_begin(f, 70 + (side + gap) * panels, top + side + 125);
    svg_panel(f, r, 0, 70, top, side);
    if (panels == 2) {
        svg_panel(f, r, 1, 70 + side + gap, top, side);
    }
    (void)snprintf(buf, sizeof buf, "pair (%d,%d): f4 %.3f px, T4 (%.1f, %.1f, %.1f) mm", pid(r, r->chosen.i),
                   pid(r, r->chosen.j), (double)r->chosen.f4.f, (double)r->chosen.f4.T[0],
                   (double)r->chosen.f4.T[1], (double)r->chosen.f4.T[2]);
    plot_text(f, 70, top + side + 112, 12, "start", "caption", buf);
    plot_end(f);
    if (tool_close_written(f, "ccal-corner", file) != 0) {
        return -1;
    }
    return 0;
}

static const tool_opt OPTS_[] = {{"--json", 0}, {"--svg", 1},   {"--camera", 1}, {"--out", 1},
                                 {"--ros", 0},  {"--image", 1}, {"--marks", 1},  {"--gate", 1}};

int main(int argc, char **argv)
{
    {
        int rc_ = tool_args("ccal-corner", &argc, &argv, OPTS_, (int)(sizeof OPTS_ / sizeof OPTS_[0]));
        if (rc_ != 0) {
            return rc_;
        }
    }
    const char *path = NULL, *svg = NULL, *out = NULL, *campath = NULL, *photo = NULL, *marks = NULL;
    int json = 0, ros = 0, i, rc;
    double gate = 0;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(argv[i], "--json") == 0) {
            json = 1;
        } else if (strcmp(argv[i], "--svg") == 0 && i + 1 < argc) {
            svg = argv[++i];
        } else if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            out = argv[++i];
        } else if (strcmp(argv[i], "--camera") == 0 && i + 1 < argc) {
            campath = argv[++i];
        } else if (strcmp(argv[i], "--ros") == 0) {
            ros = 1;
        } else if (strcmp(argv[i], "--image") == 0 && i + 1 < argc) {
            photo = argv[++i];
        } else if (strcmp(argv[i], "--marks") == 0 && i + 1 < argc) {
            marks = argv[++i];
        } else if (strcmp(argv[i], "--gate") == 0 && i + 1 < argc) {
            if (!tool_parse_double(argv[++i], 1e-6, 1e6, &gate)) {
                (void)fprintf(stderr, "ccal-corner: --gate: '%s' is not a number in 1e-6..1e6\n", argv[i]);
                return 2;
            }
        } else if (argv[i][0] == '-' || path != NULL) {
            (void)fprintf(stderr, "ccal-corner: unexpected argument '%s'\n\n", argv[i]);
            usage(stderr);
            return 2;
        } else {
            path = argv[i];
        }
    }
    if ((path == NULL) == (photo == NULL) || (photo == NULL) != (marks == NULL) || (ros && out == NULL)) {
        if (photo != NULL && path != NULL) {
            (void)fprintf(stderr, "ccal-corner: an observation file or --image, not both\n\n");
        } else if ((photo == NULL) != (marks == NULL)) {
            (void)fprintf(stderr, "ccal-corner: --image and --marks go together\n\n");
        }
        usage(stderr);
        return 2;
    }
    if (campath != NULL) {
        if (camfile_read(&R.cal, "ccal-corner", campath) != 0) {
            return 2;
        }
        R.has_cal = 1;
    }
    if (photo != NULL) {
        rc = photo_load(&R, photo, marks, gate);
        if (rc != 0) {
            return rc;
        }
        path = photo;
    } else if (corner_file_read(&R.cf, path) != 0) {
        return 2;
    }
    if (campath != NULL) {
        rc = undistort_points(&R, campath, path);
        if (rc != 0) {
            return rc;
        }
    }
    if (photo != NULL) {
        rc = photo_dirs(&R);
        if (rc != 0) {
            return rc;
        }
    }
    rc = solve(&R, path);
    if (rc == 0 && R.has_cal && R.ref4_status == CCAL_OK) {
        refine_through_lens(&R);
    }
    if (rc == NO_PAIR) {
        (void)fprintf(stderr, "%s: no pair of candidate points passed the screening\n", path);
        return 1;
    }
    if (rc != 0) {
        return rc; /* the reason is printed */
    }
    if (json) {
        print_json(&R);
    } else {
        print_text(&R, path);
    }
    if (svg != NULL && write_svg(&R, svg) != 0) {
        return 2;
    }
    if (out != NULL) {
        camfile cam;
        if (R.ref4_status != CCAL_OK) {
            (void)fprintf(stderr, "ccal-corner: %s: the refinement gave %s; no camera written\n", out,
                          ccal_status_str(R.ref4_status));
            return 1;
        }
        memset(&cam, 0, sizeof cam);
        cam.cam = R.ref4.cam;
        if (R.photo && !R.has_cal) { /* the photo's own pixels */
            cam.cam.cu += (ccal_real)R.centre[0];
            cam.cam.cv += (ccal_real)R.centre[1];
            cam.cam.width = R.w;
            cam.cam.height = R.h;
        }
        if (R.has_cal) {
            if (R.lens_status != CCAL_OK) {
                (void)fprintf(stderr, "ccal-corner: %s: the refinement through the lens gave %s; no camera written\n",
                              out, ccal_status_str(R.lens_status));
                return 1;
            }
            cam.cam = R.lens_cam;
        }
        cam.has_pose = 1;
        if (camfile_write(&cam, ros ? CAMFILE_ROS : CAMFILE_OPENCV, "ccal-corner", out) != 0) {
            return 2;
        }
    }
    if (tool_close_stdout("ccal-corner") != 0) {
        return 2;
    }
    if (!R.consistent) {
        (void)fprintf(stderr,
                "%s: the residuals are %.1f times the noise expected from sigma_px %g: the data do not"
                " fit the model (check the axes, the point ids and rat)\n",
                path, R.consistency, R.cf.sigma_px);
        return 1;
    }
    return 0;
}
