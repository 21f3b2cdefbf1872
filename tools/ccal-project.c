/* SPDX-License-Identifier: MIT */
/* ccal-project: projects world points through a camera file's camera (with
 * its lens and pose), or through cameras in Kaneko & Ikemoto 2002's
 * parameterisation compared with reference image coordinates (the README
 * demo: Table 2 from Table 1's cameras). Host tool. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ccal/ccal.h"
#include "camera_file.h"
#include "csv.h"
#include "args.h"
#include "out.h"

#define MAXCAM 16
#define MAXPT 256

static void usage(FILE *f)
{
    (void)fprintf(f,
        "usage: ccal-project [--json] --camera CAMERA.yaml [--out FILE.yaml [--ros]] [POINTS.csv]\n"
        "       ccal-project [--json] [--compare OBS.csv] --kaneko CAMERAS.csv POINTS.csv\n"
        "\n"
        "  --camera CAMERA.yaml POINTS.csv\n"
        "      projects every point through the camera of an OpenCV (FileStorage) or\n"
        "      ROS (camera_info) YAML file, lens included, at the file's pose (rvec,\n"
        "      tvec: x_cam = R(rvec) X + tvec, OpenCV's convention), and prints id, u, v\n"
        "      in pixels. POINTS.csv columns: id,X,Y,Z (world units of tvec).\n"
        "      --json: {\"points\": [{\"id\", \"u\", \"v\"}]}, and {\"id\", \"status\"} for a\n"
        "      point that cannot be projected (behind the camera, beyond the lens's\n"
        "      valid radius).\n"
        "  --out FILE.yaml  also write the camera read (converted: OpenCV YAML, or ROS\n"
        "      camera_info with --ros); POINTS.csv is then optional\n"
        "  Without --camera: every point of POINTS.csv through every camera of\n"
        "  CAMERAS.csv with the Kaneko & Ikemoto 2002 model (eq 1, 4, 5: 512 x 512\n"
        "  image board, centre 255.5), printing the image-board coordinates XGB, ZGB.\n"
        "\n"
        "  --kaneko CAMERAS.csv POINTS.csv\n"
        "      CAMERAS.csv columns: camera,Ox,Oy,Oz,theta,phi,alpha,B\n"
        "        (lens centre, rotations about Z, X, Y in rad, magnification B = C f in px)\n"
        "      POINTS.csv columns: id,x,y,z  (other columns are ignored)\n"
        "  --compare OBS.csv\n"
        "      reference values, columns: id,camera,xgb6,zgb6[,xgb_px,zgb_px]; the\n"
        "      report adds the differences and the largest |difference|\n"
        "  --json   one JSON object instead of the table\n"
        "  --help   this text\n"
        "\n"
        "'#' lines are comments. Exit status: 0 ok, 1 a point could not be\n"
        "projected (behind a camera, beyond the valid radius), 2 bad usage or input\n"
        "(message names file:line).\n"
        "Example: ccal-project --compare data/kaneko2002/observations.csv \\\n"
        "           --kaneko data/kaneko2002/cameras.csv data/kaneko2002/points.csv\n");
}

typedef struct proj {
    double u, v;
    double u_ref, v_ref, u_px, v_px;
    int point_id;
    int cam;
    int has_ref;
    int has_px;
} proj;

/* --camera: the points of pt_path (may be NULL) through the camera file's
 * camera; out (may be NULL): the camera written again */
static int camera_mode(const char *cam_file, const char *pt_path, int json, const char *out, int ros)
{
    camfile cf;
    csv_table pt;
    ccal_camera_prep prep;
    int rc = 0, ci[4] = {-1, -1, -1, -1}, k, first = 1;
    size_t r, c;
    static const char *names[4][2] = {{"id", "id"}, {"X", "x"}, {"Y", "y"}, {"Z", "z"}};
    if (camfile_read(&cf, "ccal-project", cam_file) != 0) {
        return 2;
    }
    if (out != NULL && camfile_write(&cf, ros ? CAMFILE_ROS : CAMFILE_OPENCV, "ccal-project", out) != 0) {
        return 2;
    }
    if (pt_path == NULL) {
        return 0;
    }
    if (!cf.has_pose) {
        (void)fprintf(stderr, "ccal-project: %s: no pose (rvec, tvec) to project with\n", cam_file);
        return 2;
    }
    if (ccal_camera_prepare(&prep, &cf.cam) != CCAL_OK || csv_read(&pt, pt_path) != 0) {
        return 2;
    }
    for (k = 0; k < 4; k++) {
        for (c = 0; c < pt.ncols; c++) {
            if (strcmp(pt.header[c], names[k][0]) == 0 || strcmp(pt.header[c], names[k][1]) == 0) {
                ci[k] = (int)c;
            }
        }
        if (ci[k] < 0) {
            (void)fprintf(stderr, "ccal-project: %s: no column '%s'\n", pt_path, names[k][0]);
            csv_free(&pt);
            return 2;
        }
    }
    for (r = 0; r < pt.nrows; r++) {
        double v[3];
        int id;
        if (csv_int(&pt, r, ci[0], -1000000000L, 1000000000L, &id) != 0 || csv_double(&pt, r, ci[1], &v[0]) != 0 ||
            csv_double(&pt, r, ci[2], &v[1]) != 0 || csv_double(&pt, r, ci[3], &v[2]) != 0) {
            csv_free(&pt);
            return 2;
        }
    }
    if (json) {
        (void)printf("{\"camera\": ");
        tool_jstr(stdout, cam_file);
        (void)printf(", \"points\": [");
    }
    for (r = 0; r < pt.nrows; r++) {
        ccal_real X[3], uv[2];
        double v[3];
        int id;
        ccal_status s;
        (void)csv_int(&pt, r, ci[0], -1000000000L, 1000000000L, &id);
        for (k = 0; k < 3; k++) {
            (void)csv_double(&pt, r, ci[1 + k], &v[k]);
            X[k] = (ccal_real)v[k];
        }
        s = ccal_camera_project_prepared(&prep, X, uv, NULL, NULL, NULL);
        if (s != CCAL_OK) {
            rc = 1;
        }
        if (json) {
            (void)printf("%s\n  {\"id\": %d, ", first ? "" : ",", id);
            if (s == CCAL_OK) {
                tool_jkey(stdout, "\"u\": ", (double)uv[0]);
                tool_jkey(stdout, ", \"v\": ", (double)uv[1]);
            } else {
                (void)printf("\"status\": ");
                tool_jstr(stdout, ccal_status_str(s));
            }
            (void)printf("}");
        } else if (s == CCAL_OK) {
            (void)printf("%d %.17g %.17g\n", id, (double)uv[0], (double)uv[1]);
        } else {
            (void)printf("%d %s\n", id, ccal_status_str(s));
        }
        first = 0;
    }
    if (json) {
        (void)printf("\n]}\n");
    }
    csv_free(&pt);
    if (tool_close_stdout("ccal-project") != 0) {
        return 2;
    }
    return rc;
}

static const tool_opt OPTS_[] = {{"--json", 0}, {"--compare", 1}, {"--camera", 1}, {"--out", 1}, {"--ros", 0}, {"--kaneko", 2}};

int main(int argc, char **argv)
{
    {
        int rc_ = tool_args("ccal-project", &argc, &argv, OPTS_, (int)(sizeof OPTS_ / sizeof OPTS_[0]));
        if (rc_ != 0) {
            return rc_;
        }
    }
    const char *cam_path = NULL, *pt_path = NULL, *obs_path = NULL, *cam_file = NULL, *out_path = NULL;
    int json = 0, ros = 0, i, rc = 0;
    csv_table ct, pt, ot;
    const char *cam_names[MAXCAM]; /* cells of ct, alive to the end */
    ccal_camera cams[MAXCAM];
    ccal_kaneko_camera kcs[MAXCAM];
    int pt_ids[MAXPT];
    double pts[MAXPT][3];
    memset(cams, 0, sizeof cams);
    static proj out[MAXCAM * MAXPT];
    size_t ncam, npt, nout = 0, r, c;
    double worst = 0;

    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(argv[i], "--json") == 0) {
            json = 1;
        } else if (strcmp(argv[i], "--compare") == 0 && i + 1 < argc) {
            obs_path = argv[++i];
        } else if (strcmp(argv[i], "--camera") == 0 && i + 1 < argc) {
            cam_file = argv[++i];
        } else if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            out_path = argv[++i];
        } else if (strcmp(argv[i], "--ros") == 0) {
            ros = 1;
        } else if (argv[i][0] != '-' && cam_path == NULL && pt_path == NULL) {
            pt_path = argv[i]; /* POINTS.csv of --camera */
        } else if (strcmp(argv[i], "--kaneko") == 0 && i + 2 < argc) {
            cam_path = argv[++i];
            pt_path = argv[++i];
        } else {
            (void)fprintf(stderr, "ccal-project: unexpected argument '%s'\n\n", argv[i]);
            usage(stderr);
            return 2;
        }
    }
    if (cam_file != NULL) {
        if (cam_path != NULL || obs_path != NULL || (pt_path == NULL && out_path == NULL) ||
            (ros && out_path == NULL)) {
            (void)fprintf(stderr, "ccal-project: --camera FILE takes POINTS.csv and/or --out FILE "
                                  "(not --kaneko, --compare)\n\n");
            usage(stderr);
            return 2;
        }
        return camera_mode(cam_file, pt_path, json, out_path, ros);
    }
    if (out_path != NULL || ros || (pt_path != NULL && cam_path == NULL)) {
        (void)fprintf(stderr, "ccal-project: --out, --ros and a lone POINTS.csv need --camera\n\n");
        usage(stderr);
        return 2;
    }
    if (cam_path == NULL) {
        (void)fprintf(stderr, "ccal-project: --camera CAMERA.yaml POINTS.csv or --kaneko CAMERAS.csv POINTS.csv is required\n\n");
        usage(stderr);
        return 2;
    }
    if (csv_read(&ct, cam_path) != 0) {
        return 2;
    }
    if (csv_read(&pt, pt_path) != 0) {
        csv_free(&ct);
        return 2;
    }
    {
        static const char *cols[] = {"Ox", "Oy", "Oz", "theta", "phi", "alpha", "B"};
        int ci[7], cn = csv_col(&ct, "camera");
        int px = csv_col(&pt, "x"), py = csv_col(&pt, "y"), pz = csv_col(&pt, "z");
        int pid = csv_col(&pt, "id");
        for (i = 0; i < 7; i++) {
            ci[i] = csv_col(&ct, cols[i]);
            if (ci[i] < 0) {
                rc = 2;
            }
        }
        if (cn < 0 || px < 0 || py < 0 || pz < 0 || pid < 0) {
            rc = 2;
        }
        if (ct.nrows == 0 || ct.nrows > MAXCAM || pt.nrows == 0 || pt.nrows > MAXPT) {
            (void)fprintf(stderr, "ccal-project: need 1..%d cameras and 1..%d points\n", MAXCAM, MAXPT);
            rc = 2;
        }
        for (r = 0; rc == 0 && r < ct.nrows; r++) {
            double v[7];
            ccal_status s;
            for (i = 0; i < 7; i++) {
                if (csv_double(&ct, r, ci[i], &v[i]) != 0) {
                    rc = 2;
                }
            }
            if (rc != 0) {
                break;
            }
            cam_names[r] = csv_cell(&ct, r, cn);
            for (c = 0; c < r; c++) {
                if (strcmp(cam_names[c], cam_names[r]) == 0) {
                    (void)fprintf(stderr, "%s:%d: camera '%s' is listed twice\n", cam_path, ct.lineno[r],
                            cam_names[r]);
                    rc = 2;
                }
            }
            kcs[r].O[0] = (ccal_real)v[0];
            kcs[r].O[1] = (ccal_real)v[1];
            kcs[r].O[2] = (ccal_real)v[2];
            kcs[r].theta = (ccal_real)v[3];
            kcs[r].phi = (ccal_real)v[4];
            kcs[r].alpha = (ccal_real)v[5];
            kcs[r].B = (ccal_real)v[6];
            s = ccal_camera_from_kaneko(&cams[r], &kcs[r], (ccal_real)CCAL_KANEKO_BOARD_CENTRE);
            if (s != CCAL_OK) {
                (void)fprintf(stderr, "%s:%d: camera '%s': %s\n", cam_path, ct.lineno[r],
                        cam_names[r], ccal_status_str(s));
                rc = 2;
            }
        }
        for (r = 0; rc == 0 && r < pt.nrows; r++) {
            size_t q;
            if (csv_int(&pt, r, pid, -1000000000L, 1000000000L, &pt_ids[r]) != 0 ||
                csv_double(&pt, r, px, &pts[r][0]) != 0 ||
                csv_double(&pt, r, py, &pts[r][1]) != 0 || csv_double(&pt, r, pz, &pts[r][2]) != 0) {
                rc = 2;
                break;
            }
            for (q = 0; q < r; q++) {
                if (pt_ids[q] == pt_ids[r]) {
                    (void)fprintf(stderr, "%s:%d: point id %d is listed twice\n", pt_path, pt.lineno[r],
                            pt_ids[r]);
                    rc = 2;
                }
            }
        }
    }
    ncam = ct.nrows;
    npt = pt.nrows;
    for (r = 0; rc == 0 && r < npt; r++) {
        for (c = 0; c < ncam; c++) {
            ccal_real X[3], uv[2];
            ccal_status s;
            X[0] = (ccal_real)pts[r][0];
            X[1] = (ccal_real)pts[r][1];
            X[2] = (ccal_real)pts[r][2];
            s = ccal_camera_project(&cams[c], X, uv, NULL, NULL, NULL);
            if (s != CCAL_OK) {
                (void)fprintf(stderr, "ccal-project: point %d in camera %s: %s\n", pt_ids[r],
                        cam_names[c], ccal_status_str(s));
                rc = 1;
                break;
            }
            memset(&out[nout], 0, sizeof out[nout]);
            out[nout].point_id = pt_ids[r];
            out[nout].cam = (int)c;
            out[nout].u = (double)uv[0];
            out[nout].v = (double)uv[1];
            nout++;
        }
    }
    if (rc == 0 && obs_path != NULL) {
        if (csv_read(&ot, obs_path) != 0) {
            rc = 2;
        } else {
            int oi = csv_col(&ot, "id"), oc = csv_col(&ot, "camera");
            int ou = csv_col(&ot, "xgb6"), ov = csv_col(&ot, "zgb6");
            int opu = -1, opv = -1;
            size_t k;
            for (k = 0; k < ot.ncols; k++) {
                if (strcmp(ot.header[k], "xgb_px") == 0) {
                    opu = (int)k;
                }
                if (strcmp(ot.header[k], "zgb_px") == 0) {
                    opv = (int)k;
                }
            }
            if (oi < 0 || oc < 0 || ou < 0 || ov < 0) {
                rc = 2;
            }
            for (r = 0; rc == 0 && r < ot.nrows; r++) {
                double u6, v6, upx = 0, vpx = 0;
                int found = 0, idv;
                if (csv_int(&ot, r, oi, -1000000000L, 1000000000L, &idv) != 0 ||
                    csv_double(&ot, r, ou, &u6) != 0 ||
                    csv_double(&ot, r, ov, &v6) != 0 ||
                    (opu >= 0 && csv_double(&ot, r, opu, &upx) != 0) ||
                    (opv >= 0 && csv_double(&ot, r, opv, &vpx) != 0)) {
                    rc = 2;
                    break;
                }
                for (k = 0; k < nout; k++) {
                    if (out[k].point_id == idv &&
                        strcmp(cam_names[out[k].cam], csv_cell(&ot, r, oc)) == 0) {
                        out[k].has_ref = 1;
                        out[k].u_ref = u6;
                        out[k].v_ref = v6;
                        out[k].has_px = opu >= 0 && opv >= 0;
                        out[k].u_px = upx;
                        out[k].v_px = vpx;
                        if (fabs(out[k].u - u6) > worst) {
                            worst = fabs(out[k].u - u6);
                        }
                        if (fabs(out[k].v - v6) > worst) {
                            worst = fabs(out[k].v - v6);
                        }
                        found = 1;
                    }
                }
                if (!found) {
                    (void)fprintf(stderr, "%s:%d: point %d / camera '%s' is not among the projections\n",
                            obs_path, ot.lineno[r], idv, csv_cell(&ot, r, oc));
                    rc = 2;
                }
            }
            csv_free(&ot);
        }
    }
    if (rc == 0 && json) {
        printf("{\"model\": \"kaneko2002\", \"board_centre\": %.1f, \"cameras\": [",
               CCAL_KANEKO_BOARD_CENTRE);
        for (c = 0; c < ncam; c++) {
            const double v[7] = {(double)kcs[c].O[0], (double)kcs[c].O[1], (double)kcs[c].O[2],
                                 (double)kcs[c].theta, (double)kcs[c].phi, (double)kcs[c].alpha,
                                 (double)kcs[c].B};
            static const char *key[7] = {"", ", ", ", ", "], \"theta\": ", ", \"phi\": ",
                                         ", \"alpha\": ", ", \"B\": "};
            printf("%s{\"name\": ", c ? ", " : "");
            tool_jstr(stdout, cam_names[c]);
            printf(", \"O\": [");
            for (i = 0; i < 7; i++) {
                (void)fputs(key[i], stdout);
                tool_jnum(stdout, v[i]);
            }
            printf("}");
        }
        printf("], \"projections\": [");
        for (r = 0; r < nout; r++) {
            printf("%s{\"id\": %d, \"camera\": ", r ? ", " : "", out[r].point_id);
            tool_jstr(stdout, cam_names[out[r].cam]);
            printf(", \"xgb\": ");
            tool_jnum(stdout, out[r].u);
            printf(", \"zgb\": ");
            tool_jnum(stdout, out[r].v);
            if (out[r].has_ref) {
                printf(", \"xgb_ref\": ");
                tool_jnum(stdout, out[r].u_ref);
                printf(", \"zgb_ref\": ");
                tool_jnum(stdout, out[r].v_ref);
            }
            printf("}");
        }
        printf("]");
        if (obs_path != NULL) {
            printf(", \"max_abs_diff_px\": ");
            tool_jnum(stdout, worst);
        }
        printf("}\n");
    } else if (rc == 0) {
        printf("Kaneko & Ikemoto 2002 forward model (eq 1, 4, 5), image-board pixels\n");
        printf("cameras:\n");
        for (c = 0; c < ncam; c++) {
            printf("  %-3s O* = (%.5f, %.5f, %.5f) m  theta = %.5f  phi = %.5f  alpha = %.5f rad"
                   "  B = %.3f px\n",
                   cam_names[c], (double)kcs[c].O[0], (double)kcs[c].O[1], (double)kcs[c].O[2],
                   (double)kcs[c].theta, (double)kcs[c].phi, (double)kcs[c].alpha,
                   (double)kcs[c].B);
        }
        printf("\n point cam      XGB         ZGB");
        if (obs_path != NULL) {
            printf("     XGB ref     ZGB ref    dXGB      dZGB    px  round ok");
        }
        printf("\n");
        for (r = 0; r < nout; r++) {
            const proj *p = &out[r];
            printf(" %5d %-3s %11.5f %11.5f", p->point_id, cam_names[p->cam], p->u, p->v);
            if (p->has_ref) {
                printf(" %11.5f %11.5f %+9.2e %+9.2e", p->u_ref, p->v_ref, p->u - p->u_ref,
                       p->v - p->v_ref);
                if (p->has_px) {
                    int ok = floor(p->u + 0.5) == p->u_px && floor(p->v + 0.5) == p->v_px;
                    printf("  %3.0f,%3.0f %s", p->u_px, p->v_px, ok ? "yes" : "NO");
                }
            }
            printf("\n");
        }
        if (obs_path != NULL) {
            printf("\nlargest |model - reference| = %.2e px over %zu values\n", worst, 2 * nout);
        }
    }
    csv_free(&ct);
    csv_free(&pt);
    if (tool_close_stdout("ccal-project") != 0 && rc == 0) {
        rc = 2;
    }
    return rc;
}
