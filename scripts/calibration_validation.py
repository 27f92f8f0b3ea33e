#!/usr/bin/env python3
"""The validation figures of the calibration issue: simulate drives with known LDV errors,
calibrate, dead-reckon with the result and with the truth, and tabulate against the truth.

Needs a release build (scripts/main.sh makes one). Usage:
    scripts/calibration_validation.py [--out DIR] [--only SECTION ...]
Sections: paper (seeds 1-20), other (other parameters, latitude, speeds), options (optional
states against drives that have and lack those errors), robust (outages, outliers, dropouts, no
maneuvers)."""
import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
LDVRIG = ROOT / "build" / "release" / "rig" / "ldvrig"


def run(*args):
    # Warnings are read from calib.json; the program's own stderr would interleave with the tables.
    subprocess.run([str(LDVRIG), "-q", *map(str, args)], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def case(out, name, sim_args, cal_args=()):
    drive = out / name / "drive"
    run("sim-drive", "--out", drive, *sim_args)
    calib = out / name / "calib.json"
    run("calibrate", drive, "--out", calib, *cal_args)
    run("dr", drive, "--calib", calib, "--out", out / name / "dr_calibrated.json")
    truth = json.loads((drive / "drive.json").read_text())["truth"]["ldv"]
    # A calib.json of the truth: the keys a calib.json has (the truth also tells the noise, the dropouts).
    calib_keys = ("phi_mz_deg", "dtheta1_deg", "dtheta2_deg", "scale", "lever_arm_m", "delay_s")
    (out / name / "calib_true.json").write_text(json.dumps({k: truth[k] for k in calib_keys}))
    run("dr", drive, "--calib", out / name / "calib_true.json", "--out", out / name / "dr_true.json")
    c = json.loads(calib.read_text())
    dr = json.loads((out / name / "dr_calibrated.json").read_text())
    drt = json.loads((out / name / "dr_true.json").read_text())
    row = {"case": name, "calibrated": c["calibrated"], "rejected": c["rejected_fixes"], "warnings": c["warnings"]}
    consistent = True
    for p in ("phi_mz", "dtheta1", "dtheta2"):
        err = c[p + "_deg"] - truth[p + "_deg"]
        sig = c["sigma_" + p + "_deg"]
        row[p] = (c[p + "_deg"], err, sig, abs(err) <= 3 * sig)
        consistent &= abs(err) <= 3 * sig
    if "sigma_scale" in c:
        err = c["scale"] - truth["scale"]
        row["scale"] = (c["scale"], err, c["sigma_scale"], abs(err) <= 3 * c["sigma_scale"])
        consistent &= abs(err) <= 3 * c["sigma_scale"]
    row["consistent"] = consistent
    row["dr_h"] = dr["max_horizontal_error_truth_m"]
    row["dr_u"] = dr["max_altitude_error_truth_m"]
    row["dr_true_h"] = drt["max_horizontal_error_truth_m"]
    row["dr_true_u"] = drt["max_altitude_error_truth_m"]
    return row


def print_rows(title, rows):
    print(f"\n## {title}\n")
    print("| case | phi_mz err (sigma) deg | dtheta1 err (sigma) deg | dtheta2 err (sigma) deg | scale err (sigma) "
          "| within 3 sigma | rejected fixes | DR calibrated horiz / alt m | DR true params horiz / alt m |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in rows:
        cells = [f"{r[p][1]:+.5f} ({r[p][2]:.5f})" for p in ("phi_mz", "dtheta1", "dtheta2")]
        scale = f"{r['scale'][1]:+.2e} ({r['scale'][2]:.1e})" if "scale" in r else "-"
        print(f"| {r['case']} | " + " | ".join(cells) + f" | {scale} | {'yes' if r['consistent'] else 'NO'} | "
              f"{r['rejected']} | {r['dr_h']:.2f} / {r['dr_u']:.2f} | {r['dr_true_h']:.2f} / {r['dr_true_u']:.2f} |")
    n = sum(r["consistent"] for r in rows)
    print(f"\n{n} of {len(rows)} within 3 sigma on every parameter.")
    # Whether the sigmas mean what they say: the RMS of error over sigma, 1 for an honest filter.
    ratios = [f"{p} {math.sqrt(sum((r[p][1] / r[p][2]) ** 2 for r in rows) / len(rows)):.2f}" for p in ("phi_mz", "dtheta1", "dtheta2")]
    print("RMS of error / sigma: " + ", ".join(ratios) + ".")
    worse_h = max(r["dr_h"] - r["dr_true_h"] for r in rows)
    worse_u = max(r["dr_u"] - r["dr_true_u"] for r in rows)
    print(f"DR with the calibrated parameters against the true ones: at most {worse_h:+.2f} m horizontal, {worse_u:+.2f} m altitude.")
    for r in rows:
        for w in r["warnings"]:
            print(f"- {r['case']}: WARNING {w}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "calibration-validation")
    ap.add_argument("--only", nargs="*", default=["paper", "other", "options", "robust"])
    a = ap.parse_args()
    if not LDVRIG.exists():
        sys.exit(f"{LDVRIG} is missing: build first (scripts/main.sh)")
    out = a.out
    other = ["--ldv-phi-mz-deg", 0.8, "--ldv-dtheta1-deg", 0.5, "--ldv-dtheta2-deg", -0.9]
    if "paper" in a.only:
        print_rows("Paper scenario, the paper's values as truth, seeds 1 to 20",
                   [case(out, f"paper-s{s}", ["--scenario", "paper", "--seed", s]) for s in range(1, 21)])
    if "other" in a.only:
        rows = [case(out, f"other-params-s{s}", ["--scenario", "paper", "--seed", s, *other]) for s in range(1, 4)]
        # The drive of the issue that asked for sharper dtheta: DR's height felt 0.0005 deg.
        rows.append(case(out, "issue14-params-s23", ["--scenario", "paper", "--seed", 23, "--ldv-phi-mz-deg", 0.53,
                                                     "--ldv-dtheta1-deg", -0.71, "--ldv-dtheta2-deg", 0.37]))
        rows += [case(out, f"lat45-fast-s{s}", ["--scenario", "paper", "--seed", s, "--lat-deg", 45.5, "--lon-deg", 8.9,
                                                "--yaw-deg", -120, "--speed-scale", 1.6, "--ldv-phi-mz-deg", -0.5,
                                                "--ldv-dtheta1-deg", 0.9, "--ldv-dtheta2-deg", 0.4]) for s in range(1, 4)]
        print_rows("Other parameters (phi_mz +0.8, dtheta1 +0.5, dtheta2 -0.9 deg; and +0.53, -0.71, +0.37 deg on seed 23); "
                   "45.5 N at 1.6x the speeds with (-0.5, +0.9, +0.4) deg", rows)
    if "options" in a.only:
        rows = []
        for s in range(1, 4):
            scaled = ["--scenario", "paper", "--seed", s, "--ldv-scale", 0.002]
            rows.append(case(out, f"scale-0.2%-off-s{s}", scaled))
            rows.append(case(out, f"scale-0.2%-on-s{s}", scaled, ["--scale"]))
            rows.append(case(out, f"no-scale-error-on-s{s}", ["--scenario", "paper", "--seed", s], ["--scale"]))
        mounted = ["--scenario", "paper", "--seed", 1, "--ldv-lever-arm-m", "0.4,1.8,-0.7", "--ldv-delay-s", 0.01]
        rows.append(case(out, "lever+delay-off-s1", mounted))
        rows.append(case(out, "lever+delay-on-s1", mounted, ["--lever-arm", "--delay"]))
        print_rows("Optional states: a 0.2 % scale error; a lever arm (0.4, 1.8, -0.7) m with a 10 ms delay", rows)
    if "robust" in a.only:
        rows = [
            case(out, "outages-2x5min-s1", ["--scenario", "paper", "--seed", 1, "--gnss-outage", "2000:300",
                                            "--gnss-outage", "5000:300"]),
            case(out, "outliers-1%-20m-s1", ["--scenario", "paper", "--seed", 1, "--gnss-outlier-fraction", 0.01]),
            case(out, "ldv-dropouts-5%-s1", ["--scenario", "paper", "--seed", 1, "--ldv-dropout-fraction", 0.05]),
            case(out, "straight-no-maneuvers-s1", ["--scenario", "straight", "--seed", 1]),
        ]
        print_rows("Robustness", rows)


if __name__ == "__main__":
    main()
