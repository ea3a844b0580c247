#!/usr/bin/env bash
# Sets up the machine and runs every test: C++ (gtest via ctest) in Release, the same C++ tests
# again under -fsanitize=address,undefined, then the Python package (pip install .) with pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
JOBS=${JOBS:-$(nproc)}
# ccache (from setup) makes repeated runs on one machine rebuild only what changed.
LAUNCHER=()
command -v ccache > /dev/null && LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

echo "[test] C++ Release build"
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DSTRATVIEW_BUILD_TESTS=ON \
  -DSTRATVIEW_BUILD_VISION=ON -DSTRATVIEW_BUILD_COLMAP_PLUGIN=ON -DSTRATVIEW_BUILD_BENCHMARKS=ON "${LAUNCHER[@]}" > /dev/null
cmake --build build/release -j "$JOBS"
ctest --test-dir build/release --output-on-failure -j "$JOBS"

echo "[test] C++ sanitizer build (address, undefined)"
# -O0 without debug info: the sanitizers still see everything, and it compiles ~2× faster.
cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O0 -DSTRATVIEW_SANITIZE=ON \
  -DSTRATVIEW_BUILD_TESTS=ON -DSTRATVIEW_BUILD_VISION=ON -DSTRATVIEW_BUILD_COLMAP_PLUGIN=ON "${LAUNCHER[@]}" > /dev/null
cmake --build build/asan -j "$JOBS"
ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1} \
UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
  ctest --test-dir build/asan --output-on-failure -j "$JOBS"

echo "[test] Python package"
.venv/bin/python -m pip install -q --no-build-isolation .
set +e
.venv/bin/python -m pytest -q tests/python
rc=$?
set -e
if [ $rc -eq 5 ]; then
  echo "[test] pytest collected no tests (exit 5) — treated as success"
  rc=0
fi
[ $rc -eq 0 ] || exit $rc
echo "[test] all tests passed"
