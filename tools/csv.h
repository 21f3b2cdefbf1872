/* SPDX-License-Identifier: MIT */
/* Minimal CSV reader for the host tools (Linux host: uses the heap).
 * Lines starting with '#' and blank lines are skipped; the first remaining
 * line is the header; fields are comma-separated, no quoting. */
#ifndef CCAL_TOOLS_CSV_H
#define CCAL_TOOLS_CSV_H

#include <stddef.h>
#include <stdio.h>

typedef struct csv_table {
    char *path;
    size_t ncols, nrows;
    char **header;  /* ncols names */
    char **cells;   /* nrows * ncols fields */
    int *lineno;    /* source line of each row */
} csv_table;

/* Reads path. On failure prints "path:line: reason" to stderr, returns -1. */
int csv_read(csv_table *t, const char *path);
/* The same from an open stream (not closed); path names it in messages. */
int csv_read_stream(csv_table *t, FILE *f, const char *path);
void csv_free(csv_table *t);
/* Column index of name, or -1 (and a message naming the file) if absent. */
int csv_col(const csv_table *t, const char *name);
/* The columns names[0 .. n) of t into ci[]: 0, or -1 after one message
 * "prog: path: no column 'x' (need <need>)". */
int csv_cols(const csv_table *t, const char *const *names, int n, int *ci, const char *prog, const char *need);
const char *csv_cell(const csv_table *t, size_t row, int col);
/* Parses a finite number from row/col; on failure prints path:line and
 * returns -1. */
int csv_double(const csv_table *t, size_t row, int col, double *out);
/* Parses an integer in lo..hi (all of the field: "1.7" and "1e308" are
 * refused) from row/col; on failure prints path:line and returns -1. */
int csv_int(const csv_table *t, size_t row, int col, long lo, long hi, int *out);

#endif
