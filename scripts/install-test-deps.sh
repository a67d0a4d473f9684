#!/usr/bin/env bash
# Install what the test suite needs: Debian packages for headless Qt/OpenGL (Xvfb, Mesa llvmpipe, EGL,
# the xcb libraries Qt loads), Blender 3.4 and Node.js as outside references, the npm packages the
# interoperability tests run, and this package with its test extras. Installs only what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

DEBS="xvfb xauth libgl1-mesa-dri libgl1 libegl1 libegl-mesa0 libglx-mesa0 libxkbcommon-x11-0 \
libxcb-cursor0 libxcb-icccm4 libxcb-keysyms1 libxcb-shape0 libxcb-xinerama0 libxcb-randr0 \
libxcb-render-util0 libxcb-image0 libfontconfig1 libdbus-1-3 blender python3-numpy"

if command -v apt-get >/dev/null 2>&1; then
  missing=""
  for p in $DEBS; do
    dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"
  done
  if [ -n "$missing" ]; then
    SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing >/dev/null
  fi
fi

. scripts/python-env.sh
"$PY" -m pip install -q --disable-pip-version-check -e ".[test]"

# The interoperability tests (tests/interop) run the Khronos glTF validator and three.js under node:
# the exact versions of tests/interop/package-lock.json, into tests/interop/node_modules (gitignored).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  if command -v apt-get >/dev/null 2>&1; then
    SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends nodejs npm >/dev/null
  fi
fi
if command -v npm >/dev/null 2>&1; then
  if [ ! -f tests/interop/node_modules/.package-lock.json ] || \
     ! cmp -s tests/interop/package-lock.json tests/interop/node_modules/.lock-installed 2>/dev/null; then
    (cd tests/interop && npm ci --no-audit --no-fund --loglevel=error && cp package-lock.json node_modules/.lock-installed)
  fi
fi
