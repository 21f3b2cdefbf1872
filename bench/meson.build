# SPDX-License-Identifier: MIT
# Benchmark program (host): not a test; CI only builds it and runs it once.
ccal_bench = executable('ccal-bench', 'ccal-bench.c', '../tools/csv.c',
  link_with: [libccal_static, tool_image],
  include_directories: [ccal_inc, include_directories('../tools')],
  dependencies: libm)
test('bench-runs', ccal_bench,
  args: ['--data', meson.current_source_dir() / 'data'],
  suite: 'bench')
