# SPDX-License-Identifier: MIT
ccal_serial_inc = include_directories('.')
threads_dep = dependency('threads') # pthread_sigmask (SIGPIPE blocked around writes)
ccal_serial_lib = static_library('cornercal-serial', 'ccal_serial.c',
  include_directories: [ccal_inc, ccal_serial_inc],
  override_options: lib_overrides,
  link_with: libccal_static, dependencies: threads_dep,
  build_by_default: not meson.is_subproject(), install: true)
ccal_serial_dep = declare_dependency(link_with: [ccal_serial_lib, libccal_static],
  include_directories: [ccal_inc, ccal_serial_inc], dependencies: [libm, threads_dep])
meson.override_dependency('cornercal-serial', ccal_serial_dep)
install_headers('ccal_serial.h', subdir: 'ccal')
pkg.generate(ccal_serial_lib, name: 'cornercal-serial',
  description: 'cornercal port: wire frames over a POSIX serial line (tty, pty, FIFO, file)',
  subdirs: ['ccal'], requires: ['cornercal'], libraries: threads_dep)
