# SPDX-License-Identifier: MIT
ccal_serial_inc = include_directories('.')
threads_dep = dependency('threads') # pthread_sigmask (SIGPIPE blocked around writes)
ccal_serial_lib = static_library('ccal_serial', 'ccal_serial.c',
  include_directories: [ccal_inc, ccal_serial_inc],
  link_with: libccal_static, dependencies: threads_dep)
ccal_serial_dep = declare_dependency(link_with: [ccal_serial_lib, libccal_static],
  include_directories: [ccal_inc, ccal_serial_inc], dependencies: [libm, threads_dep])
