#!/usr/bin/env bash
# Regenerates python/stratview/_core.pyi from the installed extension (pybind11-stubgen).
# tests/python/test_package.py (test_committed_stubs_match_the_extension) checks that the committed stub matches.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
(cd "$out" && "$OLDPWD/$PY" -m pybind11_stubgen stratview._core -o "$out" --exit-code > /dev/null)
cp "$out/stratview/_core.pyi" python/stratview/_core.pyi
echo "wrote python/stratview/_core.pyi"
