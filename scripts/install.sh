#!/usr/bin/env bash
# Install the editor: the system libraries Qt and OpenGL load (when apt is available and they are
# missing), then animeditor itself (into ./.venv on an "externally managed" Debian Python).
set -euo pipefail
cd "$(dirname "$0")/.."

DEBS="libgl1 libegl1 libgl1-mesa-dri libegl-mesa0 libglx-mesa0 libxkbcommon-x11-0 libxcb-cursor0 \
libxcb-icccm4 libxcb-keysyms1 libxcb-shape0 libxcb-xinerama0 libxcb-randr0 libxcb-render-util0 \
libxcb-image0 libfontconfig1 libdbus-1-3 python3-pip"
if command -v apt-get >/dev/null 2>&1; then
  missing=""
  for p in $DEBS; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
  if [ -n "$missing" ]; then
    SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing >/dev/null
  fi
fi
. scripts/python-env.sh
"$PY" -m pip install -q --disable-pip-version-check -e .
