#!/usr/bin/env bash
# Idempotent set-up of a Debian 12 machine for stratview (run as root from the repository root):
# Debian packages (Eigen 3.4, Ceres 2.1, OpenBLAS as the system BLAS, OpenCV 4.6, SQLite3,
# pybind11, gtest, benchmark, ninja)
# and a project virtualenv .venv with the Python tools and peers used by tests and benchmarks.
set -euo pipefail
cd "$(dirname "$0")/.."

APT_PACKAGES=(
  build-essential cmake ninja-build pkg-config git ccache clang-format
  libeigen3-dev libceres-dev libopencv-dev libsqlite3-dev pybind11-dev colmap
  libopenblas0-pthread
  libgtest-dev libbenchmark-dev
  python3 python3-dev python3-venv python3-pip
)

missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "[setup] installing Debian packages: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Debian's interpreter (the one python3-dev and python3-venv belong to).
PY=/usr/bin/python3
if [ ! -x .venv/bin/python ]; then
  echo "[setup] creating .venv"
  "$PY" -m venv .venv
fi
stamp=.venv/.stratview-requirements
want=$(sha256sum scripts/requirements.txt | cut -d' ' -f1)
# Reinstall when the requirements changed, or when the venv lost its packages (the stamp alone
# can survive a venv that was deleted and recreated).
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ] ||
   ! .venv/bin/python -c "import numpy, pytest, scikit_build_core, pybind11, pybind11_stubgen, dask.distributed" 2>/dev/null; then
  echo "[setup] installing Python requirements"
  .venv/bin/python -m pip install -q --upgrade pip
  .venv/bin/python -m pip install -q -r scripts/requirements.txt
  echo "$want" > "$stamp"
fi
echo "[setup] ok"
