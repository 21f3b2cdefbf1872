/* SPDX-License-Identifier: MIT */
/* Command-line helpers shared by the host tools (see args.h). */
#include "args.h"

#include <errno.h>
#include <stdlib.h>

int tool_parse_long(const char *s, long lo, long hi, long *v)
{
    char *e;
    errno = 0;
    *v = strtol(s, &e, 10);
    return errno == 0 && e != s && *e == '\0' && *v >= lo && *v <= hi;
}
