/* SPDX-License-Identifier: MIT */
/* cornercal status codes: every public function returns one. */
#ifndef CCAL_STATUS_H
#define CCAL_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

/* CCAL_OK is 0; every failure is negative. Outputs are left unspecified
 * (but never read uninitialised by the library) when a call fails. */
typedef enum ccal_status {
    CCAL_OK = 0,
    CCAL_E_INVALID = -1,       /* NULL pointer, NaN/Inf, count or value out of its domain */
    CCAL_E_DEGENERATE = -2,    /* geometry or matrix is singular / rank-deficient */
    CCAL_E_NOT_CONVERGED = -3, /* iteration cap reached before the stopping rule held */
    CCAL_E_RANGE = -4,         /* too many items for a compile-time limit, buffer too small,
                                  or a result that overflows the real type */
    CCAL_E_NO_SOLUTION = -5,   /* the equations have no admissible solution */
    CCAL_E_IO = -6,            /* a port's system call failed */
    CCAL_E_TIMEOUT = -7,       /* a port waited longer than its timeout */
    CCAL_E_FRAME = -8,         /* malformed frame, bad CRC or unsupported version */
    CCAL_E_DIVERGED = -9,      /* an iteration made the cost grow without recovering */
    CCAL_E_BEHIND = -10        /* a point lies on or behind a camera (z <= 0), or so near
                                  the camera plane that its depth is rounding noise or
                                  its projection overflows */
} ccal_status;

/* Short English name of a status ("ok", "invalid argument", ...); never NULL.
 * Unknown values give "unknown status". */
const char *ccal_status_str(ccal_status s);

#ifdef __cplusplus
}
#endif

#endif /* CCAL_STATUS_H */
