#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The README's build without Meson, run exactly as written: the lines of its
# <!-- plain-build --> block, in a scratch copy of include/, src/ and
# tests/plain/ (host cc and arm-none-eabi-gcc; the Cortex-M lines are
# skipped with a note when that compiler is missing). Also checks that
# include/ccal/config.h is config.h.in with the defaults.
# Usage: bash scripts/check-plain-build.sh
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
python3 "$top/scripts/gen-default-config.py" --check
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/tests"
cp -r "$top/include" "$top/src" "$work/"
cp -r "$top/tests/plain" "$work/tests/"
rm -f "$work/include/ccal/config.h.in" "$work/include/ccal/meson.build" "$work/src/meson.build"
awk '/<!-- plain-build -->/ {on = 1; next} /<!-- \/plain-build -->/ {on = 0} on && !/^```/' "$top/README.md" \
  > "$work/recipe.sh"
[ -s "$work/recipe.sh" ] || { echo "check-plain-build: no plain-build block in README.md"; exit 1; }
if ! command -v arm-none-eabi-gcc > /dev/null; then
  echo "check-plain-build: arm-none-eabi-gcc not installed: the Cortex-M lines are not run"
  sed -i '/arm-none-eabi\|my_ccal_config\|mfloat-abi\|CCAL_USER_CONFIG_FILE/d' "$work/recipe.sh"
fi
cd "$work"
if ! bash -euo pipefail -x recipe.sh > recipe.log 2>&1; then
  cat recipe.log
  echo "check-plain-build: FAILED"
  exit 1
fi
grep -v '^+' recipe.log || true
# the firmware library holds the API, and its configuration is single
# precision with 64 points (the user header's values, the rest defaults)
if [ -f libcornercal-m4f.a ]; then
  arm-none-eabi-nm libcornercal-m4f.a > nm.txt
  grep -q ' T ccal_camera_project$' nm.txt ||
    { echo "check-plain-build: libcornercal-m4f.a has no ccal_camera_project"; exit 1; }
  printf '#include <ccal/ccal.h>\nCCAL_STATIC_ASSERT(sizeof(ccal_real) == 4 && CCAL_MAX_POINTS == 64 && CCAL_MAX_CAMERAS == 4, user_config);\n' > cfg.c
  arm-none-eabi-gcc -std=c99 -I. -Iinclude -DCCAL_USER_CONFIG_FILE='"my_ccal_config.h"' -c cfg.c ||
    { echo "check-plain-build: the user configuration did not take effect"; exit 1; }
fi
echo "check-plain-build: ok"
