/* SPDX-License-Identifier: MIT */
/* cornercal: everything public in one include. */
#ifndef CCAL_CCAL_H
#define CCAL_CCAL_H

#include "ccal/config.h"
#include "ccal/status.h"
#include "ccal/geom.h"
#include "ccal/lens.h"
#include "ccal/camera.h"
#include "ccal/intrinsic.h"
#include "ccal/corner.h"
#include "ccal/twopoint.h"
#include "ccal/refine.h"
#include "ccal/uncertainty.h"
#include "ccal/kaneko.h"
#include "ccal/dlt.h"
#include "ccal/triangulate.h"
#include "ccal/wire.h"
#include "ccal/detect.h"
#include "ccal/stats.h"
#include "ccal/pnp.h"
#include "ccal/calib.h"
#include "ccal/chessboard.h"
#include "ccal/circles.h"
#include "ccal/cornerimg.h"

#endif /* CCAL_CCAL_H */
