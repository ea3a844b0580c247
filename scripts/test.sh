#!/usr/bin/env bash
# Sets up the machine and runs every test: C++ (gtest via ctest) in Release, the Python package
# (pip install . from the same Release tree), the C++ tests again under -fsanitize=address,undefined,
# then pytest (pytest-xdist, one worker per core).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
JOBS=${JOBS:-$(nproc)}
# ccache (from setup) makes repeated runs on one machine rebuild only what changed.
LAUNCHER=()
command -v ccache > /dev/null && LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

PY=.venv/bin/python
PYBIND11_DIR=$($PY -m pybind11 --cmakedir)
# One Release tree serves the C++ tests, the benchmarks and the Python package: pip builds the wheel
# in it (scikit-build-core's build-dir), so the library and the extension are compiled once.
RELEASE_DEFS=(-DCMAKE_BUILD_TYPE=Release -DSTRATVIEW_BUILD_TESTS=ON -DSTRATVIEW_BUILD_PYTHON=ON
  -DSTRATVIEW_BUILD_VISION=ON -DSTRATVIEW_BUILD_COLMAP_PLUGIN=ON -DSTRATVIEW_BUILD_BENCHMARKS=ON
  -DPython_EXECUTABLE="$PWD/$PY" -Dpybind11_DIR="$PYBIND11_DIR")

echo "[test $((SECONDS / 60)) min] C++ Release build (library, tests, benchmarks, Python extension)"
cmake -S . -B build/release -G Ninja "${RELEASE_DEFS[@]}" "${LAUNCHER[@]}" > /dev/null
cmake --build build/release -j "$JOBS"
ctest --test-dir build/release --output-on-failure -j "$JOBS"

echo "[test $((SECONDS / 60)) min] Python package (built in build/release)"
SKB=(-C build-dir=build/release)
for d in "${RELEASE_DEFS[@]}" "${LAUNCHER[@]}"; do
  d=${d#-D}
  SKB+=(-C "cmake.define.${d%%=*}=${d#*=}")
done
$PY -m pip install -q --no-build-isolation "${SKB[@]}" .

echo "[test $((SECONDS / 60)) min] C++ sanitizer build (address, undefined)"
# -O1 without debug info: the sanitizers see everything they see at -O0, it compiles in about the
# same time, and the tests (Eigen, Ceres) run several times faster than at -O0.
cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O1 -DSTRATVIEW_SANITIZE=ON \
  -DSTRATVIEW_BUILD_TESTS=ON -DSTRATVIEW_BUILD_VISION=ON -DSTRATVIEW_BUILD_COLMAP_PLUGIN=ON "${LAUNCHER[@]}" > /dev/null
cmake --build build/asan -j "$JOBS"
ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1} \
UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
  ctest --test-dir build/asan --output-on-failure -j "$JOBS"

echo "[test $((SECONDS / 60)) min] Python tests"
set +e
$PY -m pytest -q -n "$JOBS" tests/python
rc=$?
set -e
if [ $rc -eq 5 ]; then
  echo "[test] pytest collected no tests (exit 5) — treated as success"
  rc=0
fi
[ $rc -eq 0 ] || exit $rc
echo "[test $((SECONDS / 60)) min] all tests passed"
