#!/usr/bin/env python3
"""The bench fit against injected truth: the FAT on the simulated bench (stage and belt over
Modbus TCP, the emulated LDV over USB) for 30 emulated DUTs of varied parameters, then, for
dtheta1 and dtheta2, the RMS of error / sigma (1 for honest sigmas) and the efficiency: the
Cramer-Rao bound of the poses as measured, squared, over the mean squared error (1 for a fit that
extracts all there is).

Needs a release build (scripts/main.sh makes one). About 60 s of bench time a DUT, four at a time.
Usage: scripts/bench_fit_validation.py [--duts 30] [--jobs 4] [--out DIR]"""
import argparse
import concurrent.futures
import json
import math
import random
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
LDVRIG = ROOT / "build" / "release" / "rig" / "ldvrig"


def dut(i):
    r = random.Random(1000 + i)  # the same DUTs on every run
    return {"serial": f"LDV-VAL-{i:04d}", "dtheta1_deg": r.uniform(-1.0, 1.0), "dtheta2_deg": r.uniform(-1.0, 1.0),
            "scale": r.uniform(-0.003, 0.003), "latency_ms": r.uniform(0.5, 5.0), "fixture_yaw_deg": r.uniform(-0.5, 0.5)}


def run_fat(out, i, d):
    folder = out / d["serial"]
    # Another unit, another bench day: the DUT's probe noise and the stage's and belt's own.
    sim_config = out / (d["serial"] + "-bench.toml")
    sim_config.write_text(f"[stage]\nseed = {i}\n\n[belt]\nseed = {1000 + i}\n")
    args = [str(LDVRIG), "-q", "fat", "--sim", "--out", str(folder), "--db", str(folder) + ".db",
            "--sim-config", str(sim_config), "--sim-dut-noise-seed", str(2000 + i),
            "--sim-dut-serial", d["serial"], "--sim-dut-dtheta1-deg", str(d["dtheta1_deg"]),
            "--sim-dut-dtheta2-deg", str(d["dtheta2_deg"]), "--sim-dut-scale", str(d["scale"]),
            "--sim-dut-latency-ms", str(d["latency_ms"]), "--sim-fixture-yaw-deg", str(d["fixture_yaw_deg"])]
    done = subprocess.run(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode not in (0, 1):  # PASS or FAIL: the fit ran either way
        sys.exit(f"{d['serial']}: exit {done.returncode}: {done.stderr}")
    record = json.loads((folder / "record.json").read_text())
    fit = next(p for p in record["phases"] if p["name"] == "bench_fit")["data"]
    return d, fit


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--duts", type=int, default=30)
    ap.add_argument("--jobs", type=int, default=4)
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "bench-fit-validation")
    a = ap.parse_args()
    if not LDVRIG.exists():
        sys.exit(f"{LDVRIG} is missing: build first (scripts/main.sh)")
    a.out.mkdir(parents=True, exist_ok=True)
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        results = list(pool.map(lambda i: run_fat(a.out, i, dut(i)), range(1, a.duts + 1)))
    print("| DUT | dtheta1 true / err (sigma, bound) deg | dtheta2 true / err (sigma, bound) deg | scale err (sigma) | chi2 / dof |")
    print("| --- | --- | --- | --- | --- |")
    sums = {p: {"z2": 0.0, "e2": 0.0, "b2": 0.0} for p in ("dtheta1", "dtheta2")}
    for d, f in results:
        cells = []
        for p in ("dtheta1", "dtheta2"):
            err, sig, bound = f[p + "_deg"] - d[p + "_deg"], f[p + "_sigma_deg"], f["crb_" + p + "_deg"]
            sums[p]["z2"] += (err / sig) ** 2
            sums[p]["e2"] += err ** 2
            sums[p]["b2"] += bound ** 2
            cells.append(f"{d[p + '_deg']:+.3f} / {err:+.6f} ({sig:.6f}, {bound:.6f})")
        print(f"| {d['serial']} | {cells[0]} | {cells[1]} | {f['scale'] - d['scale']:+.2e} ({f['scale_sigma']:.1e}) | "
              f"{f['chi2']:.1f} / {f['dof']} |")
    n = len(results)
    print()
    for p, s in sums.items():
        print(f"{p}: RMS of error / sigma {math.sqrt(s['z2'] / n):.2f}; RMS error {math.sqrt(s['e2'] / n):.6f} deg against "
              f"the bound's RMS {math.sqrt(s['b2'] / n):.6f} deg: efficiency {s['b2'] / s['e2']:.2f}")


if __name__ == "__main__":
    main()
