/* SPDX-License-Identifier: MIT */
/* tools/csv.c under allocation failure: every allocation it makes (malloc,
 * calloc, realloc, strdup, getline) is failed in turn, k = 1, 2, ... until a
 * read succeeds. Each failing read must return -1 and leave nothing
 * allocated; run under ASan (host-asan) a double free or use after free
 * stops the test. Linked with -Wl,--wrap=... so only csv.c's calls are
 * counted. Host tool code: Linux. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

#include "csv.h"

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t m);
void *__real_realloc(void *p, size_t n);
char *__real_strdup(const char *s);
ssize_t __real_getline(char **l, size_t *c, FILE *f);
void __real_free(void *p);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t m);
void *__wrap_realloc(void *q, size_t n);
char *__wrap_strdup(const char *s);
ssize_t __wrap_getline(char **l, size_t *c, FILE *f);
void __wrap_free(void *p);

static long countdown; /* fail the allocation that brings it to 0; < 0: never */
static long live;      /* blocks allocated and not freed */
static long calls;

static int fail_now(void)
{
    calls++;
    return countdown > 0 && --countdown == 0;
}

void *__wrap_malloc(size_t n)
{
    void *p = fail_now() ? NULL : __real_malloc(n);
    live += p != NULL;
    return p;
}

void *__wrap_calloc(size_t n, size_t m)
{
    void *p = fail_now() ? NULL : __real_calloc(n, m);
    live += p != NULL;
    return p;
}

void *__wrap_realloc(void *q, size_t n)
{
    void *p = fail_now() ? NULL : __real_realloc(q, n);
    live += (p != NULL && q == NULL);
    return p;
}

char *__wrap_strdup(const char *s)
{
    char *p = fail_now() ? NULL : __real_strdup(s);
    live += p != NULL;
    return p;
}

ssize_t __wrap_getline(char **l, size_t *c, FILE *f)
{
    int had = *l != NULL;
    ssize_t r;
    if (fail_now()) {
        errno = ENOMEM;
        return -1;
    }
    r = __real_getline(l, c, f);
    live += (!had && *l != NULL);
    return r;
}

void __wrap_free(void *p)
{
    live -= p != NULL;
    __real_free(p);
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "csv_alloc.csv";
    FILE *f;
    csv_table t;
    long k, total;
    int i, bad = 0;
    /* 40 rows: the row arrays grow twice (16, 32, 64) */
    f = fopen(path, "w");
    if (f == NULL) {
        perror(path);
        return 1;
    }
    fprintf(f, "# comment\nid,X,Y,Z\n");
    for (i = 0; i < 40; i++) {
        fprintf(f, "%d,%d.5,%d,-%d\n", i, i, 2 * i, 3 * i);
    }
    if (fclose(f) != 0) {
        perror(path);
        return 1;
    }
    countdown = -1;
    calls = 0;
    if (csv_read(&t, path) != 0 || t.nrows != 40 || t.ncols != 4 ||
        strcmp(csv_cell(&t, 39, 1), "39.5") != 0) {
        fprintf(stderr, "test_csv_alloc: the read without failures is wrong\n");
        return 1;
    }
    csv_free(&t);
    total = calls;
    if (live != 0) {
        fprintf(stderr, "test_csv_alloc: %ld blocks left after csv_free\n", live);
        return 1;
    }
    if (freopen("/dev/null", "w", stderr) == NULL) { /* csv.c's "out of memory" lines */
        return 1;
    }
    for (k = 1; k <= total; k++) {
        int rc;
        countdown = k;
        live = 0;
        rc = csv_read(&t, path);
        if (rc == 0) {
            printf("test_csv_alloc: allocation %ld of %ld failed but the read succeeded\n", k, total);
            bad = 1;
            csv_free(&t);
        }
        if (live != 0) {
            printf("test_csv_alloc: allocation %ld failed: %ld blocks leaked\n", k, live);
            bad = 1;
        }
    }
    remove(path);
    printf("test_csv_alloc: %ld allocations, each failed in turn: %s\n", total, bad ? "FAILED" : "ok");
    return bad;
}
