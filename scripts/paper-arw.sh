#!/usr/bin/env bash
# How Fig. 10 depends on the gyros' angle random walk, which the paper does not give: the paper's
# table (scripts/paper-seeds.sh) for each ARW, reduced to the range over the seeds of the figures
# that the alignment's heading and tilt decide, with the paper's values beside them.
# Usage: scripts/paper-arw.sh [ARW_DEG_RTH...]   (default 0.0005 0.001 0.0015 0.002 0.0035; seeds 1-10)
set -euo pipefail
cd "$(dirname "$0")/.."
arws=("$@")
[[ ${#arws[@]} -gt 0 ]] || arws=(0.0005 0.001 0.0015 0.002 0.0035)
for a in "${arws[@]}"; do ./scripts/paper-seeds.sh --arw-deg-rth "$a" > /dev/null; done
python3 - "${arws[@]}" <<'PY'
import json, sys
rows = [("pure INS, horizontal (Fig. 5)", "ins", "max_horizontal_error_truth_m", 1020),
        ("DR, calibrated, horizontal (Fig. 10a)", "dr_calibrated", "max_horizontal_error_truth_m", 5.5),
        ("DR, calibrated, altitude (Fig. 10b)", "dr_calibrated", "max_altitude_error_truth_m", 0.36)]
print("| ARW [deg/sqrt(h)] | " + " | ".join(f"{name} (paper {paper})" for name, _, _, paper in rows)
      + " | seeds with Fig. 10a >= 5.5 m and Fig. 10b <= 0.36 m |")
print("| ---: |" + " ---: |" * (len(rows) + 1))
for a in sys.argv[1:]:
    runs = [{f: json.load(open(f"out/paper-seeds-paper-arw{a}/seed{s}/{f}.json")) for f in ("ins", "dr_calibrated")} for s in range(1, 11)]
    cells = []
    for name, f, key, paper in rows:
        vals = [r[f][key] for r in runs]
        lo, hi = min(vals), max(vals)
        digits = 0 if hi >= 100 else 2
        cells.append(f"{lo:.{digits}f} to {hi:.{digits}f} ({'inside' if lo <= paper <= hi else 'outside'})")
    # A seed as far off as the paper horizontally and as close in altitude: the paper's pair at once.
    both = [str(s + 1) for s, r in enumerate(runs)
            if r["dr_calibrated"]["max_horizontal_error_truth_m"] >= 5.5 and r["dr_calibrated"]["max_altitude_error_truth_m"] <= 0.36]
    print(f"| {a} | " + " | ".join(cells) + f" | {', '.join(both) or 'none'} |")
PY
