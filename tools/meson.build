# Host tools (Linux/POSIX host assumed: they use stdio and the heap).
tool_csv = static_library('ccal_tool_csv', 'csv.c', include_directories: ccal_inc)
# what every tool needs: option parsing, JSON numbers, checked output
tool_common = static_library('ccal_tool_common', 'args.c', 'out.c')
ccal_project = executable('ccal-project', 'ccal-project.c',
  link_with: [libccal_static, tool_csv, tool_common],
  include_directories: ccal_inc,
  dependencies: libm,
  install: true)
ccal_corner = executable('ccal-corner', 'ccal-corner.c', 'corner_file.c',
  link_with: [libccal_static, tool_common],
  include_directories: ccal_inc,
  dependencies: libm,
  install: true)
ccal_plan = executable('ccal-plan', 'ccal-plan.c',
  link_with: [libccal_static, tool_common],
  include_directories: ccal_inc,
  dependencies: libm,
  install: true)
ccal_triangulate = executable('ccal-triangulate', 'ccal-triangulate.c', 'tri_file.c',
  link_with: [libccal_static, tool_common],
  include_directories: ccal_inc,
  dependencies: libm,
  install: true)
if is_variable('ccal_serial_dep') and is_variable('ccal_v4l2_dep')
  ccal_capture = executable('ccal-capture', 'ccal-capture.c', 'pgm.c',
    link_with: tool_common,
    dependencies: [ccal_serial_dep, ccal_v4l2_dep],
    install: true)
endif
if is_variable('ccal_serial_dep')
  ccal_serial_tool = executable('ccal-serial', 'ccal-serial.c', 'scene_file.c',
    link_with: tool_common,
    dependencies: ccal_serial_dep,
    install: true)
endif
