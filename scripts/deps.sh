#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs the Debian packages that are missing (apt-get; root or sudo).
# Usage: scripts/deps.sh demo|test|bench
set -euo pipefail
case "${1:-}" in
  demo) pkgs=(meson ninja-build gcc pkg-config libc6-dev python3 libyaml-dev libpng-dev libjpeg62-turbo-dev) ;;
  test) pkgs=(meson ninja-build gcc pkg-config libc6-dev python3 libcmocka-dev xz-utils dpkg-dev
              gcc-arm-none-eabi binutils-arm-none-eabi picolibc-arm-none-eabi qemu-system-arm
              qemu-user gcc-arm-linux-gnueabihf libc6-dev-armhf-cross binutils-arm-linux-gnueabihf
              clang libclang-rt-14-dev clang-tidy cppcheck gcovr cmake
              pipewire pipewire-bin pipewire-v4l2 wireplumber gstreamer1.0-pipewire gstreamer1.0-tools
              gstreamer1.0-plugins-base gstreamer1.0-plugins-good dbus-daemon python3-opencv python3-numpy python3-yaml libyaml-dev
              libpng-dev libjpeg62-turbo-dev librsvg2-bin opencv-doc g++ libopencv-dev) ;;
  bench) pkgs=(meson ninja-build gcc g++ pkg-config libc6-dev python3 libpng-dev libjpeg62-turbo-dev
               valgrind libopencv-dev opencv-doc) ;;
  *) echo "usage: $0 demo|test|bench" >&2; exit 2 ;;
esac
# the armhf build's own libyaml comes from Debian's armhf architecture
if [ "$1" = test ]; then
  pkgs+=(libyaml-dev:armhf libpng-dev:armhf libjpeg62-turbo-dev:armhf)
fi
missing=()
for p in "${pkgs[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "installing: ${missing[*]}"
SUDO=
if [ "$(id -u)" -ne 0 ]; then
  SUDO=sudo
fi
export DEBIAN_FRONTEND=noninteractive
case " ${missing[*]} " in
  *:armhf\ *)
    if ! dpkg --print-foreign-architectures | grep -qx armhf; then
      $SUDO dpkg --add-architecture armhf
    fi ;;
esac
$SUDO apt-get update -qq || echo "deps: apt-get update reported errors; trying the install anyway" >&2
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
