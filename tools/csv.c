/* SPDX-License-Identifier: MIT */
/* Minimal CSV reader for the host tools (see csv.h). Host only: uses malloc. */
#define _POSIX_C_SOURCE 200809L
#include "csv.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *trim(char *s)
{
    char *e;
    while (*s == ' ' || *s == '\t') {
        s++;
    }
    e = s + strlen(s);
    while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r' || e[-1] == '\n')) {
        *--e = '\0';
    }
    return s;
}

static size_t split(char *line, char **fields, size_t max)
{
    size_t n = 0;
    char *p = line;
    for (;;) {
        char *c = strchr(p, ',');
        if (c != NULL) {
            *c = '\0';
        }
        if (n < max) {
            fields[n] = trim(p);
        }
        n++;
        if (c == NULL) {
            break;
        }
        p = c + 1;
    }
    return n;
}

#define CSV_MAXCOLS 64

int csv_read(csv_table *t, const char *path)
{
    FILE *f = fopen(path, "r");
    int rc;
    if (f == NULL) {
        memset(t, 0, sizeof *t);
        (void)fprintf(stderr, "%s: cannot open: %s\n", path, strerror(errno));
        return -1;
    }
    rc = csv_read_stream(t, f, path);
    (void)fclose(f); /* read only */
    return rc;
}

int csv_read_stream(csv_table *t, FILE *f, const char *path)
{
    char *line = NULL;
    size_t cap = 0, rowcap = 0;
    int ln = 0;
    memset(t, 0, sizeof *t);
    t->path = strdup(path);
    if (t->path == NULL) {
        goto oom;
    }
    for (;;) {
        char *fields[CSV_MAXCOLS], *s;
        size_t n, i;
        errno = 0;
        if (getline(&line, &cap, f) < 0) {
            if (errno == ENOMEM) {
                goto oom;
            }
            break;
        }
        ln++;
        s = trim(line);
        if (*s == '\0' || *s == '#') {
            continue;
        }
        n = split(s, fields, CSV_MAXCOLS);
        if (n > CSV_MAXCOLS) {
            (void)fprintf(stderr, "%s:%d: more than %d fields\n", path, ln, CSV_MAXCOLS);
            goto fail;
        }
        if (t->header == NULL) {
            t->header = calloc(n, sizeof *t->header);
            if (t->header == NULL) {
                goto oom;
            }
            t->ncols = n; /* csv_free frees the names set so far (calloc: NULL) */
            for (i = 0; i < n; i++) {
                if ((t->header[i] = strdup(fields[i])) == NULL) {
                    goto oom;
                }
            }
            continue;
        }
        if (n != t->ncols) {
            (void)fprintf(stderr, "%s:%d: %zu fields, the header has %zu\n", path, ln, n, t->ncols);
            goto fail;
        }
        if (t->nrows == rowcap) {
            /* each array is owned by t as soon as realloc returns it, so a
             * failure of the second leaves nothing freed twice */
            size_t nc = rowcap ? 2 * rowcap : 16;
            char **cells;
            int *lns;
            if (t->ncols == 0 || nc > ((size_t)-1) / (t->ncols * sizeof *cells)) {
                goto oom;
            }
            cells = realloc(t->cells, nc * t->ncols * sizeof *cells);
            if (cells == NULL) {
                goto oom;
            }
            t->cells = cells;
            lns = realloc(t->lineno, nc * sizeof *lns);
            if (lns == NULL) {
                goto oom;
            }
            t->lineno = lns;
            rowcap = nc;
        }
        for (i = 0; i < n; i++) {
            char *c = strdup(fields[i]);
            if (c == NULL) {
                size_t k;
                for (k = 0; k < i; k++) {
                    free(t->cells[t->nrows * t->ncols + k]);
                }
                goto oom;
            }
            t->cells[t->nrows * t->ncols + i] = c;
        }
        t->lineno[t->nrows] = ln;
        t->nrows++;
    }
    if (ferror(f)) {
        (void)fprintf(stderr, "%s: read error\n", path);
        goto fail;
    }
    if (t->header == NULL) {
        (void)fprintf(stderr, "%s: no header line\n", path);
        goto fail;
    }
    free(line);
    return 0;
oom:
    (void)fprintf(stderr, "%s:%d: out of memory\n", path, ln);
fail:
    free(line);
    csv_free(t);
    return -1;
}

void csv_free(csv_table *t)
{
    size_t i;
    if (t->header != NULL) {
        for (i = 0; i < t->ncols; i++) {
            free(t->header[i]); /* NULL for names not yet set */
        }
    }
    if (t->cells != NULL) {
        for (i = 0; i < t->nrows * t->ncols; i++) {
            free(t->cells[i]);
        }
    }
    free(t->header);
    free(t->cells);
    free(t->lineno);
    free(t->path);
    memset(t, 0, sizeof *t);
}

static int find_col_(const csv_table *t, const char *name)
{
    size_t i;
    for (i = 0; i < t->ncols; i++) {
        if (strcmp(t->header[i], name) == 0) {
            return (int)i;
        }
    }
    return -1;
}

int csv_col(const csv_table *t, const char *name)
{
    const int c = find_col_(t, name);
    if (c < 0) {
        (void)fprintf(stderr, "%s: no column '%s'\n", t->path, name);
    }
    return c;
}

int csv_cols(const csv_table *t, const char *const *names, int n, int *ci, const char *prog, const char *need)
{
    int k;
    for (k = 0; k < n; k++) {
        ci[k] = find_col_(t, names[k]);
        if (ci[k] < 0) {
            (void)fprintf(stderr, "%s: %s: no column '%s' (need %s)\n", prog, t->path, names[k], need);
            return -1;
        }
    }
    return 0;
}

const char *csv_cell(const csv_table *t, size_t row, int col)
{
    return t->cells[row * t->ncols + (size_t)col];
}

int csv_double(const csv_table *t, size_t row, int col, double *out)
{
    const char *s = csv_cell(t, row, col);
    char *end;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (*s == '\0' || *end != '\0' || errno != 0 || !isfinite(v)) {
        (void)fprintf(stderr, "%s:%d: column '%s': '%s' is not a finite number\n", t->path,
                t->lineno[row], t->header[col], s);
        return -1;
    }
    *out = v;
    return 0;
}

int csv_int(const csv_table *t, size_t row, int col, long lo, long hi, int *out)
{
    const char *s = csv_cell(t, row, col);
    char *end;
    long v;
    errno = 0;
    v = strtol(s, &end, 10);
    if (*s == '\0' || *end != '\0' || errno != 0 || v < lo || v > hi || v < INT_MIN || v > INT_MAX) {
        (void)fprintf(stderr, "%s:%d: column '%s': '%s' is not an integer in %ld..%ld\n", t->path,
                t->lineno[row], t->header[col], s, lo, hi);
        return -1;
    }
    *out = (int)v;
    return 0;
}
