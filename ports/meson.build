# SPDX-License-Identifier: MIT
# Port layers: hosted systems only; each depends on the core, never the reverse.
subdir('posix-serial')
subdir('v4l2')
