/* SPDX-License-Identifier: MIT */
/* Reader of ccal-serial's scene file (see scene_file.h). */
#define _POSIX_C_SOURCE 200809L
#include "scene_file.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>


/* One whole field as a finite number (or an integer in lo..hi). */
static int field_num(const char *t, double *v)
{
    char *e;
    errno = 0;
    *v = strtod(t, &e);
    return errno == 0 && e != t && *e == '\0' && isfinite(*v);
}

static int scene_err(const char *path, int lineno, const char *what)
{
    (void)fprintf(stderr, "ccal-serial: %s:%d: %s\n", path, lineno, what);
    return 0;
}

/* Lines of any length (getline); every field is checked whole. */
int scene_file_read(scene *sc, FILE *f, const char *path)
{
    char *line = NULL;
    size_t cap = 0;
    int lineno = 0, have_cam = 0, ok = 1;
    sc->n = 0;
    memset(&sc->cam, 0, sizeof sc->cam); /* no lens in a scene file */
    while (ok && getline(&line, &cap, f) >= 0) {
        char *tok[12], *h = strchr(line, '#'), *p;
        double a[10];
        int n = 0, k;
        long id;
        lineno++;
        if (h != NULL) {
            *h = '\0';
        }
        for (p = strtok(line, " \t\r\n"); p != NULL && n < 12; p = strtok(NULL, " \t\r\n")) {
            tok[n++] = p;
        }
        if (n == 0) {
            continue;
        }
        if (strcmp(tok[0], "camera") == 0) {
            ccal_camera_prep prep;
            if (n != 11) {
                ok = scene_err(path, lineno, "'camera' takes 10 numbers: CU CV F P R0 R1 R2 T0 T1 T2");
                break;
            }
            for (k = 0; k < 10 && ok; k++) {
                ok = field_num(tok[1 + k], &a[k]) || scene_err(path, lineno, "not a finite number");
            }
            if (!ok) {
                break;
            }
            sc->cam.cu = (ccal_real)a[0];
            sc->cam.cv = (ccal_real)a[1];
            sc->cam.f = (ccal_real)a[2];
            sc->cam.p = (ccal_real)a[3];
            for (k = 0; k < 3; k++) {
                sc->cam.r[k] = (ccal_real)a[4 + k];
                sc->cam.t[k] = (ccal_real)a[7 + k];
            }
            if (ccal_camera_prepare(&prep, &sc->cam) != CCAL_OK) {
                ok = scene_err(path, lineno, "not a valid camera (F and P must be positive, |r| at most 1000)");
                break;
            }
            if (have_cam) {
                ok = scene_err(path, lineno, "a second 'camera' line");
                break;
            }
            have_cam = 1;
        } else if (strcmp(tok[0], "mark") == 0) {
            char *e;
            if (n != 5) {
                ok = scene_err(path, lineno, "'mark' takes an id and 3 numbers: ID X Y Z");
                break;
            }
            errno = 0;
            id = strtol(tok[1], &e, 10);
            if (errno != 0 || e == tok[1] || *e != '\0' || id < 0 || id > 65534) {
                ok = scene_err(path, lineno, "a mark id is an integer in 0..65534");
                break;
            }
            for (k = 0; k < 3 && ok; k++) {
                ok = field_num(tok[2 + k], &a[k]) || scene_err(path, lineno, "not a finite number");
            }
            for (k = 0; k < sc->n && ok; k++) {
                ok = sc->id[k] != (int)id || scene_err(path, lineno, "duplicate mark id");
            }
            if (ok && sc->n == MAX_MARKS) {
                ok = scene_err(path, lineno, "too many marks");
            }
            if (!ok) {
                break;
            }
            sc->id[sc->n] = (int)id;
            for (k = 0; k < 3; k++) {
                sc->X[3 * sc->n + k] = (ccal_real)a[k];
            }
            sc->n++;
        } else {
            ok = scene_err(path, lineno, "not a camera or mark line");
        }
    }
    free(line);
    if (!ok) {
        return 0;
    }
    if (!have_cam || sc->n < 3) {
        (void)fprintf(stderr, "ccal-serial: %s: needs a camera line and at least 3 marks\n", path);
        return 0;
    }
    return 1;
}

