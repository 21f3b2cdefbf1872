# SPDX-License-Identifier: MIT
# Bare-metal example (Cortex-M4F, picolibc): wire -> match -> refine.
# The linker map lands next to the ELF; scripts/test-all.sh prints its size.
ccal_m4f_example = executable('ccal-m4f-example', 'example.c',
  include_directories: ccal_inc,
  link_with: libccal_static,
  dependencies: libm,
  link_args: ['-Wl,-Map=' + meson.current_build_dir() / 'ccal-m4f-example.map'])
test('m4f-example', ccal_m4f_example, suite: 'ports', timeout: 300)
size_prog = find_program('arm-none-eabi-size', required: false)
if size_prog.found()
  custom_target('m4f-example-size', input: ccal_m4f_example, output: 'ccal-m4f-example.size',
    command: [size_prog, '-A', '@INPUT@'], capture: true, build_by_default: true)
endif
