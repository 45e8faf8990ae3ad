#!/usr/bin/env bash
# Runs the fmi-crate importer tests (the packaged .so files, through the C
# ABI: instantiate, step, FMU states, reset, free) under valgrind memcheck.
# Fails on any memory error or definite leak. Needs dist/*.fmu (packaging).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v valgrind >/dev/null || { echo "memcheck: valgrind not installed" >&2; exit 1; }
bin=$(cargo test -p fmi-import-test --test closed_loop --no-run 2>&1 | grep -o 'target/[^ )]*/closed_loop-[0-9a-f]*' | tail -1)
[ -x "$bin" ] || { echo "memcheck: test binary not found" >&2; exit 1; }
root=$(pwd)
cd tests/fmi-import
valgrind --quiet --leak-check=full --errors-for-leak-kinds=definite --show-possibly-lost=no --error-exitcode=9 \
  "$root/$bin" --test-threads=1
echo "memcheck: no memory errors, no definite leaks"
