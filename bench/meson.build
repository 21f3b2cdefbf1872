# SPDX-License-Identifier: MIT
# Benchmark program (host): not a test; CI only builds it and runs it once.
ccal_bench = executable('ccal-bench', 'ccal-bench.c', '../tools/csv.c',
  link_with: [libccal_static, tool_image],
  include_directories: [ccal_inc, include_directories('../tools')],
  dependencies: libm)
test('bench-runs', ccal_bench,
  args: ['--data', meson.current_source_dir() / 'data'],
  suite: 'bench')

# OpenCV's side of the same cases (scripts/bench.sh), only where a C++
# compiler and Debian's libopencv-dev are found, and not under the
# sanitizers (OpenCV itself is not built with them); CI builds it and runs
# each case once
if get_option('b_sanitize') == 'none' and add_languages('cpp', required: false, native: false)
  opencv_dep = dependency('opencv4', required: false, include_type: 'system')
  if opencv_dep.found()
    ccal_peer = executable('ccal-peer', 'peer-opencv.cpp', dependencies: opencv_dep,
      override_options: ['cpp_std=c++17'])
    foreach c : ['pose6', 'pose', 'pose100', 'calib', 'calib10', 'cb', 'project', 'epnp', 'ransac',
                 'tri-linear', 'tri-refined']
      test('peer-runs-' + c, ccal_peer, args: ['--data', meson.current_source_dir() / 'data', '--case', c],
        suite: 'bench')
    endforeach
  endif
endif
