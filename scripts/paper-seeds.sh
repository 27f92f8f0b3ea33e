#!/usr/bin/env bash
# The figures of the closing note of the foundation issue: the paper reproduction with its
# floor over seeds 1 to 3 (or the seeds given). Needs a release build (scripts/main.sh makes one).
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=("${@:-1 2 3}")
for seed in ${seeds[@]}; do
  ./build/release/rig/ldvrig -q paper --seed "$seed" --floor --out "out/paper-seed$seed"
done
