# SPDX-License-Identifier: MIT
# The Cortex-M4F benchmark (cross builds for the MPS2-AN386 board): issue
# 12's hot paths counted in instructions under QEMU with -icount shift=6
# (see m4f-bench.c); CI builds it and runs it once, scripts/bench.sh
# writes its figures into bench-results.json.
pnp22_h = custom_target('pnp22.h', input: '../data/pnp_22.csv', output: 'pnp22.h',
  command: [find_program('python3'), files('gen_pnp_header.py'), '@INPUT@', '@OUTPUT@', 'pnp22'])
ccal_m4f_bench = executable('ccal-m4f-bench', 'm4f-bench.c', pnp22_h,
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
