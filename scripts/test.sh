#!/usr/bin/env bash
# Builds roadloop and runs every test: the dev build (RelWithDebInfo), a bounded fuzz run
# (scripts/fuzz-smoke.sh) and then the whole suite again under AddressSanitizer + UBSan.
# Installs missing Debian packages first.
# Usage: scripts/test.sh [--quick]   (--quick: the dev build only)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh

jobs=$(nproc)
run_preset() {
  local preset=$1
  echo "== roadloop: $preset build =="
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  echo "== roadloop: $preset tests =="
  ctest --preset "$preset" -j "$jobs"
}

ROADLOOP_HEAVY_TESTS=1 run_preset dev  # the 10^7-vertex memory test; not under ASan
if [ "${1:-}" != "--quick" ]; then
  scripts/fuzz-smoke.sh  # each libFuzzer harness for 60 s from a copy of its corpus
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  run_preset asan
fi
