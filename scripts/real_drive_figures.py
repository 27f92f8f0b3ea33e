#!/usr/bin/env python3
"""The Kingston drive's tables and plot from what scripts/real-drive.sh wrote into OUT.

  real_drive_figures.py OUT GPS_FREE_FROM_T

Prints the tables of docs/navigation.md ("A real drive"), writes OUT/summary.json (the figures a
test bounds) and OUT/kingston.png (the track and the errors against SPAN). Needs Debian's
python3-numpy and python3-matplotlib.
"""
import csv, json, math, os, sys
import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

out, gps_free_from = sys.argv[1], float(sys.argv[2])
load = lambda name: json.load(open(os.path.join(out, name)))


def errors(name):
    """t and the horizontal error against the truth (SPAN) from a command's _errors.csv."""
    t, e, east, north = [], [], [], []
    with open(os.path.join(out, name)) as f:
        for row in csv.DictReader(f):
            if row.get("horizontal_truth_m", ""):
                t.append(float(row["t"]))
                e.append(float(row["horizontal_truth_m"]))
                east.append(float(row["east_truth_m"]))
                north.append(float(row["north_truth_m"]))
    return np.array(t), np.array(e), np.array(east), np.array(north)


def span_figures(t, e, since):
    keep = t >= since
    t, e = t[keep], e[keep]
    return {"from_t": float(t[0]), "to_t": float(t[-1]), "final_m": float(e[-1]), "max_m": float(e.max()),
            "rms_m": float(math.sqrt(np.mean(e * e)))}


summary = {}
ins, nav, odo = load("ins.json"), load("nav.json"), load("odo.json")
dr, drb, free = load("dr.json"), load("dr_imu_biases.json"), load("gps_free.json")
summary["distance_km"] = nav["distance_m"] / 1000.0
summary["pure_ins_max_m"] = ins["max_horizontal_error_truth_m"]
summary["gps_ins_odometer_max_m"] = nav["max_horizontal_error_truth_m"]
o = odo["odometer"]
summary["odometer"] = {k: o[k] for k in o}
summary["odometer_warnings"] = odo["warnings"]
summary["dr_max_m"] = dr["max_horizontal_error_truth_m"]
summary["dr_imu_biases_max_m"] = drb["max_horizontal_error_truth_m"]

print(f"Kingston drive: {summary['distance_km']:.1f} km against SPAN\n")
print("| run | horizontal error against SPAN |")
print("| --- | --- |")
print(f"| pure INS (after the alignment) | max {ins['max_horizontal_error_truth_m']:.0f} m |")
print(f"| GPS/INS/odometer (navigate, odometer estimated online) | max {nav['max_horizontal_error_truth_m']:.2f} m |")
print(f"| dead reckoning, gyros and calibrated odometer | max {dr['max_horizontal_error_truth_m']:.0f} m "
      f"({100 * dr['max_horizontal_error_truth_m'] / dr['distance_m']:.2f} % of {dr['distance_m'] / 1000:.1f} km) |")
print(f"| the same, the calibration's IMU biases taken out | max {drb['max_horizontal_error_truth_m']:.0f} m "
      f"({100 * drb['max_horizontal_error_truth_m'] / drb['distance_m']:.2f} %) |")
print()
print("| odometer calibration (from the whole drive's GPS) | estimate | sigma |")
print("| --- | ---: | ---: |")
print(f"| scale | {o['scale']:+.4f} | {o['sigma_scale']:.4f} |")
print(f"| pitch misalignment [deg] | {o['pitch_misalignment_deg']:+.3f} | {o['sigma_pitch_misalignment_deg']:.3f} |")
print(f"| heading misalignment [deg] | {o['heading_misalignment_deg']:+.3f} | {o['sigma_heading_misalignment_deg']:.3f} |")

for length in (60, 120):
    rows = load(f"outages_{length}.json")["outages"]
    summary[f"outages_{length}"] = rows
    print(f"\n| {length} s outage at | driven [m] | error at its start [m] | at its end [m] | % of the distance | worst [m] | % |")
    print("| ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for r in rows:
        print(f"| {r['start_s']:.0f} | {r['distance_m']:.0f} | {r['start_horizontal_error_m']:.2f} | {r['end_horizontal_error_m']:.2f} | "
              f"{r['end_error_pct_distance']:.2f} | {r['max_horizontal_error_m']:.2f} | {r['error_pct_distance']:.2f} |")
    print(f"| the ten | {sum(r['distance_m'] for r in rows):.0f} | mean {np.mean([r['start_horizontal_error_m'] for r in rows]):.2f} | "
          f"mean {np.mean([r['end_horizontal_error_m'] for r in rows]):.2f} | worst {max(r['end_error_pct_distance'] for r in rows):.2f} | "
          f"mean {np.mean([r['max_horizontal_error_m'] for r in rows]):.2f} | worst {max(r['error_pct_distance'] for r in rows):.2f} |")

t_free, e_free, east_free, north_free = errors("gps_free_errors.csv")
t_dr, e_dr, east_dr, north_dr = errors("dr_errors.csv")
mech_t, mech_e = [], []
with open(os.path.join(out, "ins_mech_errors.csv")) as f:
    for row in csv.DictReader(f):
        mech_t.append(float(row["t"]))
        mech_e.append(float(row["horizontal_m"]))
mech_t, mech_e = np.array(mech_t), np.array(mech_e)
ours = span_figures(t_free, e_free, gps_free_from)
ours_dr = span_figures(t_dr, e_dr, gps_free_from)
mech = span_figures(mech_t, mech_e, gps_free_from)
summary["gps_free"] = {"ldvrig_ins_odometer": ours, "ldvrig_dr": ours_dr, "ins_mech_py": mech}
print(f"\n| GPS-free from {gps_free_from:.0f} s to the end | final [m] | worst [m] | RMS [m] |")
print("| --- | ---: | ---: | ---: |")
print(f"| ldvrig: INS and calibrated odometer (navigate, one outage) | {ours['final_m']:.0f} | {ours['max_m']:.0f} | {ours['rms_m']:.0f} |")
print(f"| ldvrig: gyros and calibrated odometer (dr) | {ours_dr['final_m']:.0f} | {ours_dr['max_m']:.0f} | {ours_dr['rms_m']:.0f} |")
print(f"| INS_mech.py (its INS and the OBD-II speed, started on SPAN's state) | {mech['final_m']:.0f} | {mech['max_m']:.0f} | {mech['rms_m']:.0f} |")

# The plot: SPAN's track and ours without GPS; the errors against SPAN over time.
ref = []
with open(os.path.join(out, "drive", "truth.csv")) as f:
    for row in csv.DictReader(f):
        ref.append((float(row["t"]), float(row["lat_deg"]), float(row["lon_deg"])))
ref = np.array(ref)
lat0, lon0 = ref[0, 1], ref[0, 2]
R = 6378137.0
to_en = lambda lat, lon: ((np.radians(lon - lon0)) * R * math.cos(math.radians(lat0)), np.radians(lat - lat0) * R)
ref_e, ref_n = to_en(ref[:, 1], ref[:, 2])
at = np.interp(t_free, ref[:, 0], ref_e), np.interp(t_free, ref[:, 0], ref_n)
fig, (a1, a2) = plt.subplots(1, 2, figsize=(13, 5.5))
a1.plot(ref_e / 1000, ref_n / 1000, "k-", lw=1, label="SPAN reference")
keep = t_free >= gps_free_from
a1.plot((at[0] + east_free)[keep] / 1000, (at[1] + north_free)[keep] / 1000, "C0-", lw=1, label="ldvrig INS + calibrated odometer, no GPS")
keep_dr_track = t_dr >= gps_free_from
at_dr = np.interp(t_dr, ref[:, 0], ref_e), np.interp(t_dr, ref[:, 0], ref_n)
a1.plot((at_dr[0] + east_dr)[keep_dr_track] / 1000, (at_dr[1] + north_dr)[keep_dr_track] / 1000, "C2-", lw=1,
        label="ldvrig gyros + calibrated odometer (dr), no GPS")
a1.set_xlabel("east [km]"); a1.set_ylabel("north [km]"); a1.set_aspect("equal"); a1.legend(loc="best", fontsize=8)
a1.set_title("Kingston 2008: the track")
a2.semilogy(t_free[keep] - gps_free_from, np.maximum(e_free[keep], 1e-2), "C0-", lw=1, label="ldvrig INS + odometer (navigate)")
keep_dr = t_dr >= gps_free_from
a2.semilogy(t_dr[keep_dr] - gps_free_from, np.maximum(e_dr[keep_dr], 1e-2), "C2-", lw=1, label="ldvrig gyros + odometer (dr)")
keep_m = mech_t >= gps_free_from
a2.semilogy(mech_t[keep_m] - gps_free_from, np.maximum(mech_e[keep_m], 1e-2), "C3-", lw=1, label="INS_mech.py")
a2.set_xlabel(f"s since {gps_free_from:.0f} s of week (no GPS)"); a2.set_ylabel("horizontal error against SPAN [m]")
a2.legend(loc="best", fontsize=8); a2.grid(True, which="both", alpha=0.3); a2.set_title("GPS-free from 600 s")
fig.tight_layout()
fig.savefig(os.path.join(out, "kingston.png.partial.png"), dpi=90)
os.replace(os.path.join(out, "kingston.png.partial.png"), os.path.join(out, "kingston.png"))
with open(os.path.join(out, "summary.json.partial"), "w") as f:
    json.dump(summary, f, indent=2)
os.replace(os.path.join(out, "summary.json.partial"), os.path.join(out, "summary.json"))
print(f"\nwrote {out}/summary.json and {out}/kingston.png")
