# SPDX-License-Identifier: MIT
# Host tools (Linux/POSIX host assumed: they use stdio and the heap).
tool_csv = static_library('ccal_tool_csv', 'csv.c', include_directories: ccal_inc)
# what every tool needs: option parsing, JSON numbers, checked output
tool_common = static_library('ccal_tool_common', 'args.c', 'out.c', 'plot.c', include_directories: ccal_inc)
# camera files (OpenCV and ROS YAML) through Debian's libyaml: required on
# the host and with -Dcamera_files=enabled; a cross build without the
# target's libyaml (auto) builds the tools with camera files refused at run
# time (and registers no camera-file test); disabled leaves them out
camera_files = get_option('camera_files')
if camera_files.disabled()
  yaml_dep = dependency('', required: false)
else
  yaml_dep = dependency('yaml-0.1', required: camera_files.enabled() or not meson.is_cross_build())
endif
tool_camfile = static_library('ccal_tool_camfile', 'camera_file.c', include_directories: ccal_inc,
  c_args: ['-DCCAL_HAVE_YAML=@0@'.format(yaml_dep.found() ? 1 : 0)],
  link_with: libccal_static, dependencies: [yaml_dep, libm])
ccal_project = executable('ccal-project', 'ccal-project.c',
  link_with: [libccal_static, tool_csv, tool_common, tool_camfile],
  include_directories: ccal_inc,
  dependencies: [libm, yaml_dep],
  install: true)
ccal_pose = executable('ccal-pose', 'ccal-pose.c',
  link_with: [libccal_static, tool_csv, tool_common, tool_camfile],
  include_directories: ccal_inc,
  dependencies: [libm, yaml_dep],
  install: true)
# images for ccal-calibrate: Debian's libpng and libjpeg-turbo, required on
# the host; a cross build without the target's libraries reads PGM only
img_png_dep = dependency('libpng', required: not meson.is_cross_build())
img_jpeg_dep = dependency('libjpeg', required: not meson.is_cross_build())
tool_image = static_library('ccal_tool_image', 'image_file.c', 'pgm.c',
  c_args: ['-DCCAL_HAVE_PNG=@0@'.format(img_png_dep.found() ? 1 : 0),
           '-DCCAL_HAVE_JPEG=@0@'.format(img_jpeg_dep.found() ? 1 : 0)],
  dependencies: [img_png_dep, img_jpeg_dep])
# a frame as a picture's panel (the PNG through libpng when found)
tool_frame = static_library('ccal_tool_frame', 'frame_plot.c', img_png_dep.found() ? files('png_embed.c') : [],
  c_args: ['-DCCAL_HAVE_PNG=@0@'.format(img_png_dep.found() ? 1 : 0)],
  dependencies: img_png_dep)
ccal_chessboard = executable('ccal-chessboard', 'ccal-chessboard.c',
  link_with: [libccal_static, tool_common, tool_image, tool_frame],
  include_directories: ccal_inc,
  dependencies: [libm, img_png_dep, img_jpeg_dep],
  install: true)
ccal_calibrate = executable('ccal-calibrate', 'ccal-calibrate.c',
  link_with: [libccal_static, tool_csv, tool_common, tool_camfile, tool_image],
  include_directories: ccal_inc,
  dependencies: [libm, yaml_dep, img_png_dep, img_jpeg_dep],
  install: true)
ccal_corner = executable('ccal-corner', 'ccal-corner.c', 'corner_file.c',
  link_with: [libccal_static, tool_common, tool_camfile, tool_csv, tool_image],
  include_directories: ccal_inc,
  dependencies: [libm, yaml_dep, img_png_dep, img_jpeg_dep],
  install: true)
ccal_plan = executable('ccal-plan', 'ccal-plan.c',
  link_with: [libccal_static, tool_common],
  include_directories: ccal_inc,
  dependencies: libm,
  install: true)
ccal_triangulate = executable('ccal-triangulate', 'ccal-triangulate.c', 'tri_file.c',
  link_with: [libccal_static, tool_common, tool_camfile],
  include_directories: ccal_inc,
  dependencies: [libm, yaml_dep],
  install: true)
if is_variable('ccal_serial_dep') and is_variable('ccal_v4l2_dep')
  # the SVG's frame as a PNG through tool_frame (libpng: required on the
  # host; a cross build without the target's libpng draws the detections only)
  ccal_capture = executable('ccal-capture', 'ccal-capture.c',
    link_with: [tool_common, tool_frame, tool_image],
    dependencies: [ccal_serial_dep, ccal_v4l2_dep, img_png_dep, img_jpeg_dep],
    install: true)
endif
if is_variable('ccal_serial_dep')
  ccal_serial_tool = executable('ccal-serial', 'ccal-serial.c', 'scene_file.c',
    link_with: [tool_common, tool_camfile],
    dependencies: [ccal_serial_dep, yaml_dep],
    install: true)
endif
