/* SPDX-License-Identifier: MIT */
/* Output helpers shared by the host tools: JSON numbers at round-trip
 * precision, checked closing of standard output, device paths. */
#ifndef CCAL_TOOLS_OUT_H
#define CCAL_TOOLS_OUT_H

#include <stdio.h>

/* Prints v to f with 17 significant digits (reads back to the same double),
 * or null when v is not finite. */
void tool_jnum(FILE *f, double v);

/* Prints text (a key and its punctuation) and then v as tool_jnum does. */
void tool_jkey(FILE *f, const char *text, double v);

/* Prints s as a JSON string (quotes, backslashes and control characters
 * escaped). */
void tool_jstr(FILE *f, const char *s);

/* Flushes and closes standard output; on a write error (disk full, closed
 * pipe) prints "prog: writing standard output: reason" and returns -1. */
int tool_close_stdout(const char *prog);

/* Closes a file that was written; a write error on the way (ferror) or at
 * the close is reported as "prog: path: reason". 0 ok, -1 not. */
int tool_close_written(FILE *f, const char *prog, const char *path);

/* A path under /dev must name an existing character device (so that a
 * missing /dev/ttyUSB0 is not created as a regular file). 0 ok, else -1
 * with a message. */
int tool_check_dev_path(const char *prog, const char *path);

#endif
