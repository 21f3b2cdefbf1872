/* SPDX-License-Identifier: MIT */
/* cornercal build configuration for builds without Meson: the defaults
 * (double precision, the limits of meson_options.txt), written from
 * config.h.in by scripts/gen-default-config.py (the test command checks it).
 * A Meson build generates its own ccal/config.h, which comes first on the
 * include path and is the one installed. Firmware sets other values with a
 * header of its own (CCAL_USER_CONFIG_FILE) or -D flags: README, "Building
 * without Meson". */
#ifndef CCAL_CONFIG_H
#define CCAL_CONFIG_H

/* A header of the firmware's own (CCAL_USER_CONFIG_FILE) or -D flags may
 * set any of the next four; what they leave unset takes these values. A
 * program must see the values its library was built with. */
#ifdef CCAL_USER_CONFIG_FILE
#include CCAL_USER_CONFIG_FILE
#endif

/* 1: ccal_real is float; 0: double. */
#ifndef CCAL_REAL_IS_FLOAT
#define CCAL_REAL_IS_FLOAT 0
#endif

/* Compile-time limits; workspace structs are sized by these. */
#ifndef CCAL_MAX_POINTS
#define CCAL_MAX_POINTS 256
#endif
#ifndef CCAL_MAX_CAMERAS
#define CCAL_MAX_CAMERAS 4
#endif
#ifndef CCAL_MAX_VIEWS
#define CCAL_MAX_VIEWS 32
#endif
#ifndef CCAL_MAX_UNKNOWN_POINTS
#define CCAL_MAX_UNKNOWN_POINTS 64
#endif

/* The library's version (not configurable). */
#define CCAL_VERSION_MAJOR_ 0
#define CCAL_VERSION_MINOR_ 1
#define CCAL_VERSION_PATCH_ 0
#define CCAL_VERSION_STRING "0.1.0"

/* Version as one hex number 0xMMmmpppp, with extractors. */
#define CCAL_VERSION \
    ((CCAL_VERSION_MAJOR_ << 24) | (CCAL_VERSION_MINOR_ << 16) | CCAL_VERSION_PATCH_)
#define CCAL_VERSION_MAJOR(v) (((v) >> 24) & 0xff)
#define CCAL_VERSION_MINOR(v) (((v) >> 16) & 0xff)
#define CCAL_VERSION_PATCH(v) ((v) & 0xffff)

#if CCAL_REAL_IS_FLOAT
typedef float ccal_real;
#else
typedef double ccal_real;
#endif

#ifdef __cplusplus
#define CCAL_RESTRICT
#else
#define CCAL_RESTRICT restrict
#endif

/* Rejects impossible combinations at compile time (C99: typedef-array assert). */
#define CCAL_STATIC_ASSERT(cond, name) typedef char ccal_static_assert_##name[(cond) ? 1 : -1]
CCAL_STATIC_ASSERT(CCAL_MAX_POINTS >= 4, max_points_at_least_4);
CCAL_STATIC_ASSERT(CCAL_MAX_CAMERAS >= 1, max_cameras_at_least_1);
CCAL_STATIC_ASSERT(CCAL_MAX_UNKNOWN_POINTS >= 0, max_unknown_points_nonnegative);

#endif /* CCAL_CONFIG_H */
