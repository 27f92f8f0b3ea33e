#!/usr/bin/env bash
# The figures of docs/results.md: the load test's (eight stations, 250 runs each, into one
# throw-away PostgreSQL; out/results-load.json) and the fleet report's screenshot
# (docs/images/fleet-report.png, from four synthetic stations of which ST-03 drifts).
# Needs the release build (cmake --preset release && cmake --build build/release -j2).
set -euo pipefail
cd "$(dirname "$0")/.."
build=build/release
mkdir -p out
LDVRIG_LOAD_FIGURES=$PWD/out/results-load.json ./scripts/with-postgres.sh \
  "$build/tests/postgres_tests" --gtest_filter='ResultLoad.*' >/dev/null
echo "load: $(tr -d '\n ' <out/results-load.json)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build/tests/make_fleet" "$work/fleet.db" --stations 4 --runs 60 --drifting 2
"$build/rig/ldvrig" results report --db "$work/fleet.db" --out "$work/fleet.html"
cp "$work/fleet.html" out/fleet-report.html
./tests/browser/page_check.py "file://$work/fleet.html" --width 1280 --height 2600 --screenshot docs/images/fleet-report.png >/dev/null
echo "wrote out/fleet-report.html and docs/images/fleet-report.png"
