/* SPDX-License-Identifier: MIT */
/* Shared by the libFuzzer targets of the host-tool parsers: the input as a
 * stream, and a property check that aborts (libFuzzer then saves the input). */
#ifndef CCAL_FUZZ_COMMON_H
#define CCAL_FUZZ_COMMON_H

/* built with -D_GNU_SOURCE (memfd_create, fmemopen): scripts/fuzz.sh */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* A property that must hold for every input; abort() marks a failure. */
#define FUZZ_REQUIRE(cond)                                                     \
    do {                                                                       \
        if (!(cond)) {                                                         \
            fprintf(stdout, "property failed: %s (%s:%d)\n", #cond, __FILE__, __LINE__); \
            fflush(stdout);                                                    \
            abort();                                                           \
        }                                                                      \
    } while (0)

/* The parsers' messages on stderr would dominate the run time: the runs
 * use libFuzzer's -close_fd_mask=2 (the target's stderr closed, libFuzzer's
 * own reports kept). */

/* The bytes as a read-only text stream; NULL for an empty input (nothing to
 * parse) or when the system refuses. */
static inline FILE *fuzz_text(const uint8_t *data, size_t size)
{
    return size == 0 ? NULL : fmemopen((void *)(uintptr_t)data, size, "r");
}

/* The bytes as a regular file (memfd), positioned at 0: fstat works on it as
 * on a file from disk. NULL when the system refuses. */
static inline FILE *fuzz_file(const uint8_t *data, size_t size)
{
    int fd = memfd_create("fuzz", 0);
    FILE *f;
    if (fd < 0) {
        return NULL;
    }
    if (size > 0 && write(fd, data, size) != (ssize_t)size) {
        close(fd);
        return NULL;
    }
    if (lseek(fd, 0, SEEK_SET) != 0 || (f = fdopen(fd, "rb")) == NULL) {
        close(fd);
        return NULL;
    }
    return f;
}

#endif
