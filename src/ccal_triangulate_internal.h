/* SPDX-License-Identifier: MIT */
/* The linear triangulation's ray test, for the unit tests (internal, not
 * installed). */
#ifndef CCAL_TRIANGULATE_INTERNAL_H
#define CCAL_TRIANGULATE_INTERNAL_H

#include "ccal_internal.h"

/* 1 when some pair of the rays from the centres C (k x 3) to X stands more
 * than the bound apart (1e-9 rad in double, 1e-5 in float): for the unit
 * directions a, b, a . b < 0 or |a x b|^2 > bound^2 (a . b)^2, atan2's
 * angle without the atan2 (tan x = x to 1e-10 relative at the bound). A
 * centre at X gives a zero direction, apart from nothing. */
int ccal_tri_rays_apart_(const ccal_real *C, int k, const ccal_real X[3]);

#endif /* CCAL_TRIANGULATE_INTERNAL_H */
