/* SPDX-License-Identifier: MIT */
/* Output helpers shared by the host tools (see out.h). */
#define _POSIX_C_SOURCE 200809L /* stat */
#include "out.h"

#include <errno.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>

void tool_jnum(FILE *f, double v)
{
    if (isfinite(v)) {
        (void)fprintf(f, "%.17g", v);
    } else {
        (void)fputs("null", f);
    }
}

void tool_jkey(FILE *f, const char *text, double v)
{
    (void)fputs(text, f);
    tool_jnum(f, v);
}

void tool_jstr(FILE *f, const char *s)
{
    (void)fputc('"', f);
    for (; *s != '\0'; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') {
            (void)fputc('\\', f);
            (void)fputc(c, f);
        } else if (c < 0x20) {
            (void)fprintf(f, "\\u%04x", c);
        } else {
            (void)fputc(c, f);
        }
    }
    (void)fputc('"', f);
}

int tool_close_stdout(const char *prog)
{
    int bad = fflush(stdout) != 0 || ferror(stdout);
    int e = errno;
    if (fclose(stdout) != 0 && !bad) {
        bad = 1;
        e = errno;
    }
    if (bad) {
        (void)fprintf(stderr, "%s: writing standard output: %s\n", prog, e ? strerror(e) : "write error");
        return -1;
    }
    return 0;
}

int tool_close_written(FILE *f, const char *prog, const char *path)
{
    int bad = ferror(f) != 0;
    if (fclose(f) != 0) {
        bad = 1;
    }
    if (bad) {
        (void)fprintf(stderr, "%s: %s: write error: %s\n", prog, path, strerror(errno));
        return -1;
    }
    return 0;
}

int tool_check_dev_path(const char *prog, const char *path)
{
    struct stat st;
    if (strncmp(path, "/dev/", 5) != 0) {
        return 0;
    }
    if (stat(path, &st) != 0) {
        (void)fprintf(stderr, "%s: %s: %s (a device path must exist)\n", prog, path, strerror(errno));
        return -1;
    }
    if (!S_ISCHR(st.st_mode)) {
        (void)fprintf(stderr, "%s: %s: not a character device\n", prog, path);
        return -1;
    }
    return 0;
}
