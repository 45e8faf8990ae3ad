#!/usr/bin/env bash
# The whole test suite: Rust unit and integration tests (including loading
# the packaged FMUs through the `fmi` crate), then the fmpy tests.
set -euo pipefail
cd "$(dirname "$0")/.."

# The `fmi` importer crate used by tests/fmi-import runs bindgen, which
# needs libclang (Debian: libclang-dev).
if ! ls /usr/lib/llvm-*/lib/libclang*.so* >/dev/null 2>&1 && ! ldconfig -p 2>/dev/null | grep -q libclang; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "installing libclang-dev (needed by the fmi importer crate)"
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libclang-dev
  else
    echo "scripts/test.sh: libclang is missing; install it (Debian/Ubuntu: sudo apt-get install libclang-dev)" >&2
    exit 1
  fi
fi

scripts/venv.sh
cargo run --release -p packaging
cargo test --workspace
.venv/bin/python -m pytest tests/python -q
