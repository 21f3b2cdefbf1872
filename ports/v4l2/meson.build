# SPDX-License-Identifier: MIT
if cc.has_header('linux/videodev2.h')
  ccal_v4l2_inc = include_directories('.')
  # Motion-JPEG cameras through Debian's libjpeg-turbo, when found
  v4l2_jpeg_dep = dependency('libjpeg', required: false)
  ccal_v4l2_lib = static_library('cornercal-v4l2', 'ccal_v4l2.c',
    include_directories: [ccal_inc, ccal_v4l2_inc],
    c_args: ['-DCCAL_V4L2_HAVE_JPEG=@0@'.format(v4l2_jpeg_dep.found() ? 1 : 0)],
    dependencies: v4l2_jpeg_dep,
    override_options: lib_overrides,
    build_by_default: not meson.is_subproject(), install: true)
  ccal_v4l2_dep = declare_dependency(link_with: ccal_v4l2_lib,
    include_directories: [ccal_inc, ccal_v4l2_inc], dependencies: v4l2_jpeg_dep)
  meson.override_dependency('cornercal-v4l2', ccal_v4l2_dep)
  install_headers('ccal_v4l2.h', subdir: 'ccal')
  pkg.generate(ccal_v4l2_lib, name: 'cornercal-v4l2',
    description: 'cornercal port: grey frames from a V4L2 camera (mmap streaming)',
    subdirs: ['ccal'], requires: ['cornercal'])
endif
