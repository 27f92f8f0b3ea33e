#!/usr/bin/env python3
"""The Kingston drive's figures (scripts/real-drive.sh, docs/navigation.md "A real drive") within
coarse bounds, so that a change that spoils the navigation on a real car's data fails in CI.
Measured 2026-12-24 (the bounds leave about three times that): dead reckoning with the calibrated
odometer 93 m over 22 km; GPS/INS/odometer 50 m at worst; the worst of twenty outages 26 m; GPS-free
from 600 s, our dead reckoning's worst 93 m and our INS/odometer's RMS 198 m, against INS_mech.py's
6730 m and 3707 m.

  kingston_figures_test.py LDVRIG_BINARY OUT_DIR
"""
import json, os, subprocess, sys

binary, out = sys.argv[1], sys.argv[2]
root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
subprocess.run([os.path.join(root, "scripts", "real-drive.sh"), out], check=True, env=dict(os.environ, LDVRIG=binary),
               stdout=subprocess.DEVNULL)
s = json.load(open(os.path.join(out, "summary.json")))
failures = []


def check(what, value, ok):
    print(f"{what}: {value}")
    if not ok:
        failures.append(f"{what}: {value}")


check("distance driven [km]", s["distance_km"], 20.0 < s["distance_km"] < 25.0)
check("pure INS, worst [m] (drifts: the aids must matter)", s["pure_ins_max_m"], s["pure_ins_max_m"] > 1000.0)
check("GPS/INS/odometer, worst [m]", s["gps_ins_odometer_max_m"], s["gps_ins_odometer_max_m"] < 150.0)
check("odometer scale", s["odometer"]["scale"], abs(s["odometer"]["scale"]) < 0.03 and s["odometer"]["sigma_scale"] < 0.005)
check("odometer heading misalignment [deg]", s["odometer"]["heading_misalignment_deg"], abs(s["odometer"]["heading_misalignment_deg"]) < 3.0)
check("DR with the calibrated odometer, worst [m]", s["dr_max_m"], s["dr_max_m"] < 300.0)
for length in (60, 120):
    worst = max(o["max_horizontal_error_m"] for o in s[f"outages_{length}"])
    check(f"{length} s outages, worst [m]", worst, len(s[f"outages_{length}"]) == 10 and worst < 80.0)
free = s["gps_free"]
check("GPS-free: our DR's worst against INS_mech.py's [m]", (free["ldvrig_dr"]["max_m"], free["ins_mech_py"]["max_m"]),
      free["ldvrig_dr"]["max_m"] < 0.1 * free["ins_mech_py"]["max_m"])
check("GPS-free: our INS/odometer's RMS against INS_mech.py's [m]", (free["ldvrig_ins_odometer"]["rms_m"], free["ins_mech_py"]["rms_m"]),
      free["ldvrig_ins_odometer"]["rms_m"] < 0.5 * free["ins_mech_py"]["rms_m"])
if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("all within their bounds")
