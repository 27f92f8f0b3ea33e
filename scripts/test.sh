#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: install, then build and run ctest in the
# release build, under AddressSanitizer and UndefinedBehaviorSanitizer, and the fuzz targets'
# short runs (clang). Warnings are errors in every build.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh

run_preset() {
  local preset=$1
  echo "=== ${preset}: configure and build"
  cmake --preset "${preset}" >/dev/null
  cmake --build --preset "${preset}"
  echo "=== ${preset}: test"
  ctest --preset "${preset}" -j2
}

run_preset release
run_preset asan
run_preset fuzz
