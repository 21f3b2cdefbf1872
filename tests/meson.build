# SPDX-License-Identifier: MIT
# Unit tests (CMocka). On the host the system's libcmocka is used; cross
# builds compile CMocka's single source file from -Dcmocka_src (fetched by
# scripts/fetch-cmocka.sh, never committed) with a config header of ours.
cmocka_src = get_option('cmocka_src')
if cmocka_src != ''
  cm_cfg = include_directories('cmocka' / get_option('cmocka_config'))
  cm_inc = include_directories(cmocka_src / 'include')
  cm_lib = static_library('cmocka_local', cmocka_src / 'src' / 'cmocka.c',
    include_directories: [cm_cfg, cm_inc],
    c_args: ['-DHAVE_CONFIG_H', '-w'],
    override_options: ['werror=false', 'warning_level=0'])
  cmocka_dep = declare_dependency(link_with: cm_lib, include_directories: cm_inc)
else
  cmocka_dep = dependency('cmocka', required: get_option('tests'))
endif

if cmocka_dep.found()
  unit_tests = ['status', 'linalg', 'geom', 'camera', 'intrinsic', 'corner', 'twopoint', 'refine', 'uncertainty', 'kaneko', 'dlt', 'triangulate', 'wire', 'detect', 'lens', 'extreme', 'catalogue', 'arguments', 'stats', 'pnp', 'calib', 'chessboard', 'circles', 'cornerimg']
  # CMocka's own sources need POSIX-ish prototypes; the tests themselves are
  # strict C99 like the library. Under an emulator or the sanitizers each
  # Monte Carlo run costs 10-30 times more: those tests take fewer runs
  # (TEST_MC_RUNS, tests/unit/test_util.h), their bounds following.
  test_args = []
  if meson.is_cross_build() or get_option('b_sanitize') != 'none'
    test_args += ['-DTEST_MC_SLOW']
  endif
  foreach name : unit_tests
    exe = executable('test_' + name, 'unit' / ('test_' + name + '.c'),
      include_directories: [ccal_inc, src_inc, include_directories('data', 'unit')],
      link_with: libccal_static,
      dependencies: [cmocka_dep, libm],
      c_args: test_args,
      link_args: get_variable('mcu_link_args', []))
    test(name, exe, suite: 'unit', timeout: 300)
  endforeach
  if is_variable('ccal_serial_dep')
    test_serial = executable('test_serial', 'ports' / 'test_serial.c',
      include_directories: [src_inc, include_directories('unit')],
      dependencies: [ccal_serial_dep, cmocka_dep])
    test('serial', test_serial, suite: 'ports', timeout: 120)
  endif
  if is_variable('ccal_v4l2_dep')
    test_v4l2 = executable('test_v4l2', 'ports' / 'test_v4l2.c',
      include_directories: [include_directories('unit')],
      c_args: ['-DCCAL_V4L2_TEST_JPEG=@0@'.format(v4l2_jpeg_dep.found() ? 1 : 0)],
      dependencies: [ccal_v4l2_dep, cmocka_dep])
    test('v4l2', test_v4l2, suite: 'ports', timeout: 60)
  endif
endif

# The library must not allocate: no undefined heap symbol in the archive.
nm_prog = find_program('nm', required: false)
if nm_prog.found()
  test('no-heap', find_program('../scripts/check-no-heap.sh'),
       args: [nm_prog.full_path(), libccal_static.full_path()],
       depends: libccal_static, suite: 'static')
endif

if is_variable('ccal_project')
  test('ccal-project', find_program('tools/test-ccal-project.sh'),
       args: [ccal_project.full_path(), meson.project_source_root() / 'data' / 'kaneko2002'],
       env: {'CCAL_TOOL_WRAPPER': meson.get_external_property('tool_wrapper', '')},
       depends: ccal_project, suite: 'tools')
endif
if is_variable('ccal_corner')
  test('ccal-corner', find_program('tools/test-ccal-corner.sh'),
       args: [ccal_corner.full_path(), meson.project_source_root() / 'data' / 'fukada1991'],
       env: {'CCAL_TOOL_WRAPPER': meson.get_external_property('tool_wrapper', ''),
             'CCAL_REAL': get_option('real')},
       depends: ccal_corner, suite: 'tools')
endif
if is_variable('ccal_corner')
  test('ccal-corner-scenes', find_program('tools/test-ccal-corner-scenes.py'),
       args: [ccal_corner.full_path(), meson.project_source_root() / 'data' / 'fukada1991'],
       env: {'CCAL_TOOL_WRAPPER': meson.get_external_property('tool_wrapper', ''),
             'CCAL_REAL': get_option('real')},
       depends: ccal_corner, suite: 'tools', timeout: 300)
endif
# tools/csv.c with every allocation failed in turn (GNU ld --wrap; Linux hosts)
if is_variable('tool_csv') and not meson.is_cross_build()
  test_csv_alloc = executable('test_csv_alloc', 'tools' / 'test_csv_alloc.c',
    include_directories: include_directories('../tools'),
    link_with: tool_csv,
    link_args: ['-Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=strdup,--wrap=getline,--wrap=free'])
  test('csv-alloc-failure', test_csv_alloc, args: ['csv_alloc.csv'], suite: 'tools')
endif
if is_variable('ccal_triangulate') and is_variable('ccal_project')
  test('triangulate-montecarlo', find_program('tools/test-triangulate-montecarlo.py'),
       args: [ccal_triangulate.full_path(), ccal_project.full_path()],
       env: {'CCAL_TOOL_WRAPPER': meson.get_external_property('tool_wrapper', '')},
       depends: [ccal_triangulate, ccal_project], suite: 'tools', timeout: 600)
endif
if is_variable('ccal_plan')
  test('ccal-plan', find_program('tools/test-ccal-plan.sh'),
       args: [ccal_plan.full_path()],
       env: {'CCAL_TOOL_WRAPPER': meson.get_external_property('tool_wrapper', ''),
             'CCAL_REAL': get_option('real')},
       depends: ccal_plan, suite: 'tools')
endif
if is_variable('ccal_triangulate')
  test('ccal-triangulate', find_program('tools/test-ccal-triangulate.sh'),
       args: [ccal_triangulate.full_path(), meson.project_source_root() / 'data' / 'kaneko2002'],
       env: {'CCAL_TOOL_WRAPPER': meson.get_external_property('tool_wrapper', ''),
             'CCAL_REAL': get_option('real')},
       depends: ccal_triangulate, suite: 'tools')
endif
if is_variable('ccal_capture') and is_variable('ccal_serial_tool')
  test('ccal-capture-serial', find_program('tools/test-capture-serial.py'),
       args: [ccal_capture.full_path(), ccal_serial_tool.full_path()],
       env: {'CCAL_TOOL_WRAPPER': meson.get_external_property('tool_wrapper', '')},
       depends: [ccal_capture, ccal_serial_tool], suite: 'tools', timeout: 300)
  test('serial-demo', find_program('tools/test-serial-demo.sh'),
       args: [ccal_capture.full_path(), ccal_serial_tool.full_path(), meson.project_source_root() / 'data'],
       env: {'CCAL_TOOL_WRAPPER': meson.get_external_property('tool_wrapper', ''),
             'CCAL_HAVE_YAML': yaml_dep.found() ? '1' : '0'},
       depends: [ccal_capture, ccal_serial_tool], suite: 'tools', timeout: 120)
endif
if is_variable('ccal_serial_tool')
  test('serial-restart', find_program('tools/test-serial-restart.py'),
       args: [ccal_serial_tool.full_path(), meson.project_source_root() / 'data'],
       env: {'CCAL_TOOL_WRAPPER': meson.get_external_property('tool_wrapper', ''),
             'CCAL_REAL': get_option('real')},
       depends: ccal_serial_tool, suite: 'tools', timeout: 120)
endif

# the lens models against OpenCV (python3-opencv) on the host
if hosted and not meson.is_cross_build() or meson.get_external_property('tool_wrapper', '') != ''
  lens_probe = executable('lens_probe', 'tools' / 'lens_probe.c',
    include_directories: ccal_inc, link_with: libccal_static, dependencies: libm)
  test('lens-opencv', find_program('tools/test-lens-opencv.py'), args: [lens_probe.full_path()],
       env: {'CCAL_TOOL_WRAPPER': meson.get_external_property('tool_wrapper', '')},
       depends: lens_probe, suite: 'tools', timeout: 300)
endif

# ccal-corner --image on rendered room corners (tests/unit/corner_scene.h) against their truth
if is_variable('ccal_corner')
  corner_render = executable('corner_render', 'tools' / 'corner_render.c',
    include_directories: [ccal_inc, include_directories('unit')], link_with: libccal_static,
    dependencies: libm)
  test('ccal-corner-photo', find_program('tools/test-ccal-corner-photo.py'),
       args: [ccal_corner.full_path(), corner_render.full_path()],
       env: {'CCAL_TOOL_WRAPPER': meson.get_external_property('tool_wrapper', ''),
             'CCAL_REAL': get_option('real')},
       depends: [ccal_corner, corner_render], suite: 'tools', timeout: 300)
endif

# ccal-pose and ccal_p3p against OpenCV (camera files: the tools' libyaml)
if is_variable('ccal_pose') and yaml_dep.found()
  p3p_probe = executable('p3p_probe', 'tools' / 'p3p_probe.c',
    include_directories: ccal_inc, link_with: libccal_static, dependencies: libm)
  test('ccal-pose', find_program('tools/test-ccal-pose.py'),
       args: [ccal_pose.full_path(), p3p_probe.full_path(), meson.project_source_root() / 'data'],
       env: {'CCAL_TOOL_WRAPPER': meson.get_external_property('tool_wrapper', ''),
             'CCAL_REAL': get_option('real')},
       depends: [ccal_pose, p3p_probe], suite: 'tools', timeout: 300)
endif

# ccal-calibrate against cv2.calibrateCamera on opencv-doc's photos and rendered corners
if is_variable('ccal_calibrate') and yaml_dep.found()
  test('ccal-calibrate', find_program('tools/test-ccal-calibrate.py'),
       args: [ccal_calibrate.full_path()],
       env: {'CCAL_TOOL_WRAPPER': meson.get_external_property('tool_wrapper', ''),
             'CCAL_REAL': get_option('real'), 'CCAL_SANITIZE': get_option('b_sanitize'),
             'CCAL_COVERAGE': get_option('b_coverage') ? 'true' : 'false'},
       depends: [ccal_calibrate], suite: 'tools', timeout: 600)
endif

# ccal-chessboard against cv2.findChessboardCorners + cornerSubPix on opencv-doc's photos
if is_variable('ccal_chessboard')
  test('ccal-chessboard', find_program('tools/test-ccal-chessboard.py'),
       args: [ccal_chessboard.full_path()] + (is_variable('ccal_calibrate') ? [ccal_calibrate.full_path()] : []),
       env: {'CCAL_TOOL_WRAPPER': meson.get_external_property('tool_wrapper', ''),
             'CCAL_REAL': get_option('real')},
       depends: is_variable('ccal_calibrate') ? [ccal_chessboard, ccal_calibrate] : [ccal_chessboard],
       suite: 'tools', timeout: 300)
endif

# ccal-chessboard --circles/--acircles against cv2.findCirclesGrid, rendered and printed grids
if is_variable('ccal_chessboard')
  test('ccal-circles', find_program('tools/test-ccal-circles.py'),
       args: [ccal_chessboard.full_path()],
       env: {'CCAL_TOOL_WRAPPER': meson.get_external_property('tool_wrapper', ''),
             'CCAL_REAL': get_option('real')},
       depends: ccal_chessboard, suite: 'tools', timeout: 300)
endif

# camera files against OpenCV and a YAML parser (needs the tools' libyaml)
if is_variable('ccal_project') and is_variable('ccal_corner') and is_variable('ccal_triangulate') and yaml_dep.found()
  test('camera-files', find_program('tools/test-camera-files.py'),
       args: [ccal_project.full_path(), ccal_corner.full_path(), meson.project_source_root() / 'data'],
       env: {'CCAL_TOOL_WRAPPER': meson.get_external_property('tool_wrapper', ''),
             'CCAL_REAL': get_option('real')},
       depends: [ccal_project, ccal_corner], suite: 'tools', timeout: 300)
  test('triangulate-camera-files', find_program('tools/test-triangulate-camera-files.py'),
       args: [ccal_triangulate.full_path(), meson.project_source_root() / 'data'],
       env: {'CCAL_TOOL_WRAPPER': meson.get_external_property('tool_wrapper', ''),
             'CCAL_REAL': get_option('real')},
       depends: [ccal_triangulate], suite: 'tools', timeout: 300)
  test('ccal-corner-lens', find_program('tools/test-ccal-corner-lens.py'),
       args: [ccal_corner.full_path()],
       env: {'CCAL_TOOL_WRAPPER': meson.get_external_property('tool_wrapper', ''),
             'CCAL_REAL': get_option('real')},
       depends: [ccal_corner], suite: 'tools', timeout: 300)
endif

# hostile input to every host tool that is built (regressions of the hardening work)
# the host tools that are built, as NAME=PATH arguments (and their targets)
built_tool_args = {}
built_tool_deps = {}
tool_input_args = [meson.project_source_root() / 'data']
tool_input_deps = []
foreach t : [['ccal-corner', 'ccal_corner'], ['ccal-project', 'ccal_project'], ['ccal-triangulate', 'ccal_triangulate'],
             ['ccal-plan', 'ccal_plan'], ['ccal-capture', 'ccal_capture'],
             ['ccal-serial', 'ccal_serial_tool'], ['ccal-calibrate', 'ccal_calibrate'],
             ['ccal-chessboard', 'ccal_chessboard']]
  if is_variable(t[1])
    built_tool_args += {t[0]: t[0] + '=' + get_variable(t[1]).full_path()}
    built_tool_deps += {t[0]: get_variable(t[1])}
    tool_input_args += built_tool_args[t[0]]
    tool_input_deps += built_tool_deps[t[0]]
  endif
endforeach
if tool_input_deps.length() > 0
  test('tool-inputs', find_program('tools/test-tool-inputs.py'), args: tool_input_args,
       env: {'CCAL_TOOL_WRAPPER': meson.get_external_property('tool_wrapper', ''),
             'CCAL_SANITIZE': get_option('b_sanitize')},
       depends: tool_input_deps, suite: 'tools', timeout: 300)
endif

# every tool's --svg picture: inside its canvas, marks inside panels, axes
# with units, legend, scale bar, rendered by librsvg (rsvg-convert)
pic_args = [meson.project_source_root() / 'data']
pic_deps = []
foreach name : ['ccal-corner', 'ccal-triangulate', 'ccal-plan', 'ccal-capture', 'ccal-calibrate', 'ccal-chessboard']
  if name in built_tool_args
    pic_args += built_tool_args[name]
    pic_deps += built_tool_deps[name]
  endif
endforeach
if pic_deps.length() > 0
  test('pictures', find_program('tools/test-pictures.py'), args: pic_args,
       env: {'CCAL_TOOL_WRAPPER': meson.get_external_property('tool_wrapper', '')},
       depends: pic_deps, suite: 'tools', timeout: 300)
endif

# The v4l2 port against PipeWire's V4L2 emulation (host builds without
# sanitizers: pw-v4l2 is an LD_PRELOAD library).
dbus_run = find_program('dbus-run-session', required: false)
pw_v4l2 = find_program('pw-v4l2', required: false)
if is_variable('ccal_capture') and not is_cross and get_option('b_sanitize') == 'none' and dbus_run.found() and pw_v4l2.found()
  test('v4l2-pipewire', dbus_run,
       args: ['--', find_program('ports/test-v4l2-pipewire.py').full_path(), ccal_capture.full_path()],
       depends: ccal_capture, suite: 'ports', timeout: 120, is_parallel: false)
endif

# the shared library exports exactly the public API (and the version script is current)
if is_variable('libccal_shared')
  test('exports', find_program('python3'),
       args: [meson.project_source_root() / 'scripts' / 'check-exports.py', libccal_shared.full_path()],
       depends: libccal_shared, suite: 'unit')
  test('exports-map', find_program('python3'),
       args: [meson.project_source_root() / 'scripts' / 'check-exports.py', '--check'], suite: 'unit')
endif
