/* SPDX-License-Identifier: MIT */
/* Reader of the ccal-corner observation file (see docs/corner-file.md). */
#include "corner_file.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAXTOK 16
#define LINELEN 8192

typedef struct reader {
    const char *path;
    int line;
} reader;

static int fail(const reader *r, const char *what, const char *arg)
{
    (void)fprintf(stderr, "%s:%d: %s%s%s\n", r->path, r->line, what, arg ? ": " : "", arg ? arg : "");
    return -1;
}

static int split(char *s, char **tok)
{
    int n = 0;
    char *p = strtok(s, " \t\r\n");
    while (p != NULL) {
        tok[n++] = p; /* tok holds MAXTOK + 1 */
        if (n == MAXTOK + 1) {
            return n; /* the caller may go on with strtok(NULL, ...) */
        }
        p = strtok(NULL, " \t\r\n");
    }
    return n;
}

static int num(const reader *r, const char *s, double *out)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (*s == '\0' || *end != '\0' || errno != 0 || !isfinite(v)) {
        return fail(r, "not a finite number", s);
    }
    *out = v;
    return 0;
}

static int integer(const reader *r, const char *s, int *out)
{
    char *end;
    long v;
    errno = 0;
    v = strtol(s, &end, 10);
    if (*s == '\0' || *end != '\0' || errno != 0 || v < -1000000 || v > 1000000) {
        return fail(r, "not an integer", s);
    }
    *out = (int)v;
    return 0;
}

static int want(const reader *r, int n, int expected, const char *key)
{
    if (n != expected) {
        char msg[96];
        (void)snprintf(msg, sizeof msg, "'%s' takes %d value%s", key, expected - 1,
                 expected == 2 ? "" : "s");
        return fail(r, msg, NULL);
    }
    return 0;
}

int corner_file_index(const corner_file *cf, int id)
{
    int k;
    for (k = 0; k < cf->npts; k++) {
        if (cf->id[k] == id) {
            return k;
        }
    }
    return -1;
}

int corner_file_read(corner_file *cf, const char *path)
{
    FILE *f = fopen(path, "r");
    int rc;
    if (f == NULL) {
        memset(cf, 0, sizeof *cf);
        (void)fprintf(stderr, "%s: cannot open: %s\n", path, strerror(errno));
        return -1;
    }
    rc = corner_file_read_stream(cf, f, path);
    (void)fclose(f); /* read only */
    return rc;
}

int corner_file_read_stream(corner_file *cf, FILE *f, const char *path)
{
    static char buf[LINELEN];
    reader r;
    int in_points = 0, saw_end = 0, saw_header = 0, k;
    memset(cf, 0, sizeof *cf);
    r.path = path;
    r.line = 0;
    while (fgets(buf, sizeof buf, f) != NULL) {
        char *tok[MAXTOK + 1], *hash;
        int n, rc = 0;
        r.line++;
        if (strchr(buf, '\n') == NULL && !feof(f)) {
            rc = fail(&r, "line longer than 8191 characters", NULL);
            goto done;
        }
        hash = strchr(buf, '#');
        if (hash != NULL) {
            *hash = '\0';
        }
        n = split(buf, tok);
        if (n == 0) {
            continue;
        }
        if (n > MAXTOK && strcmp(tok[0], "candidates") != 0) {
            rc = fail(&r, "too many fields", NULL);
            goto done;
        }
        if (saw_end) {
            rc = fail(&r, "text after 'end'", tok[0]);
            goto done;
        }
        if (!saw_header) {
            if (strcmp(tok[0], "ccal-corner") != 0 || n != 2) {
                rc = fail(&r, "the file must start with 'ccal-corner VERSION'", NULL);
                goto done;
            }
            if (integer(&r, tok[1], &cf->version) != 0) {
                goto fail_out;
            }
            if (cf->version != CF_VERSION) {
                rc = fail(&r, "unsupported version (this tool reads version 1)", tok[1]);
                goto done;
            }
            saw_header = 1;
            continue;
        }
        if (in_points) {
            double v[7];
            int i, want_cols = cf->has_image3 ? 8 : 6;
            if (strcmp(tok[0], "end") == 0 && n == 1) {
                saw_end = 1;
                in_points = 0;
                continue;
            }
            if (cf->npts == 0) {
                if (n != 6 && n != 8) {
                    rc = fail(&r, "a point row is 'id X Y Z u4 v4' or 'id X Y Z u4 v4 u3 v3'", NULL);
                    goto done;
                }
                cf->has_image3 = (n == 8);
                want_cols = n;
            }
            if (n != want_cols) {
                rc = fail(&r, cf->has_image3 ? "expected 8 fields like the first point row"
                                             : "expected 6 fields like the first point row",
                          NULL);
                goto done;
            }
            if (cf->npts == CF_MAX_POINTS) {
                rc = fail(&r, "more than 256 points", NULL);
                goto done;
            }
            if (integer(&r, tok[0], &cf->id[cf->npts]) != 0) {
                goto fail_out;
            }
            if (corner_file_index(cf, cf->id[cf->npts]) >= 0) {
                rc = fail(&r, "duplicate point id", tok[0]);
                goto done;
            }
            for (i = 1; i < n; i++) {
                if (num(&r, tok[i], &v[i - 1]) != 0) {
                    goto fail_out;
                }
            }
            cf->X[cf->npts][0] = v[0];
            cf->X[cf->npts][1] = v[1];
            cf->X[cf->npts][2] = v[2];
            cf->uv4[cf->npts][0] = v[3];
            cf->uv4[cf->npts][1] = v[4];
            if (cf->has_image3) {
                cf->uv3[cf->npts][0] = v[5];
                cf->uv3[cf->npts][1] = v[6];
            }
            cf->npts++;
            continue;
        }
        if (strcmp(tok[0], "rat") == 0) {
            if (want(&r, n, 2, "rat") || num(&r, tok[1], &cf->rat)) {
                goto fail_out;
            }
            if (!(cf->rat > 0)) {
                rc = fail(&r, "rat must be positive", tok[1]);
                goto done;
            }
            cf->has_rat = 1;
        } else if (strcmp(tok[0], "psi_deg") == 0) {
            if (want(&r, n, 2, "psi_deg") || num(&r, tok[1], &cf->psi_deg)) {
                goto fail_out;
            }
            cf->has_psi = 1;
        } else if (strcmp(tok[0], "phi_deg") == 0) {
            if (want(&r, n, 2, "phi_deg") || num(&r, tok[1], &cf->phi_deg)) {
                goto fail_out;
            }
            cf->has_phi = 1;
        } else if (strcmp(tok[0], "axes") == 0) {
            if (want(&r, n, 7, "axes")) {
                goto fail_out;
            }
            for (k = 0; k < 6; k++) {
                if (integer(&r, tok[1 + k], &cf->axes[k])) {
                    goto fail_out;
                }
            }
            cf->has_axes = 1;
            cf->axes_line = r.line;
        } else if (strcmp(tok[0], "origin") == 0) {
            if (want(&r, n, 2, "origin") || integer(&r, tok[1], &cf->origin_id)) {
                goto fail_out;
            }
            cf->origin_is_point = 1;
            cf->has_origin = 1;
            cf->origin_line = r.line;
        } else if (strcmp(tok[0], "origin_uv") == 0) {
            if (want(&r, n, 3, "origin_uv") || num(&r, tok[1], &cf->origin_uv[0]) ||
                num(&r, tok[2], &cf->origin_uv[1])) {
                goto fail_out;
            }
            cf->origin_is_point = 0;
            cf->has_origin = 1;
            cf->origin_line = r.line;
        } else if (strcmp(tok[0], "candidates") == 0) {
            char *p;
            /* re-split without the token limit: candidates may be many */
            cf->ncand = 0;
            cf->cand_line = r.line;
            for (k = 1; k < n; k++) {
                if (cf->ncand == CF_MAX_POINTS) {
                    rc = fail(&r, "more than 256 candidates", NULL);
                    goto done;
                }
                if (integer(&r, tok[k], &cf->cand[cf->ncand])) {
                    goto fail_out;
                }
                cf->ncand++;
            }
            while (n > MAXTOK && (p = strtok(NULL, " \t\r\n")) != NULL) {
                if (cf->ncand == CF_MAX_POINTS) {
                    rc = fail(&r, "more than 256 candidates", NULL);
                    goto done;
                }
                if (integer(&r, p, &cf->cand[cf->ncand])) {
                    goto fail_out;
                }
                cf->ncand++;
            }
            if (cf->ncand < 2) {
                rc = fail(&r, "'candidates' needs at least two point ids", NULL);
                goto done;
            }
        } else if (strcmp(tok[0], "pair") == 0) {
            if (want(&r, n, 3, "pair") || integer(&r, tok[1], &cf->pair[0]) ||
                integer(&r, tok[2], &cf->pair[1])) {
                goto fail_out;
            }
            cf->has_pair = 1;
            cf->pair_line = r.line;
        } else if (strcmp(tok[0], "sigma_px") == 0) {
            if (want(&r, n, 2, "sigma_px") || num(&r, tok[1], &cf->sigma_px)) {
                goto fail_out;
            }
            if (!(cf->sigma_px > 0)) {
                rc = fail(&r, "sigma_px must be positive", tok[1]);
                goto done;
            }
        } else if (strcmp(tok[0], "fratio") == 0) {
            if (want(&r, n, 2, "fratio") || num(&r, tok[1], &cf->fratio)) {
                goto fail_out;
            }
            if (!(cf->fratio >= 1)) {
                rc = fail(&r, "fratio must be at least 1", tok[1]);
                goto done;
            }
        } else if (strcmp(tok[0], "t_min_mm") == 0) {
            if (want(&r, n, 2, "t_min_mm") || num(&r, tok[1], &cf->t_min_mm)) {
                goto fail_out;
            }
            if (!(cf->t_min_mm > 0)) {
                rc = fail(&r, "t_min_mm must be positive", tok[1]);
                goto done;
            }
        } else if (strcmp(tok[0], "t_min_count") == 0) {
            if (want(&r, n, 2, "t_min_count") || integer(&r, tok[1], &cf->t_min_count)) {
                goto fail_out;
            }
            if (cf->t_min_count < 1 || cf->t_min_count > 3) {
                rc = fail(&r, "t_min_count must be 1, 2 or 3", tok[1]);
                goto done;
            }
        } else if (strcmp(tok[0], "method") == 0) {
            if (want(&r, n, 2, "method")) {
                goto fail_out;
            }
            if (strcmp(tok[1], "full") == 0) {
                cf->radial = 0;
            } else if (strcmp(tok[1], "radial") == 0) {
                cf->radial = 1;
            } else {
                rc = fail(&r, "method is 'full' or 'radial'", tok[1]);
                goto done;
            }
        } else if (strcmp(tok[0], "points") == 0 && n == 1) {
            in_points = 1;
        } else {
            rc = fail(&r, "unknown key", tok[0]);
            goto done;
        }
        continue;
    fail_out:
        rc = -1;
    done:
        if (rc != 0) {
            return -1;
        }
    }
    if (ferror(f)) {
        (void)fprintf(stderr, "%s: read error\n", path);
        return -1;
    }
    r.line++;
    if (!saw_header) {
        return fail(&r, "empty file (expected 'ccal-corner 1')", NULL);
    }
    if (in_points || !saw_end) {
        return fail(&r, "truncated: the points section does not end with 'end'", NULL);
    }
    if (!cf->has_rat || !cf->has_psi || !cf->has_phi || !cf->has_axes) {
        return fail(&r, "missing key(s): rat, psi_deg, phi_deg and axes are required", NULL);
    }
    if (cf->npts < 2) {
        return fail(&r, "need at least two points", NULL);
    }
    if (cf->sigma_px == 0) {
        cf->sigma_px = 1.0;
    }
    /* every id mentioned must exist; errors name the line of the key */
    r.line = cf->axes_line;
    for (k = 0; k < 6; k++) {
        if (corner_file_index(cf, cf->axes[k]) < 0) {
            char id[24];
            (void)snprintf(id, sizeof id, "%d", cf->axes[k]);
            return fail(&r, "'axes' names a point that is not in the points section", id);
        }
    }
    r.line = cf->origin_line;
    if (cf->has_origin && cf->origin_is_point && corner_file_index(cf, cf->origin_id) < 0) {
        return fail(&r, "'origin' names a point that is not in the points section", NULL);
    }
    r.line = cf->cand_line;
    for (k = 0; k < cf->ncand; k++) {
        int m;
        if (corner_file_index(cf, cf->cand[k]) < 0) {
            char id[24];
            (void)snprintf(id, sizeof id, "%d", cf->cand[k]);
            return fail(&r, "'candidates' names a point that is not in the points section", id);
        }
        for (m = 0; m < k; m++) {
            if (cf->cand[m] == cf->cand[k]) {
                return fail(&r, "'candidates' lists a point twice", NULL);
            }
        }
    }
    r.line = cf->pair_line;
    if (cf->has_pair &&
        (corner_file_index(cf, cf->pair[0]) < 0 || corner_file_index(cf, cf->pair[1]) < 0 ||
         cf->pair[0] == cf->pair[1])) {
        return fail(&r, "'pair' must name two different points of the points section", NULL);
    }
    if (cf->ncand == 0) { /* default: every point */
        for (k = 0; k < cf->npts; k++) {
            cf->cand[k] = cf->id[k];
        }
        cf->ncand = cf->npts;
    }
    return 0;
}
