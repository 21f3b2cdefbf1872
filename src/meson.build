# SPDX-License-Identifier: MIT
ccal_inc = include_directories('../include')
src_inc = include_directories('.')

lib_args = []
if get_option('stack_usage') > 0
  lib_args += ['-Wstack-usage=@0@'.format(get_option('stack_usage')), '-fstack-usage']
  # the call graph with each function's frame, for the worst-case depth of
  # every public entry point (scripts/stack-depth.py)
  lib_args += meson.get_compiler('c').get_supported_arguments('-fcallgraph-info=su')
endif

ccal_sources = files('status.c', 'linalg.c', 'geom.c', 'camera.c', 'intrinsic.c',
                     'corner.c', 'twopoint.c', 'refine.c', 'uncertainty.c', 'kaneko.c',
                     'dlt.c', 'triangulate.c', 'wire.c', 'detect.c', 'lens.c',
                     'stats.c', 'pnp.c', 'calib.c', 'chessboard.c', 'circles.c', 'cornerimg.c')

libccal_static = static_library('cornercal', ccal_sources,
  include_directories: [ccal_inc, src_inc],
  override_options: lib_overrides,
  c_args: lib_args,
  dependencies: libm,
  install: true)
libccal = libccal_static

if hosted and host_machine.system() == 'linux' and not is_cross
  # export the public API only (cornercal.map: scripts/check-exports.py)
  ccal_map = meson.current_source_dir() / 'cornercal.map'
  libccal_shared = shared_library('cornercal', ccal_sources,
    include_directories: [ccal_inc, src_inc],
    override_options: lib_overrides,
    dependencies: libm,
    link_args: ['-Wl,--version-script=' + ccal_map],
    link_depends: 'cornercal.map',
    version: meson.project_version(),
    build_by_default: not meson.is_subproject(),
    install: not meson.is_subproject())
endif

pkg = import('pkgconfig')
pkg.generate(libccal_static,
  name: 'cornercal',
  description: 'Camera calibration without a calibration object, for robot controllers',
  subdirs: [],
  libraries: libm)
