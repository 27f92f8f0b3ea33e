#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install, build, and run the factory acceptance test
# of an LDV on the simulated bench (ldvrig fat --sim: stage and belt over Modbus TCP on loopback,
# the LDV emulated under umockdev, a DUT with injected errors); then reproduce the paper's
# experiment on a simulated drive (ldvrig paper). Extra arguments go to `ldvrig fat`.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target ldvrig
rm -rf out/fat-sim
fat=0
./build/release/rig/ldvrig fat --sim --out out/fat-sim --db out/results.db "$@" || fat=$?
./build/release/rig/ldvrig -q paper --seed 1 --floor --out out/paper-seed1
exit "$fat"  # the FAT's verdict: 0 PASS, 1 FAIL, 2 ERROR, 3 ABORTED
