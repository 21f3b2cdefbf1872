# SPDX-License-Identifier: MIT
ver = meson.project_version().split('.')
conf = configuration_data()
conf.set10('CCAL_REAL_IS_FLOAT', get_option('real') == 'float')
conf.set('CCAL_MAX_POINTS', get_option('max_points'))
conf.set('CCAL_MAX_CAMERAS', get_option('max_cameras'))
conf.set('CCAL_MAX_VIEWS', get_option('max_views'))
conf.set('CCAL_MAX_UNKNOWN_POINTS', get_option('max_unknown_points'))
conf.set('CCAL_VERSION_MAJOR_', ver[0])
conf.set('CCAL_VERSION_MINOR_', ver[1])
conf.set('CCAL_VERSION_PATCH_', ver[2])
conf.set_quoted('CCAL_VERSION_STRING', meson.project_version())
config_h = configure_file(input: 'config.h.in', output: 'config.h',
                          configuration: conf)

ccal_headers = files('ccal.h', 'status.h', 'geom.h', 'camera.h', 'intrinsic.h',
                     'corner.h', 'twopoint.h', 'refine.h', 'uncertainty.h', 'kaneko.h',
                     'dlt.h', 'triangulate.h', 'wire.h', 'detect.h', 'lens.h',
                     'stats.h', 'pnp.h', 'calib.h', 'chessboard.h', 'circles.h', 'cornerimg.h')
install_headers(ccal_headers, config_h, subdir: 'ccal')
