# Sourced by the install and test scripts: choose the Python to use and export $PY.
# A Debian 12 system Python is "externally managed" (PEP 668) and refuses pip installs, so there we
# make and use ./.venv; a pyenv/conda/user Python is used as it is.
PY=python3
if [ -x .venv/bin/python ]; then
  PY=.venv/bin/python
elif [ -f "$(python3 -c 'import sysconfig; print(sysconfig.get_path("stdlib"))')/EXTERNALLY-MANAGED" ]; then
  if ! python3 -m venv --help >/dev/null 2>&1 || ! python3 -c 'import ensurepip' >/dev/null 2>&1; then
    SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq python3-venv >/dev/null
  fi
  python3 -m venv .venv
  PY=.venv/bin/python
fi
export PY
