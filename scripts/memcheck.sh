#!/usr/bin/env bash
# Runs the fmi-crate importer tests (the packaged .so files, through the C
# ABI: instantiate, step, FMU states, reset, free) under valgrind memcheck.
# Fails on any memory error or definite leak. Needs dist/*.fmu (packaging).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v valgrind >/dev/null || { echo "memcheck: valgrind not installed" >&2; exit 1; }
# The test executable as cargo reports it (honours CARGO_TARGET_DIR).
bin=$(cargo test -p fmi-import-test --test closed_loop --no-run --message-format=json 2>/dev/null |
  grep -o '"executable":"[^"]*closed_loop[^"]*"' | tail -1 | cut -d'"' -f4 || true)
[ -n "$bin" ] && [ -x "$bin" ] || { echo "memcheck: test binary not found (cargo test -p fmi-import-test --no-run failed?)" >&2; exit 1; }
cd tests/fmi-import
valgrind --quiet --leak-check=full --errors-for-leak-kinds=definite --show-possibly-lost=no --error-exitcode=9 \
  "$bin" --test-threads=1
echo "memcheck: no memory errors, no definite leaks"
