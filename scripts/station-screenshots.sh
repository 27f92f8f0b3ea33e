#!/usr/bin/env bash
# The station page's screenshots in docs/images (station-idle, -running, -pass, -aborted, -fail),
# taken by the browser test of the page (tests/browser/station_page_test.py) on the simulated bench.
#   scripts/station-screenshots.sh [BUILD_DIR]   (default build/release)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build/release}"
python3 "$here/tests/browser/station_page_test.py" "$build/rig/ldvrig" "$here/tests/rig/plans/fat-quick.toml" "$here/docs/images"
