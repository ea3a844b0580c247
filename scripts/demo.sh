#!/usr/bin/env bash
# Sets up the machine, builds and installs the Python package, and runs the demo.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
echo "[demo] building and installing stratview into .venv"
.venv/bin/python -m pip install -q --no-build-isolation .
.venv/bin/python -m stratview.demo "$@"
echo "[demo] outputs in stratview_demo/ (images, COLMAP database, stratview_model/, top_view.png, results.md)"
