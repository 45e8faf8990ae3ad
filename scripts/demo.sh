#!/usr/bin/env bash
# Builds the libraries, packages dist/*.fmu, and runs the closed-loop demo
# (plant + PID): prints a metrics table and writes dist/demo.png.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/venv.sh
cargo run --release -p packaging
.venv/bin/python demo/demo.py --out dist/demo.png "$@"
