#!/usr/bin/env bash
# The paper's table over many seeds: `ldvrig paper` on each seed (1 to 10 unless seeds are given),
# then one row per figure with every seed, their range, and the paper's value beside it: inside or
# outside our range, or for Fig. 7 (which the route's geometry fixes) how far our mean is from it;
# the LDV's rows and then the odometer's, and each calibration's error / sigma with its RMS. Needs a release build (scripts/main.sh makes one).
# --arw-deg-rth gives the gyros' angle random walk (the paper does not; scripts/paper-arw.sh).
# Usage: scripts/paper-seeds.sh [--scenario paper|long] [--arw-deg-rth X] [SEED...]
set -euo pipefail
cd "$(dirname "$0")/.."
scenario=paper
arw=()
out_suffix=""
while [[ "${1:-}" == --* ]]; do
  case "$1" in
    --scenario) scenario="$2" ;;
    --arw-deg-rth) arw=(--arw-deg-rth "$2"); out_suffix="-arw$2" ;;
    *) echo "paper-seeds.sh: unknown option $1 (--scenario, --arw-deg-rth)" >&2; exit 2 ;;
  esac
  shift 2
done
seeds=("$@")
[[ ${#seeds[@]} -gt 0 ]] || seeds=(1 2 3 4 5 6 7 8 9 10)
out="out/paper-seeds-$scenario$out_suffix"
mkdir -p "$out"
for seed in "${seeds[@]}"; do
  ./build/release/rig/ldvrig -q paper --scenario "$scenario" "${arw[@]}" --seed "$seed" --out "$out/seed$seed" > "$out-seed$seed.log" 2>&1 \
    || { cat "$out-seed$seed.log"; exit 1; }
done
python3 - "$out" "${seeds[@]}" <<'PY'
import json, sys
out, seeds = sys.argv[1], sys.argv[2:]
rows = [("pure INS, horizontal (Fig. 5)", "ins", "max_horizontal_error_truth_m", 1020),
        ("DR, design values, horizontal (Fig. 7a)", "dr_design", "max_horizontal_error_truth_m", (236,)),
        ("DR, design values, altitude (Fig. 7b)", "dr_design", "max_altitude_error_truth_m", (559,)),
        ("DR, calibrated, horizontal (Fig. 10a)", "dr_calibrated", "max_horizontal_error_truth_m", 5.5),
        ("DR, calibrated, altitude (Fig. 10b)", "dr_calibrated", "max_altitude_error_truth_m", 0.36),
        ("DR, calibrated + IMU biases, horizontal", "dr_calibrated_imu_biases", "max_horizontal_error_truth_m", None),
        ("DR, calibrated + IMU biases, altitude", "dr_calibrated_imu_biases", "max_altitude_error_truth_m", None),
        ("DR, true parameters, horizontal", "dr_true", "max_horizontal_error_truth_m", None),
        ("DR, true parameters, altitude", "dr_true", "max_altitude_error_truth_m", None),
        ("odometer DR, calibrated, horizontal", "dr_odometer_calibrated", "max_horizontal_error_truth_m", None),
        ("odometer DR, calibrated, altitude", "dr_odometer_calibrated", "max_altitude_error_truth_m", None),
        ("odometer DR, calibrated + IMU biases, horizontal", "dr_odometer_calibrated_imu_biases", "max_horizontal_error_truth_m", None),
        ("odometer DR, calibrated + IMU biases, altitude", "dr_odometer_calibrated_imu_biases", "max_altitude_error_truth_m", None),
        ("odometer DR, true parameters, horizontal", "dr_odometer_true", "max_horizontal_error_truth_m", None),
        ("odometer DR, true parameters, altitude", "dr_odometer_true", "max_altitude_error_truth_m", None)]
fmt = lambda v: f"{v:.0f}" if v >= 100 else f"{v:.2f}"
print("| figure [m] | " + " | ".join(f"seed {s}" for s in seeds) + " | range | paper |")
print("| --- |" + " ---: |" * (len(seeds) + 2))
for name, f, key, paper in rows:
    vals = [json.load(open(f"{out}/seed{s}/{f}.json"))[key] for s in seeds]
    lo, hi = min(vals), max(vals)
    if paper is None:
        col = "-"
    elif isinstance(paper, tuple):
        col = f"{fmt(paper[0])} (our mean {100 * (sum(vals) / len(vals) / paper[0] - 1):+.1f} %)"
    else:
        col = f"{fmt(paper)} ({'inside' if lo <= paper <= hi else 'outside'})"
    print(f"| {name} | " + " | ".join(fmt(v) for v in vals) + f" | {fmt(lo)} to {fmt(hi)} | {col} |")
# Each sensor's calibration: error / sigma per parameter and seed, and the RMS over the seeds
# (an honest sigma: in [0.7, 1.4]). The LDV's truth is the paper's result; the odometer's, the drive's end.
print()
print("| error / sigma | " + " | ".join(f"seed {s}" for s in seeds) + " | RMS |")
print("| --- |" + " ---: |" * (len(seeds) + 1))
def ratios(calib, truth, keys):
    return [(calib[k] - truth[k]) / calib["sigma_" + k] for k in keys]
table = {}
for s in seeds:
    ldv = json.load(open(f"{out}/seed{s}/calib.json"))
    ldv_truth = json.load(open(f"{out}/seed{s}/drive/drive.json"))["truth"]["ldv"]
    odo = json.load(open(f"{out}/seed{s}/calib_odometer.json"))["odometer"]
    odo_truth = json.load(open(f"{out}/seed{s}/calib_odometer_true.json"))["odometer"]
    for k, z in zip(("LDV phi_mz", "LDV dtheta1", "LDV dtheta2"), ratios(ldv, ldv_truth, ("phi_mz_deg", "dtheta1_deg", "dtheta2_deg"))):
        table.setdefault(k, []).append(z)
    for k, z in zip(("odometer scale", "odometer pitch", "odometer heading"),
                    ratios(odo, odo_truth, ("scale", "pitch_misalignment_deg", "heading_misalignment_deg"))):
        table.setdefault(k, []).append(z)
for k, zs in table.items():
    rms = (sum(z * z for z in zs) / len(zs)) ** 0.5
    print(f"| {k} | " + " | ".join(f"{z:+.2f}" for z in zs) + f" | {rms:.2f} |")
PY
