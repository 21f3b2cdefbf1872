/* SPDX-License-Identifier: MIT */
/* Command-line helpers shared by the host tools. */
#ifndef CCAL_TOOLS_ARGS_H
#define CCAL_TOOLS_ARGS_H

/* Parses all of s as a decimal integer in lo..hi into *v; 1 ok, 0 not. */
int tool_parse_long(const char *s, long lo, long hi, long *v);

/* Parses all of s as a finite number strictly between lo and hi into *v;
 * 1 ok, 0 not. */
int tool_parse_double(const char *s, double lo, double hi, double *v);

/* Parses all of s as AxB (e.g. 9x6, 640x480), two decimal integers in
 * lo..hi, into *a and *b; 1 ok, 0 with the message "prog: opt: ..." on
 * stderr. */
int tool_parse_pair(const char *prog, const char *opt, const char *s, long lo, long hi, long *a, long *b);

/* An option of a tool: its name ("--json", "-o") and how many values follow
 * it (0, 1 or 2). */
typedef struct tool_opt {
    const char *name;
    int nvalues;
} tool_opt;

/* The conventions every tool shares, applied before the tool reads its
 * arguments (the table lists its options; --help and --version need not be
 * in it):
 *   --name=value    is --name value (options with one value);
 *   --              ends the options: what follows is an operand even when it
 *                   starts with '-' (passed on as ./-name, the same file);
 *   -               as an operand is standard input (passed on as /dev/stdin);
 *   --version       prints "prog (cornercal) VERSION" and exits 0;
 *   an unknown or misspelt option prints one line with the nearest known one
 *   and exits 2; so does a value given to an option that takes none.
 * On success *argv is replaced by a rewritten copy (heap; the tools are
 * host programs) and 0 is returned; otherwise the exit status to use. */
int tool_args(const char *prog, int *argc, char ***argv, const tool_opt *opts, int nopts);

#endif
