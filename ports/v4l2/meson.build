# SPDX-License-Identifier: MIT
if cc.has_header('linux/videodev2.h')
  ccal_v4l2_inc = include_directories('.')
  ccal_v4l2_lib = static_library('ccal_v4l2', 'ccal_v4l2.c',
    include_directories: [ccal_inc, ccal_v4l2_inc])
  ccal_v4l2_dep = declare_dependency(link_with: ccal_v4l2_lib,
    include_directories: [ccal_inc, ccal_v4l2_inc])
endif
