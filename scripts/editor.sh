#!/usr/bin/env bash
# Launch the editor with the Python that scripts/install.sh installed it into (arguments pass through).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
PY=python3
[ -x "$here/.venv/bin/python" ] && PY="$here/.venv/bin/python"
exec "$PY" -m animeditor "$@"
