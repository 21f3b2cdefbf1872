/* SPDX-License-Identifier: MIT */
/* Links the serial port through its exported dependency (cornercal-serial). */
#include <stdio.h>

#include "ccal_serial.h"

int main(void)
{
    ccal_serial s;
    /* a path that does not exist: the port says so with a status */
    ccal_status st = ccal_serial_open(&s, "/nonexistent/tty", 115200);
    return printf("serial port: %s\n", ccal_status_str(st)) > 0 && st != CCAL_OK ? 0 : 1;
}
