/* SPDX-License-Identifier: MIT */
#include "ccal/status.h"

const char *ccal_status_str(ccal_status s)
{
    switch (s) {
    case CCAL_OK: return "ok";
    case CCAL_E_INVALID: return "invalid argument";
    case CCAL_E_DEGENERATE: return "degenerate geometry";
    case CCAL_E_NOT_CONVERGED: return "not converged";
    case CCAL_E_RANGE: return "out of range";
    case CCAL_E_NO_SOLUTION: return "no solution";
    case CCAL_E_IO: return "I/O error";
    case CCAL_E_TIMEOUT: return "timeout";
    case CCAL_E_FRAME: return "frame error";
    case CCAL_E_DIVERGED: return "diverged";
    case CCAL_E_BEHIND: return "point behind camera";
    }
    return "unknown status";
}
