#!/usr/bin/env bash
# Runs the fmi-crate importer tests (the packaged .so files, through the C
# ABI: instantiate, step, FMU states, reset, free) and the robustness suite's
# lifecycle tests under valgrind memcheck, and its concurrency test under
# helgrind. Fails on any memory error, definite leak or data race. Needs
# dist/*.fmu (packaging).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
command -v valgrind >/dev/null || { echo "memcheck: valgrind not installed" >&2; exit 1; }
# The test executable as cargo reports it (honours CARGO_TARGET_DIR).
bin=$(cargo test -p fmi-import-test --test closed_loop --no-run --message-format=json 2>/dev/null |
  grep -o '"executable":"[^"]*closed_loop[^"]*"' | tail -1 | cut -d'"' -f4 || true)
[ -n "$bin" ] && [ -x "$bin" ] || { echo "memcheck: test binary not found (cargo test -p fmi-import-test --no-run failed?)" >&2; exit 1; }
cd tests/fmi-import
valgrind --quiet --leak-check=full --errors-for-leak-kinds=definite --show-possibly-lost=no --error-exitcode=9 \
  "$bin" --test-threads=1
# The robustness suite's lifecycle tests (tests/robustness/tests/lifecycle.rs): for every FMU
# in dist/, FMI_ROBUSTNESS_CYCLES instantiate -> initialize -> step -> free cycles with FMU
# states left live for fmi2FreeInstance, with and without fmi2Terminate, the fuzzy controllers
# reading their .fis rule bases at each instantiation; and FMI_ROBUSTNESS_RELOADS unzip ->
# dlopen -> instance -> dlclose rounds per FMU (3 here: valgrind rereads a library's symbols
# at every dlopen, about 2 s per round; outside valgrind the test does 50).
rbin=$(cargo test -p fmi-robustness --test lifecycle --no-run --message-format=json 2>/dev/null |
  grep -o '"executable":"[^"]*lifecycle[^"]*"' | tail -1 | cut -d'"' -f4 || true)
[ -n "$rbin" ] && [ -x "$rbin" ] || { echo "memcheck: lifecycle test binary not found (cargo test -p fmi-robustness --no-run failed?)" >&2; exit 1; }
vlog=$(mktemp)
vstatus=0
FMI_ROBUSTNESS_CYCLES="${FMI_ROBUSTNESS_CYCLES:-1000}" FMI_ROBUSTNESS_RELOADS="${FMI_ROBUSTNESS_RELOADS:-3}" \
  valgrind --leak-check=full --errors-for-leak-kinds=definite \
  --show-possibly-lost=no --error-exitcode=9 --log-file="$vlog" "$rbin" --test-threads=1 || vstatus=$?
grep -E "definitely lost|indirectly lost|no leaks are possible|ERROR SUMMARY" "$vlog" | sed 's/^==[0-9]*== */memcheck (lifecycle cycles): /' || true
[ "$vstatus" -eq 0 ] || { cat "$vlog" >&2; rm -f "$vlog"; exit "$vstatus"; }
rm -f "$vlog"
echo "memcheck: no memory errors, no definite leaks"

# Thread checker: the concurrency test (tests/robustness/tests/concurrency.rs: 8 instances of
# every FMU on 8 threads, compared with the same runs one after another) under helgrind, with
# FMI_CONCURRENCY_SECONDS of simulated time per run. The test re-executes itself once per FMU,
# so --trace-children follows those processes. tests/robustness/helgrind.supp drops the races
# helgrind reports in the test executable's own std/libtest code (futex-based synchronisation
# it cannot see; the file explains each); any race with an FMU frame innermost fails the run.
cbin=$(cargo test -p fmi-robustness --test concurrency --no-run --message-format=json 2>/dev/null |
  grep -o '"executable":"[^"]*concurrency[^"]*"' | tail -1 | cut -d'"' -f4 || true)
[ -n "$cbin" ] && [ -x "$cbin" ] || { echo "helgrind: concurrency test binary not found (cargo test -p fmi-robustness --no-run failed?)" >&2; exit 1; }
hlog=$(mktemp -d)
hstatus=0
FMI_CONCURRENCY_SECONDS="${FMI_CONCURRENCY_SECONDS:-0.1}" valgrind --tool=helgrind --trace-children=yes \
  --suppressions="$root/tests/robustness/helgrind.supp" --error-exitcode=9 --log-file="$hlog/helgrind.%p" \
  "$cbin" --test-threads=1 --nocapture >"$hlog/stdout" 2>&1 || hstatus=$?
# One log per process: the parent and one child per FMU.
races=$(cat "$hlog"/helgrind.* | grep -c "Possible data race" || true)
grep -h "ERROR SUMMARY" "$hlog"/helgrind.* | sed 's/^==[0-9]*== */helgrind (concurrency): /'  || true
grep -E "concurrency: tried" "$hlog/stdout" | sed 's/^/helgrind (concurrency): /' || true
if [ "$hstatus" -ne 0 ] || [ "$races" -ne 0 ]; then
  cat "$hlog/stdout" "$hlog"/helgrind.* >&2
  rm -rf "$hlog"
  echo "helgrind: $races possible data races (status $hstatus)" >&2
  exit 9
fi
rm -rf "$hlog"
echo "helgrind: no data races"
