/* SPDX-License-Identifier: MIT */
/* Camera files shared by the host tools: one camera (intrinsics, lens,
 * image size, optionally a pose) in OpenCV's FileStorage YAML or in ROS's
 * camera_info YAML. Read with libyaml (host code: the heap). */
#ifndef CCAL_TOOLS_CAMERA_FILE_H
#define CCAL_TOOLS_CAMERA_FILE_H

#include <stddef.h>

#include "ccal/camera.h"

typedef enum camfile_format {
    CAMFILE_OPENCV = 0, /* %YAML:1.0, !!opencv-matrix, rvec/tvec (cv::FileStorage) */
    CAMFILE_ROS = 1     /* camera_info: plain maps, rectification/projection matrices */
} camfile_format;

typedef struct camfile {
    ccal_camera cam;   /* intrinsics, lens, image size; pose when has_pose */
    int has_pose;      /* rvec and tvec were given */
    char name[64];     /* camera_name (ROS), "" when absent */
} camfile;

/* Reads path (either format; keys: image_width, image_height,
 * camera_matrix, distortion_model (optional), distortion_coefficients,
 * rvec and tvec (optional, both or neither)). The model comes from
 * distortion_model ("none", "plumb_bob" / "radtan", "rational_polynomial" /
 * "rational", "equidistant" / "fisheye") or, without it, from the number of
 * coefficients (0: none, 4 or 5: radtan with k3 = 0 for 4, 8: rational);
 * radtan with every coefficient 0 reads as the ideal pinhole.
 * 0 ok; -1 with "prog: path:line: reason" on stderr (missing key, wrong
 * matrix size, skew, an unknown model, non-finite numbers, a lens the
 * library refuses). */
int camfile_read(camfile *out, const char *prog, const char *path);

/* The same from buf[0..len) (NUL at buf[len]; the first byte may be
 * changed); path names it in messages. */
int camfile_parse(camfile *out, const char *prog, const char *path, char *buf, size_t len);

/* Writes cf to path ("-" is standard output) in the format; the pose only
 * when cf->has_pose. Numbers at round-trip precision (17 digits). 0 ok, -1
 * with a message. */
int camfile_write(const camfile *cf, camfile_format format, const char *prog, const char *path);

#endif
