#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Fetches CMocka's source from Debian's source archive for the cross builds,
# which compile its one C file themselves. It goes outside the source tree
# (Meson refuses include paths into it), is never committed, and is cached.
# Uses a private apt state directory, so the system's apt set-up is unchanged.
# Usage: scripts/fetch-cmocka.sh [DEST]   (default: ~/.cache/cornercal-deps)
# Prints the unpacked source directory.
set -euo pipefail
dest=${1:-${XDG_CACHE_HOME:-$HOME/.cache}/cornercal-deps}
ver=1.1.5
if [ -f "$dest/cmocka-$ver/src/cmocka.c" ]; then
  echo "$dest/cmocka-$ver"
  exit 0
fi
mkdir -p "$dest"
state=$(mktemp -d)
trap 'rm -rf "$state"' EXIT
mkdir -p "$state/lists/partial" "$state/cache/archives/partial" "$state/src"
suite=$(. /etc/os-release && echo "${VERSION_CODENAME:-bookworm}")
echo "deb-src http://deb.debian.org/debian $suite main" > "$state/sources.list"
opts=(-o "Dir::Etc::SourceList=$state/sources.list" -o "Dir::Etc::SourceParts=/dev/null"
      -o "Dir::State::Lists=$state/lists" -o "Dir::Cache=$state/cache"
      -o "APT::Sandbox::User=root")
apt-get "${opts[@]}" -qq update >&2
(cd "$state/src" && apt-get "${opts[@]}" -qq source --download-only cmocka >&2)
tarball=$(ls "$state"/src/cmocka_*.orig.tar.* | head -n 1)
tar -xf "$tarball" -C "$dest"
got=$(ls -d "$dest"/cmocka-*/ | head -n 1)
[ -f "$got/src/cmocka.c" ] || { echo "fetch-cmocka: no cmocka.c in $tarball" >&2; exit 1; }
echo "${got%/}"
