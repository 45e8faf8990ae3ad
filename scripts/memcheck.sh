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
# The robustness suite's lifecycle test (tests/robustness/tests/lifecycle.rs): for every FMU
# in dist/, FMI_ROBUSTNESS_CYCLES instantiate -> initialize -> step -> free cycles with FMU
# states left live for fmi2FreeInstance (1000 cycles x 7 FMUs: about 80 s under valgrind).
rbin=$(cargo test -p fmi-robustness --test lifecycle --no-run --message-format=json 2>/dev/null |
  grep -o '"executable":"[^"]*lifecycle[^"]*"' | tail -1 | cut -d'"' -f4 || true)
[ -n "$rbin" ] && [ -x "$rbin" ] || { echo "memcheck: lifecycle test binary not found (cargo test -p fmi-robustness --no-run failed?)" >&2; exit 1; }
vlog=$(mktemp)
vstatus=0
FMI_ROBUSTNESS_CYCLES="${FMI_ROBUSTNESS_CYCLES:-1000}" valgrind --leak-check=full --errors-for-leak-kinds=definite \
  --show-possibly-lost=no --error-exitcode=9 --log-file="$vlog" "$rbin" --test-threads=1 || vstatus=$?
grep -E "definitely lost|indirectly lost|no leaks are possible|ERROR SUMMARY" "$vlog" | sed 's/^==[0-9]*== */memcheck (lifecycle cycles): /' || true
[ "$vstatus" -eq 0 ] || { cat "$vlog" >&2; rm -f "$vlog"; exit "$vstatus"; }
rm -f "$vlog"
echo "memcheck: no memory errors, no definite leaks"
