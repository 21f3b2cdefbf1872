/* SPDX-License-Identifier: MIT */
/* Reader of the ccal-triangulate input file (see tri_file.h). */
#include "tri_file.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int perr(const char *path, int line, const char *what, const char *arg)
{
    (void)fprintf(stderr, "%s:%d: %s%s%s\n", path, line, what, arg ? ": " : "", arg ? arg : "");
    return -1;
}

static int dnum(const char *path, int line, const char *s, double *out)
{
    char *end;
    errno = 0;
    *out = strtod(s, &end);
    if (*s == '\0' || *end != '\0' || errno != 0 || !isfinite(*out)) {
        return perr(path, line, "not a finite number", s);
    }
    return 0;
}

static int inum(const char *path, int line, const char *s, int *out)
{
    char *end;
    long v;
    errno = 0;
    v = strtol(s, &end, 10);
    if (*s == '\0' || *end != '\0' || errno != 0 || v < -1000000000L || v > 1000000000L) {
        return perr(path, line, "not an integer", s);
    }
    *out = (int)v;
    return 0;
}

static int cam_index(const tri_input *in, const char *name)
{
    int j;
    for (j = 0; j < in->ncam; j++) {
        if (strcmp(in->cam_name[j], name) == 0) {
            return j;
        }
    }
    return -1;
}

static int point_index(const tri_input *in, int id)
{
    int i;
    for (i = 0; i < in->nknown; i++) {
        if (in->known_id[i] == id) {
            return i;
        }
    }
    for (i = 0; i < in->nunk; i++) {
        if (in->unk_id[i] == id) {
            return in->nknown + i;
        }
    }
    return -1;
}

static int track_index(const tri_input *in, const char *name)
{
    int t;
    for (t = 0; t < in->ntrk; t++) {
        if (strcmp(in->trk_name[t], name) == 0) {
            return t;
        }
    }
    return -1;
}

static int want(const char *path, int line, int n, int expected, const char *key)
{
    char msg[96];
    if (n == expected) {
        return 0;
    }
    (void)snprintf(msg, sizeof msg, "'%s' takes %d fields", key, expected - 1);
    return perr(path, line, msg, NULL);
}

int tri_file_read(tri_input *in, FILE *f, const char *path)
{
    char buf[1024];
    int line = 0, header = 0, ended = 0;
    /* observations name points by id; resolved after reading */
    static int obs_cam[MAXOBS], obs_id[MAXOBS], obs_line[MAXOBS];
    static double obs_uv[MAXOBS][2];
    int k;
    memset(in, 0, sizeof *in);
    in->sigma_px = 1.0 / sqrt(12.0);
    in->calibrate = 1;
    while (fgets(buf, sizeof buf, f) != NULL) {
        char *tok[MAXTOK + 1], *p, *hash;
        int n = 0;
        line++;
        if (strchr(buf, '\n') == NULL && !feof(f)) {
            return perr(path, line, "line longer than 1023 characters", NULL);
        }
        if ((hash = strchr(buf, '#')) != NULL) {
            *hash = '\0';
        }
        for (p = strtok(buf, " \t\r\n"); p != NULL && n <= MAXTOK; p = strtok(NULL, " \t\r\n")) {
            tok[n++] = p;
        }
        if (n == 0) {
            continue;
        }
        if (n > MAXTOK) {
            return perr(path, line, "too many fields", NULL);
        }
        if (ended) {
            return perr(path, line, "text after 'end'", tok[0]);
        }
        if (!header) {
            int v;
            if (n != 2 || strcmp(tok[0], "ccal-triangulate") != 0 || inum(path, line, tok[1], &v) != 0) {
                return perr(path, line, "the file must start with 'ccal-triangulate VERSION'", NULL);
            }
            if (v != 1) {
                return perr(path, line, "unsupported version (this tool reads version 1)", tok[1]);
            }
            header = 1;
            continue;
        }
        if (strcmp(tok[0], "board_centre") == 0) {
            if (want(path, line, n, 2, tok[0]) || dnum(path, line, tok[1], &in->board_centre)) {
                goto bad;
            }
            in->has_board = 1;
        } else if (strcmp(tok[0], "sigma_px") == 0) {
            if (want(path, line, n, 2, tok[0]) || dnum(path, line, tok[1], &in->sigma_px)) {
                goto bad;
            }
            if (in->sigma_px < 0) {
                perr(path, line, "sigma_px must be >= 0", tok[1]);
                goto bad;
            }
        } else if (strcmp(tok[0], "coords") == 0) {
            /* board: (XGB, ZGB) of eq (5); camera: (X, Z) of eq (4), centred, Z up */
            if (want(path, line, n, 2, tok[0])) {
                goto bad;
            }
            if (strcmp(tok[1], "board") == 0) {
                in->camera_coords = 0;
            } else if (strcmp(tok[1], "camera") == 0) {
                in->camera_coords = 1;
            } else {
                perr(path, line, "coords is 'board' or 'camera'", tok[1]);
                goto bad;
            }
        } else if (strcmp(tok[0], "unit") == 0) {
            /* the length unit of every position (for the reports and pictures) */
            if (want(path, line, n, 2, tok[0])) {
                goto bad;
            }
            if (strlen(tok[1]) >= NAMELEN) {
                perr(path, line, "unit name too long", tok[1]);
                goto bad;
            }
            memcpy(in->unit, tok[1], strlen(tok[1]) + 1);
        } else if (strcmp(tok[0], "calibrate") == 0) {
            if (want(path, line, n, 2, tok[0])) {
                goto bad;
            }
            if (strcmp(tok[1], "yes") == 0) {
                in->calibrate = 1;
            } else if (strcmp(tok[1], "no") == 0) {
                in->calibrate = 0;
            } else {
                perr(path, line, "calibrate is 'yes' or 'no'", tok[1]);
                goto bad;
            }
        } else if (strcmp(tok[0], "camera") == 0) {
            int j = in->ncam;
            double v[7];
            if (n != 3 && n != 9) {
                perr(path, line, "'camera NAME Ox Oy Oz theta phi alpha B' or 'camera NAME dlt'", NULL);
                goto bad;
            }
            if (j == MAXCAM) {
                perr(path, line, "more cameras than CCAL_MAX_CAMERAS", NULL);
                goto bad;
            }
            if (strlen(tok[1]) >= NAMELEN || cam_index(in, tok[1]) >= 0) {
                perr(path, line, "camera name too long or used twice", tok[1]);
                goto bad;
            }
            memcpy(in->cam_name[j], tok[1], strlen(tok[1]) + 1); /* length checked above */
            if (n == 3) {
                if (strcmp(tok[2], "dlt") != 0) {
                    perr(path, line, "expected 'dlt' or seven numbers", tok[2]);
                    goto bad;
                }
                in->cam_dlt[j] = 1;
            } else {
                for (k = 0; k < 7; k++) {
                    if (dnum(path, line, tok[2 + k], &v[k])) {
                        goto bad;
                    }
                }
                if (!(v[6] > 0)) {
                    perr(path, line, "B must be positive", tok[8]);
                    goto bad;
                }
                in->cam[j].O[0] = (ccal_real)v[0];
                in->cam[j].O[1] = (ccal_real)v[1];
                in->cam[j].O[2] = (ccal_real)v[2];
                in->cam[j].theta = (ccal_real)v[3];
                in->cam[j].phi = (ccal_real)v[4];
                in->cam[j].alpha = (ccal_real)v[5];
                in->cam[j].B = (ccal_real)v[6];
            }
            in->ncam++;
        } else if (strcmp(tok[0], "known") == 0 || strcmp(tok[0], "unknown") == 0) {
            int unk = tok[0][0] == 'u', id;
            double v[3];
            if (want(path, line, n, 5, tok[0]) || inum(path, line, tok[1], &id)) {
                goto bad;
            }
            for (k = 0; k < 3; k++) {
                if (dnum(path, line, tok[2 + k], &v[k])) {
                    goto bad;
                }
            }
            if (point_index(in, id) >= 0) {
                perr(path, line, "duplicate point id", tok[1]);
                goto bad;
            }
            if (unk) {
                if (in->nunk == MAXUNK) {
                    perr(path, line, "more unknown points than CCAL_MAX_UNKNOWN_POINTS", NULL);
                    goto bad;
                }
                in->unk_id[in->nunk] = id;
                for (k = 0; k < 3; k++) {
                    in->Xu[3 * in->nunk + k] = (ccal_real)v[k];
                }
                in->nunk++;
            } else {
                if (in->nknown == MAXKNOWN) {
                    perr(path, line, "more than 256 known points", NULL);
                    goto bad;
                }
                in->known_id[in->nknown] = id;
                for (k = 0; k < 3; k++) {
                    in->Xk[3 * in->nknown + k] = (ccal_real)v[k];
                }
                in->nknown++;
            }
        } else if (strcmp(tok[0], "obs") == 0) {
            int j;
            if (want(path, line, n, 5, tok[0])) {
                goto bad;
            }
            if ((j = cam_index(in, tok[1])) < 0) {
                perr(path, line, "unknown camera (cameras come before observations)", tok[1]);
                goto bad;
            }
            if (in->nobs == MAXOBS) {
                perr(path, line, "too many observations", NULL);
                goto bad;
            }
            obs_cam[in->nobs] = j;
            obs_line[in->nobs] = line;
            if (inum(path, line, tok[2], &obs_id[in->nobs]) || dnum(path, line, tok[3], &obs_uv[in->nobs][0]) ||
                dnum(path, line, tok[4], &obs_uv[in->nobs][1])) {
                goto bad;
            }
            for (k = 0; k < in->nobs; k++) {
                if (obs_cam[k] == j && obs_id[k] == obs_id[in->nobs]) {
                    char msg[96];
                    (void)snprintf(msg, sizeof msg, "camera %s already observes point %d (line %d)", tok[1],
                             obs_id[k], obs_line[k]);
                    perr(path, line, "duplicate observation", msg);
                    goto bad;
                }
            }
            in->nobs++;
        } else if (strcmp(tok[0], "track") == 0) {
            int t, j;
            tobs *o;
            if (want(path, line, n, 6, tok[0])) {
                goto bad;
            }
            if ((j = cam_index(in, tok[2])) < 0) {
                perr(path, line, "unknown camera (cameras come before tracks)", tok[2]);
                goto bad;
            }
            if ((t = track_index(in, tok[1])) < 0) {
                if (in->ntrk == MAXTRK || strlen(tok[1]) >= NAMELEN) {
                    perr(path, line, "too many tracks, or the name is too long", tok[1]);
                    goto bad;
                }
                memcpy(in->trk_name[in->ntrk], tok[1], strlen(tok[1]) + 1); /* length checked above */
                t = in->ntrk++;
            }
            if (in->ntobs == MAXTOBS) {
                perr(path, line, "too many track observations", NULL);
                goto bad;
            }
            o = &in->to[in->ntobs];
            o->track = t;
            o->cam = j;
            if (inum(path, line, tok[3], &o->frame) || dnum(path, line, tok[4], &o->uv[0]) ||
                dnum(path, line, tok[5], &o->uv[1])) {
                goto bad;
            }
            for (k = 0; k < in->ntobs; k++) {
                if (in->to[k].track == t && in->to[k].cam == j && in->to[k].frame == o->frame) {
                    perr(path, line, "duplicate track observation (same track, camera and frame)", tok[1]);
                    goto bad;
                }
            }
            in->ntobs++;
        } else if (strcmp(tok[0], "line") == 0) {
            int t;
            if (want(path, line, n, 2, tok[0])) {
                goto bad;
            }
            if ((t = track_index(in, tok[1])) < 0) {
                perr(path, line, "unknown track (tracks come before line requests)", tok[1]);
                goto bad;
            }
            in->trk_line[t] = 1;
        } else if (strcmp(tok[0], "end") == 0 && n == 1) {
            ended = 1;
        } else {
            perr(path, line, "unknown key", tok[0]);
            goto bad;
        }
    }
    line++;
    if (!header) {
        return perr(path, line, "empty file (expected 'ccal-triangulate 1')", NULL);
    }
    if (!ended) {
        return perr(path, line, "truncated: the file does not end with 'end'", NULL);
    }
    if (in->camera_coords) {
        /* (X, Z) of eq (4) are board coordinates with centre 0 and v = -Z */
        if (in->has_board) {
            return perr(path, line, "'coords camera' takes no 'board_centre'", NULL);
        }
        in->board_centre = 0;
        in->has_board = 1;
        for (k = 0; k < in->nobs; k++) {
            obs_uv[k][1] = -obs_uv[k][1];
        }
        for (k = 0; k < in->ntobs; k++) {
            in->to[k].uv[1] = -in->to[k].uv[1];
        }
    }
    if (!in->has_board) {
        return perr(path, line, "missing 'board_centre' (or 'coords camera')", NULL);
    }
    if (in->ncam < 1) {
        return perr(path, line, "no camera", NULL);
    }
    for (k = 0; k < in->nobs; k++) {
        int p = point_index(in, obs_id[k]);
        if (p < 0) {
            return perr(path, obs_line[k], "observation of a point that is not listed", NULL);
        }
        in->obs[k].cam = obs_cam[k];
        in->obs[k].point = p;
        in->obs[k].uv[0] = (ccal_real)obs_uv[k][0];
        in->obs[k].uv[1] = (ccal_real)obs_uv[k][1];
    }
    return 0;
bad:
    return -1;
}

