#!/usr/bin/env python3
"""Navigation through DGPS outages on the paper scenario: for each seed, simulate the drive,
calibrate the LDV on it, then `ldvrig navigate --calib` with outages of 5, 10 and 20 min at three
points of the drive (a straight stretch, the turns, after the U-turn); tabulate each outage's
maximum horizontal error in % of the distance driven in it, and in metres.

Needs a release build (scripts/main.sh makes one). About 10 s a seed.
Usage: scripts/outage_figures.py [--seeds 1-10] [--out DIR]"""
import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
LDVRIG = ROOT / "build" / "release" / "rig" / "ldvrig"
POINTS = {"straight": 1430, "turns": 2780, "after the U-turn": 4300}  # s into the drive
DURATIONS = [300, 600, 1200]


def run(*args):
    subprocess.run([str(LDVRIG), "-q", *map(str, args)], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def seed_range(text):
    lo, _, hi = text.partition("-")
    return list(range(int(lo), int(hi or lo) + 1))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=seed_range, default=seed_range("1-10"))
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "outage-figures")
    a = ap.parse_args()
    if not LDVRIG.exists():
        sys.exit(f"{LDVRIG} is missing: build first (scripts/main.sh)")
    scores = {}  # (point, duration) -> [(pct, metres, altitude)]
    for seed in a.seeds:
        folder = a.out / f"seed{seed}"
        run("sim-drive", "--scenario", "paper", "--seed", seed, "--out", folder / "drive")
        run("calibrate", folder / "drive", "--out", folder / "calib.json")
        for d in DURATIONS:
            nav = folder / f"nav-{d}s.json"
            outages = [x for start in POINTS.values() for x in ("--outage", f"{start}:{d}")]
            run("navigate", folder / "drive", "--calib", folder / "calib.json", *outages, "--out", nav)
            for o in json.loads(nav.read_text())["outages"]:
                point = next(p for p, s in POINTS.items() if abs(o["start_s"] - s) < 1e-6)
                scores.setdefault((point, d), []).append((o["error_pct_distance"], o["max_horizontal_error_m"],
                                                          o["max_altitude_error_m"], o["distance_m"]))
    print(f"Seeds {a.seeds[0]} to {a.seeds[-1]}; the aim: under 0.005 % of the distance driven in the outage.\n")
    print("| outage | where | distance driven [km] | horizontal error, % of distance: mean / max | horizontal [m]: mean / max | altitude [m]: max |")
    print("| --- | --- | ---: | ---: | ---: | ---: |")
    for d in DURATIONS:
        for point in POINTS:
            s = scores[(point, d)]
            pct, m, alt, dist = zip(*s)
            print(f"| {d // 60} min | {point} | {sum(dist) / len(dist) / 1000:.1f} | {sum(pct) / len(pct):.4f} / {max(pct):.4f} | "
                  f"{sum(m) / len(m):.2f} / {max(m):.2f} | {max(alt):.2f} |")
    worst = max(p for s in scores.values() for p, *_ in s)
    print(f"\nWorst of all {sum(len(s) for s in scores.values())} outages: {worst:.4f} % of the distance.")


if __name__ == "__main__":
    main()
