#!/usr/bin/env bash
# Install whatever is missing (Debian packages as root, then a virtual
# environment in .venv with wecpipe built from source) and run a job:
#   bash scripts/setup.sh run    # main job: power sweep of cases/cylinder2.toml -> results/cylinder2
#   bash scripts/setup.sh test   # the test suite (what CI runs)
set -euo pipefail
cd "$(dirname "$0")/.."
job="${1:-run}"

need=()
command -v g++ >/dev/null 2>&1 || need+=(g++)
command -v python3 >/dev/null 2>&1 || need+=(python3)
[ -f /usr/include/eigen3/Eigen/Core ] || need+=(libeigen3-dev)
if command -v python3 >/dev/null 2>&1; then
  python3 - <<'PY' || need+=(python3-dev)
import os, sys, sysconfig
sys.exit(0 if os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")) else 1)
PY
  if [ ! -x .venv/bin/python ]; then
    python3 -c "import ensurepip, venv" >/dev/null 2>&1 || need+=(python3-venv)
  fi
fi
if [ ${#need[@]} -gt 0 ]; then
  echo "installing Debian packages: ${need[*]}"
  if [ "$(id -u)" != 0 ]; then echo "error: run as root to install ${need[*]} (or install them yourself)" >&2; exit 1; fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}" >/dev/null
fi

if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip
# builds the C++ core (CMake, pybind11 and scikit-build-core come from PyPI in the build environment)
.venv/bin/python -m pip install -q -e '.[test]'

case "$job" in
  run)
    .venv/bin/wecpipe power-sweep cases/cylinder2.toml --pto linear --out results/cylinder2
    .venv/bin/wecpipe power-sweep cases/cylinder2.toml --pto coulomb --out results/cylinder2
    .venv/bin/wecpipe rao cases/cylinder2.toml --height 0.08 --b-pto 0 --out results/cylinder2
    ;;
  test)
    # one pytest-xdist worker per core, each on one OpenMP thread (tests/conftest.py); a test
    # file's tests stay on one worker, so its module fixtures run once
    .venv/bin/python -m pytest -q -n auto --dist loadfile --durations=15 tests
    ;;
  *)
    echo "usage: bash scripts/setup.sh run|test" >&2; exit 2 ;;
esac
