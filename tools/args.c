/* SPDX-License-Identifier: MIT */
/* Command-line helpers shared by the host tools (see args.h). */
#include "args.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ccal/config.h"

int tool_parse_long(const char *s, long lo, long hi, long *v)
{
    char *e;
    errno = 0;
    *v = strtol(s, &e, 10);
    return errno == 0 && e != s && *e == '\0' && *v >= lo && *v <= hi;
}

int tool_parse_double(const char *s, double lo, double hi, double *v)
{
    char *e;
    errno = 0;
    *v = strtod(s, &e);
    return errno == 0 && e != s && *e == '\0' && *v > lo && *v < hi;
}

int tool_parse_pair(const char *prog, const char *opt, const char *s, long lo, long hi, long *a, long *b)
{
    const char *x = strchr(s, 'x');
    char buf[32];
    size_t len = x != NULL ? (size_t)(x - s) : 0;
    if (x == NULL || len == 0 || len >= sizeof buf) {
        (void)fprintf(stderr, "%s: %s: '%s' is not of the form AxB\n", prog, opt, s);
        return 0;
    }
    memcpy(buf, s, len);
    buf[len] = '\0';
    if (!tool_parse_long(buf, lo, hi, a) || !tool_parse_long(x + 1, lo, hi, b)) {
        (void)fprintf(stderr, "%s: %s: '%s' needs two integers in %ld..%ld\n", prog, opt, s, lo, hi);
        return 0;
    }
    return 1;
}

/* edit distance of a and b (both short), for the hint */
static size_t distance_(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b), i, j, row[64], prev, tmp;
    if (la >= 63 || lb >= 63) {
        return 99;
    }
    for (j = 0; j <= lb; j++) {
        row[j] = j;
    }
    for (i = 1; i <= la; i++) {
        prev = row[0];
        row[0] = i;
        for (j = 1; j <= lb; j++) {
            size_t best = prev + (a[i - 1] != b[j - 1]);
            tmp = row[j];
            if (row[j] + 1 < best) {
                best = row[j] + 1;
            }
            if (row[j - 1] + 1 < best) {
                best = row[j - 1] + 1;
            }
            row[j] = best;
            prev = tmp;
        }
    }
    return row[lb];
}

static const tool_opt *find_(const char *name, size_t len, const tool_opt *opts, int nopts)
{
    int k;
    for (k = 0; k < nopts; k++) {
        if (strlen(opts[k].name) == len && strncmp(opts[k].name, name, len) == 0) {
            return &opts[k];
        }
    }
    return NULL;
}

/* the rewritten argv and the strings made for it, freed at exit */
static char **kept_argv_, **owned_;
static int nowned_;

static void release_(void)
{
    int k;
    for (k = 0; owned_ != NULL && k < nowned_; k++) {
        free(owned_[k]);
    }
    free(owned_);
    free(kept_argv_);
}

/* an error: what was made so far goes */
static void drop_(char **out)
{
    kept_argv_ = out;
    release_();
    kept_argv_ = NULL;
    owned_ = NULL;
    nowned_ = 0;
}

int tool_args(const char *prog, int *argc, char ***argv, const tool_opt *opts, int nopts)
{
    char **in = *argv, **out;
    int n = *argc, i, m = 0, ended = 0;
    out = calloc(2u * (size_t)n + 1u, sizeof *out);
    owned_ = calloc((size_t)n + 1u, sizeof *owned_);
    if (out == NULL || owned_ == NULL) {
        drop_(out);
        (void)fprintf(stderr, "%s: out of memory\n", prog);
        return 2;
    }
    out[m++] = in[0];
    for (i = 1; i < n; i++) {
        const char *a = in[i];
        if (ended || a[0] != '-' || strcmp(a, "-") == 0) {
            /* an operand */
            if (strcmp(a, "-") == 0) {
                static char std_in[] = "/dev/stdin";
                out[m++] = std_in;
            } else if (a[0] == '-') {
                size_t len = strlen(a) + 3;
                char *p = malloc(len);
                if (p == NULL) {
                    (void)fprintf(stderr, "%s: out of memory\n", prog);
                    drop_(out);
                    return 2;
                }
                (void)snprintf(p, len, "./%s", a);
                owned_[nowned_++] = p;
                out[m++] = p;
            } else {
                out[m++] = in[i];
            }
            continue;
        }
        if (strcmp(a, "--") == 0) {
            ended = 1;
            continue;
        }
        if (strcmp(a, "--version") == 0) {
            (void)printf("%s (cornercal) %s\n", prog, CCAL_VERSION_STRING);
            exit(fflush(stdout) == 0 ? 0 : 2);
        }
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            out[m++] = in[i];
            continue;
        }
        {
            const char *eq = strncmp(a, "--", 2) == 0 ? strchr(a, '=') : NULL;
            size_t len = eq != NULL ? (size_t)(eq - a) : strlen(a);
            const tool_opt *o = find_(a, len, opts, nopts);
            int k;
            if (o == NULL) {
                const tool_opt *near = NULL;
                size_t best = 4;
                for (k = 0; k < nopts; k++) {
                    size_t d = distance_(a, opts[k].name);
                    if (eq != NULL) {
                        char name[64];
                        (void)snprintf(name, sizeof name, "%.*s", (int)len, a);
                        d = distance_(name, opts[k].name);
                    }
                    {
                        /* one a prefix of the other (--baud-rate, --focal): as near as a typo */
                        size_t lo = strlen(opts[k].name);
                        if ((len > lo && strncmp(a, opts[k].name, lo) == 0) ||
                            (len < lo && strncmp(a, opts[k].name, len) == 0 && len > 3)) {
                            d = d < 2 ? d : 2;
                        }
                    }
                    if (d < best) {
                        best = d;
                        near = &opts[k];
                    }
                }
                if (near != NULL) {
                    (void)fprintf(stderr, "%s: unknown option '%.*s' (did you mean %s?); %s --help lists them\n",
                                  prog, (int)len, a, near->name, prog);
                } else {
                    (void)fprintf(stderr, "%s: unknown option '%.*s'; %s --help lists the options\n", prog,
                                  (int)len, a, prog);
                }
                drop_(out);
                return 2;
            }
            if (eq != NULL && o->nvalues != 1) {
                (void)fprintf(stderr, "%s: option %s takes %s\n", prog, o->name,
                              o->nvalues == 0 ? "no value" : "two values, not '=value'");
                drop_(out);
                return 2;
            }
            if (eq != NULL) {
                char *name = malloc(len + 1);
                if (name == NULL) {
                    (void)fprintf(stderr, "%s: out of memory\n", prog);
                    drop_(out);
                    return 2;
                }
                memcpy(name, a, len);
                name[len] = '\0';
                owned_[nowned_++] = name;
                out[m++] = name;
                out[m++] = in[i] + len + 1; /* the value after '=' */
                continue;
            }
            out[m++] = in[i];
            for (k = 0; k < o->nvalues; k++) {
                if (i + 1 >= n) {
                    (void)fprintf(stderr, "%s: option %s needs %s\n", prog, o->name,
                                  o->nvalues == 1 ? "a value" : "two values");
                    drop_(out);
                    return 2;
                }
                out[m++] = in[++i]; /* a value, even when it starts with '-' */
            }
        }
    }
    out[m] = NULL;
    *argc = m;
    *argv = out;
    kept_argv_ = out;
    if (atexit(release_) != 0) {
        release_();
        (void)fprintf(stderr, "%s: atexit failed\n", prog);
        return 2;
    }
    return 0;
}
