# SPDX-License-Identifier: MIT
# A parent project that uses cornercal as a subproject (scripts/check-consumers.sh
# puts a copy of the repository in subprojects/cornercal). It asks for the
# library and the serial port only; nothing else of cornercal is built.
project('parent', 'c', default_options: ['c_std=c99'])
subproject('cornercal')
ccal = dependency('cornercal')
serial = dependency('cornercal-serial')
executable('hello', 'hello.c', dependencies: ccal)
executable('serial-user', 'serial_user.c', dependencies: serial)
