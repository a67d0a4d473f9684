#!/usr/bin/env bash
# The whole suite with pytest: the layering contracts (import-linter, tests/test_layering.py), GUI tests
# under Xvfb (pytest-xvfb), renderer tests on headless EGL. Exits non-zero if anything fails.
set -euo pipefail
cd "$(dirname "$0")/.."
export PYOPENGL_PLATFORM=egl        # PyOpenGL through EGL: works headless and inside Qt's xcb GL widgets
export QT_QPA_PLATFORM=xcb          # real GL contexts need xcb (Xvfb); Qt's offscreen platform has none
. scripts/python-env.sh
"$PY" -m pytest -q -p no:cacheprovider "$@"
