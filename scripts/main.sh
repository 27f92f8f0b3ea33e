#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install, build, and reproduce the paper's
# experiment on a simulated drive (ldvrig paper). Extra arguments go to `ldvrig paper`.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target ldvrig
./build/release/rig/ldvrig paper --seed 1 --floor --out out/paper-seed1 "$@"
