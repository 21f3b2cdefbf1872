# SPDX-License-Identifier: MIT
# The Cortex-M4F benchmark (cross builds for the MPS2-AN386 board): issue
# 12's hot paths counted in instructions under QEMU with -icount shift=6
# (see m4f-bench.c); CI builds it and runs it once, scripts/bench.sh
# writes its figures into bench-results.json.
m4f_headers = []
foreach h : [['pnp_6.csv', 'pnp6'], ['pnp_22.csv', 'pnp22'], ['pnp_100.csv', 'pnp100'],
             ['calib_twoplane_1view.csv', 'calib1'], ['calib_planar_10views.csv', 'calib10'],
             ['triangulate_100.csv', 'tri100']]
  m4f_headers += custom_target(h[1] + '.h', input: '../data/' + h[0], output: h[1] + '.h',
    command: [find_program('python3'), files('gen_header.py'), '@INPUT@', '@OUTPUT@', h[1]])
endforeach
ccal_m4f_bench = executable('ccal-m4f-bench', 'm4f-bench.c', m4f_headers,
  include_directories: [ccal_inc, include_directories('../../tests/unit', '../../tests/data')],
  link_with: libccal_static,
  dependencies: libm)
m4f_qemu = find_program('qemu-system-arm', required: false)
if m4f_qemu.found()
  test('m4f-bench', m4f_qemu,
       args: ['-M', 'mps2-an386', '-nographic', '-monitor', 'none', '-serial', 'none',
              '-semihosting-config', 'enable=on,target=native', '-icount', 'shift=6', '-kernel', ccal_m4f_bench],
       suite: 'bench', timeout: 300)
endif

# the corner photo path for 320 x 240 frames: the library again, with the
# image modules' limits for that size (m4f-corner-photo.c)
libccal_m4f320 = static_library('cornercal_m4f320', ccal_sources,
  include_directories: [ccal_inc, src_inc],
  c_args: ['-DCCAL_CORNERIMG_MAX_WIDTH=320', '-DCCAL_CORNERIMG_MAX_POINTS=768',
           '-DCCAL_DETECT_MAX_RUNS=256', '-DCCAL_DETECT_MAX_BLOBS=32'],
  dependencies: libm)
ccal_m4f_corner = executable('ccal-m4f-corner-photo', 'm4f-corner-photo.c',
  include_directories: [ccal_inc, include_directories('../../tests/unit')],
  c_args: ['-DCCAL_CORNERIMG_MAX_WIDTH=320', '-DCCAL_CORNERIMG_MAX_POINTS=768',
           '-DCCAL_DETECT_MAX_RUNS=256', '-DCCAL_DETECT_MAX_BLOBS=32'],
  link_with: libccal_m4f320,
  dependencies: libm)
if m4f_qemu.found()
  test('m4f-corner-photo', m4f_qemu,
       args: ['-M', 'mps2-an386', '-nographic', '-monitor', 'none', '-serial', 'none',
              '-semihosting-config', 'enable=on,target=native', '-icount', 'shift=6', '-kernel', ccal_m4f_corner],
       suite: 'bench', timeout: 300)
endif
