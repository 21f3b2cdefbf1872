#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The demo command: installs what is missing, builds the tools and runs the
# demo on bundled data. Usage: bash scripts/demo.sh
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
bash scripts/deps.sh demo
if [ ! -f build/demo/build.ninja ]; then
  meson setup build/demo -Dtests=disabled -Dbuildtype=release > /dev/null
fi
ninja -C build/demo > /dev/null
build/demo/tools/ccal-corner --svg build/demo/exp1.svg data/fukada1991/exp1.corner
echo
echo "(drawing of the residuals: build/demo/exp1.svg)"
