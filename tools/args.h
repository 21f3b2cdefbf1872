/* SPDX-License-Identifier: MIT */
/* Command-line helpers shared by the host tools. */
#ifndef CCAL_TOOLS_ARGS_H
#define CCAL_TOOLS_ARGS_H

/* Parses all of s as a decimal integer in lo..hi into *v; 1 ok, 0 not. */
int tool_parse_long(const char *s, long lo, long hi, long *v);

#endif
