#!/usr/bin/env python3
"""Defects of real logs, injected one at a time into a simulated paper drive (issue 32), before
and after: for each seed, simulate the drive, calibrate on it and dead-reckon it with that
calibration (the reference), then for each case make the defective drive, calibrate on it and
dead-reckon it with the reference calibration. One row per case with, over the seeds: whether
calibrate says calibrated, its DGPS restarts, the largest error of phi_mz, dtheta1, dtheta2 against
the truth in its own sigmas, how far its parameters moved from the reference's in the reference's
sigmas, and DR's maximum horizontal and altitude error against the truth.

--ldvrig takes another build: with --before, one from before issue 32 (its figures "before"; the
drives are still simulated by this tree's build, and drive.json loses the keys it did not know).
Needs a release build (scripts/main.sh makes one). About 15 s a seed.
Usage: scripts/real_drive_cases.py [--seeds 1-5] [--cases "NAME;..."] [--ldvrig BIN [--before]] [--out DIR]"""
import argparse
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
IN_A_TURN = 1040.0  # s: the paper drive turns here


def seed_range(text):
    lo, _, hi = text.partition("-")
    return list(range(int(lo), int(hi or lo) + 1))


class Runner:
    """The ldvrig under test; drives are simulated by this tree's."""
    def __init__(self, ldvrig, simulator):
        self.ldvrig, self.simulator = ldvrig, simulator

    def __call__(self, *args, check=True):
        return self._run(self.ldvrig, args, check)

    def simulate(self, *args):
        return self._run(self.simulator, args, True)

    @staticmethod
    def _run(binary, args, check):
        r = subprocess.run([str(binary), "-q", *map(str, args)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if check and r.returncode != 0:
            sys.exit(f"{' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}")
        return r


def linked_copy(base, to, except_files=()):
    """The drive at base in folder to, its files linked (no copy) but for those named."""
    to.mkdir(parents=True, exist_ok=True)
    for f in base.iterdir():
        if f.name not in except_files and not (to / f.name).exists():
            os.symlink(f.resolve(), to / f.name)


def without_imu_rows(seconds):
    """The IMU rows of [IN_A_TURN, IN_A_TURN + seconds) lost."""
    def make(base, to, run, seed):
        linked_copy(base, to, {"imu.csv"})
        with open(base / "imu.csv") as src, open(to / "imu.csv", "w") as dst:
            dst.write(src.readline())
            for line in src:
                t = float(line[: line.index(",")])
                if not (IN_A_TURN - 1e-6 <= t < IN_A_TURN + seconds - 1e-6):
                    dst.write(line)
    return make


def simulated(*options):
    """The same seed simulated with other options (the reference's drive is not used)."""
    def make(base, to, run, seed):
        run.simulate("sim-drive", "--scenario", "paper", "--seed", seed, *options, "--out", to)
    return make


def static_late(seconds):
    """drive.json says the vehicle stood this much longer than it did."""
    def make(base, to, run, seed):
        linked_copy(base, to, {"drive.json"})
        j = json.load(open(base / "drive.json"))
        j["static_s"] += seconds
        json.dump(j, open(to / "drive.json", "w"), indent=2)
    return make


# name: (how the drive is made, what calibrate is told of it in the "after" runs)
CASES = {
    "one lost IMU row in a turn": (without_imu_rows(0.01), []),
    "0.2 s of IMU rows lost": (without_imu_rows(0.2), []),
    "1 s of IMU rows lost": (without_imu_rows(1.0), []),
    "GNSS antenna 1 m forward, 1.2 m up": (simulated("--gnss-antenna-m", "0,1.0,1.2"), []),
    "IMU 1.5 m ahead of the rear axle": (simulated("--no-slip-point-m", "0,-1.5,-0.3"), []),
    "static_s 2 s late": (static_late(2.0), []),
    "static_s 20 s late": (static_late(20.0), []),
    "10 Hz IMU and LDV, fixes 40 ms off": (simulated("--imu-hz", "10", "--ldv-rate-hz", "10", "--gnss-time-offset-s", "0.04"), []),
    "fixes tagged 80 ms late": (simulated("--gnss-latency-s", "0.08"), ["--gnss-latency-s", "0.08"]),
    "DGPS noise Gauss-Markov, tau 120 s": (simulated("--gnss-correlation-s", "120"), ["--gnss-correlation-s", "120"]),
    "across the 180th meridian": (simulated("--lon-deg", "-179.98"), []),
}

# What the ldvrig before issue 32 did not know in drive.json: taken out for --before runs.
NEW_KEYS = [("gnss",), ("vehicle",), ("truth", "gnss", "time_offset_s"), ("truth", "gnss", "latency_s"),
            ("truth", "gnss", "correlation_s")]


def strip_new_keys(drive):
    path = drive / "drive.json"
    j = json.load(open(path))
    for key in NEW_KEYS:
        at = j
        for k in key[:-1]:
            at = at.get(k, {})
        at.pop(key[-1], None)
    if path.is_symlink():
        path.unlink()
    json.dump(j, open(path, "w"), indent=2)


def truth_of(drive):
    t = json.load(open(drive / "drive.json"))["truth"]["ldv"]
    return [t["phi_mz_deg"], t["dtheta1_deg"], t["dtheta2_deg"]]


KEYS = ["phi_mz_deg", "dtheta1_deg", "dtheta2_deg"]


def outcome(run, drive, out, reference_calib, told=()):
    calib = out / "calib.json"
    r = run("calibrate", drive, "--out", calib, *told, check=False)
    row = {}
    if r.returncode == 0:
        c = json.load(open(calib))
        truth = truth_of(drive)
        row["calibrated"] = c["calibrated"]
        row["restarts"] = c["restarts"]
        row["rejected"] = c["rejected_fixes"]
        row["err_sigma"] = max(abs(c[k] - t) / c["sigma_" + k] for k, t in zip(KEYS, truth))
        if reference_calib:
            ref = json.load(open(reference_calib))
            row["moved_sigma"] = max(abs(c[k] - ref[k]) / ref["sigma_" + k] for k in KEYS)
    else:
        message = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else f"exit {r.returncode}"
        row["error"] = message.replace(f"{drive}/", "")  # the same error on every seed reads once
    dr = run("dr", drive, "--calib", reference_calib or calib, "--out", out / "dr.json", check=False)
    if dr.returncode == 0:
        d = json.load(open(out / "dr.json"))
        row["dr_h"] = d["max_horizontal_error_truth_m"]
        row["dr_up"] = d["max_altitude_error_truth_m"]
    return row


def span(values, fmt):
    values = [v for v in values if v is not None]
    if not values:
        return "-"
    lo, hi = min(values), max(values)
    return fmt(lo) if lo == hi else f"{fmt(lo)} .. {fmt(hi)}"


def coverage(run, seeds, out):
    """The sigmas under Gauss-Markov DGPS noise: for each time constant, the RMS and the largest of
    error / sigma over the seeds' three angles, with the filter told the time constant and not."""
    print("| DGPS noise tau [s] | told: RMS error / sigma | told: max | told: calibrated | untold: RMS | untold: max | untold: calibrated |")
    print("| ---: | ---: | ---: | --- | ---: | ---: | --- |")
    for tau in (0, 30, 120, 300):
        cells = []
        for told in (True, False):
            z, calibrated = [], 0
            for seed in seeds:
                drive = out / f"tau{tau}" / f"seed{seed}"
                if not (drive / "drive.json").exists():
                    run.simulate("sim-drive", "--scenario", "paper", "--seed", seed, "--gnss-correlation-s", tau, "--out", drive)
                calib = drive.parent / f"seed{seed}-{'told' if told else 'untold'}.json"
                run("calibrate", drive, "--out", calib, *(["--gnss-correlation-s", tau] if told else []), check=False)
                c, truth = json.load(open(calib)), truth_of(drive)
                z += [(c[k] - t) / c["sigma_" + k] for k, t in zip(KEYS, truth)]
                calibrated += c["calibrated"]
            rms = (sum(v * v for v in z) / len(z)) ** 0.5
            cells += [f"{rms:.2f}", f"{max(abs(v) for v in z):.1f}", f"{calibrated} of {len(seeds)}"]
            if tau == 0:
                cells += cells  # told and untold are one filter
                break
        print(f"| {tau} | " + " | ".join(cells) + " |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=seed_range, default=seed_range("1-5"))
    ap.add_argument("--cases", default=";".join(CASES), help="separated by semicolons, of: " + "; ".join(CASES))
    ap.add_argument("--ldvrig", type=Path, default=ROOT / "build" / "release" / "rig" / "ldvrig")
    ap.add_argument("--before", action="store_true",
                    help="--ldvrig is one from before issue 32: drive.json loses the keys it did not know, calibrate is told nothing new")
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "real-drive-cases")
    ap.add_argument("--coverage", action="store_true", help="instead: the sigmas under Gauss-Markov DGPS noise, tau 0 to 300 s")
    a = ap.parse_args()
    if not a.ldvrig.exists():
        sys.exit(f"{a.ldvrig} is missing: build first (scripts/main.sh)")
    cases = [c.strip() for c in a.cases.split(";") if c.strip()]
    for c in cases:
        if c not in CASES:
            sys.exit(f"unknown case '{c}' (known: {'; '.join(CASES)})")
    run = Runner(a.ldvrig, ROOT / "build" / "release" / "rig" / "ldvrig")
    if a.coverage:
        coverage(run, a.seeds, a.out / "coverage")
        return
    rows = {c: [] for c in ["reference"] + cases}
    for seed in a.seeds:
        folder = a.out / f"seed{seed}"
        base = folder / "reference" / "drive"
        if not (base / "drive.json").exists():
            run.simulate("sim-drive", "--scenario", "paper", "--seed", seed, "--out", base)
        if a.before:
            strip_new_keys(base)
        rows["reference"].append(outcome(run, base, folder / "reference", None))
        reference_calib = folder / "reference" / "calib.json"
        for i, c in enumerate(cases):
            case_dir = folder / f"case{i}"
            shutil.rmtree(case_dir, ignore_errors=True)
            make, told = CASES[c]
            make(base, case_dir / "drive", run, seed)
            if a.before:
                strip_new_keys(case_dir / "drive")
                told = []
            rows[c].append(outcome(run, case_dir / "drive", case_dir, reference_calib, told))
            shutil.rmtree(case_dir / "drive")  # 100 MB of IMU a case
    print(f"seeds {a.seeds[0]}-{a.seeds[-1]}, {a.ldvrig}")
    print("| case | calibrated | restarts | rejected fixes | max error / sigma | moved / reference sigma | DR horizontal [m] | DR altitude [m] |")
    print("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    for c, outs in rows.items():
        errors = [o["error"] for o in outs if "error" in o]
        cal = [o.get("calibrated") for o in outs if "calibrated" in o]
        cal_text = f"{sum(cal)} of {len(outs)}" + (f" ({len(errors)} refused)" if errors else "")
        print(f"| {c} | {cal_text} | {span([o.get('restarts') for o in outs], str)} | "
              f"{span([o.get('rejected') for o in outs], str)} | {span([o.get('err_sigma') for o in outs], lambda v: f'{v:.1f}')} | "
              f"{span([o.get('moved_sigma') for o in outs], lambda v: f'{v:.2f}')} | "
              f"{span([o.get('dr_h') for o in outs], lambda v: f'{v:.2f}')} | {span([o.get('dr_up') for o in outs], lambda v: f'{v:.2f}')} |")
        for e in sorted(set(errors)):
            print(f"|  | refused: {e} | | | | | | |")


if __name__ == "__main__":
    main()
