# SPDX-License-Identifier: MIT
project('cornercal', 'c',
  version: '0.1.0',
  license: 'MIT',
  meson_version: '>= 0.63',
  default_options: ['c_std=c99', 'warning_level=2', 'werror=true',
                    'default_library=static', 'b_ndebug=if-release'])

cc = meson.get_compiler('c')
is_cross = meson.is_cross_build()
hosted = host_machine.system() != 'none'
# As a subproject (dependency('cornercal') with a wrap, or subproject()):
# only the library and the ports the parent asks for are built; tests, tools
# and bench need their option set to 'enabled'; warnings are not errors in
# the parent's build (another compiler may warn where ours does not).
is_sub = meson.is_subproject()
lib_overrides = is_sub ? ['werror=false'] : []

strict = ['-Wpedantic', '-Wvla', '-Wshadow', '-Wstrict-prototypes',
          '-Wmissing-prototypes', '-Wcast-qual', '-Wundef']
if get_option('real') == 'float'
  strict += ['-Wdouble-promotion']
endif
add_project_arguments(cc.get_supported_arguments(strict), language: 'c')

libm = cc.find_library('m', required: false)

subdir('include/ccal')
subdir('src')

ccal_dep = declare_dependency(link_with: libccal,
                              include_directories: ccal_inc,
                              dependencies: libm)
meson.override_dependency('cornercal', ccal_dep)

if get_option('ports').disabled()
  # no ports; the tools that need them (ccal-capture, ccal-serial) are skipped
elif hosted
  subdir('ports')
elif host_machine.cpu_family() == 'arm'
  subdir('ports/cortex-m')
  if not is_sub
    subdir('bench/m4f')
  endif
endif
if hosted and (get_option('tools').enabled() or (get_option('tools').auto() and not is_sub))
  subdir('tools')
  if not is_cross and not is_sub
    subdir('bench')
  endif
endif
if get_option('tests').enabled() or (get_option('tests').auto() and not is_sub)
  subdir('tests')
endif
