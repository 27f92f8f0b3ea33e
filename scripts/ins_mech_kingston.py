#!/usr/bin/env python3
"""Runs github hanymragab/Full_IMU_Mechanization's INS_mech.py (an INS aided by the OBD-II speed
alone, from 600 s on) on the Kingston fixture, adapted only to the files present: its IMU file
(RAWIMU_denoised_LOD3_interpolated2.mat) is not published, so f_w_IMSseconds_dt.mat, whose rows
are given to its loader as columns and whose axes are already x right, y forward, z up (no y
flip); the biases its __main__ takes out are taken out. Prints its horizontal error against SPAN.

  ins_mech_kingston.py [--ins-mech INS_mech.py] [--fixture DIR] [--errors-csv FILE]

(default: third_party/full_imu_mechanization/INS_mech.py and fixtures/drives/kingston-2008);
--errors-csv writes its horizontal error against SPAN, t,horizontal_m, once a second.

Needs Debian's python3-numpy, -scipy, -matplotlib, -pandas (INS_mech.py imports them).
"""
import argparse, importlib.util, os, sys, tempfile
import numpy as np, scipy.io as sio
import matplotlib; matplotlib.use("Agg")
here = os.path.dirname(os.path.abspath(__file__))
ap = argparse.ArgumentParser(description="INS_mech.py on the Kingston fixture, its error against SPAN")
ap.add_argument("--ins-mech", default=os.path.join(here, "../third_party/full_imu_mechanization/INS_mech.py"))
ap.add_argument("--fixture", default=os.path.join(here, "../fixtures/drives/kingston-2008"))
ap.add_argument("--errors-csv")
args = ap.parse_args()
spec = importlib.util.spec_from_file_location("INS_mech", args.ins_mech)
m = importlib.util.module_from_spec(spec)
spec.loader.exec_module(m)
F = args.fixture + "/"
ref = m.load_REF_dataset(F + "INSPVA.mat", 10)
# The file present holds row vectors where INS_mech.py's loader reads columns: the same data as columns.
fw = sio.loadmat(F + "f_w_IMSseconds_dt.mat")
col = lambda a: np.asarray(a).reshape(-1, 1)
columns = os.path.join(tempfile.mkdtemp(), "f_w_columns.mat")
sio.savemat(columns, {"IMU_second": col(fw["IMU_second"]),
    "f": {k: col(fw["f"][k][0, 0]) for k in "xyz"}, "w": {k: col(fw["w"][k][0, 0]) for k in "xyz"}})
imu = m.load_IMU_dataset(columns, 1, 10)
odo = m.load_ODO_dataset(F + "CarChip_Speed_interpolated.mat")
ref, imu, odo = m.syncronize_INS_ODO(ref, imu, odo)
# The biases its __main__ takes out, as it takes them out.
for k, b in (("fx", -70.88e-4), ("fy", 40.80e-4), ("fz", 61.00e-4), ("wx", -40.84e-007), ("wy", 12.3e-007), ("wz", 2.06e-006)):
    imu[k] = imu[k] - b
start = 600 * 10
M = m.Mechanization(ref['lat'][start], ref['lon'][start], ref['alt'][start], ref['roll'][start], ref['pitch'][start], ref['azimuth'][start], 0.1)
M.Init_Velocity(ref['Ve'][start], ref['Vn'][start], ref['Vu'][start])
j = 0
lat, lon, t = [], [], []
for i in range(start + 1, len(imu['fx'])):
    M.delta_time = imu['time'][i] - imu['time'][i - 1]
    o = None
    while j < len(odo['time']) and odo['time'][j] <= imu['time'][i]:
        o = odo['speed'][j]; j += 1
    M.compile_standalone(imu['wx'][i], imu['wy'][i], imu['wz'][i], imu['fx'][i], imu['fy'][i], imu['fz'][i], odometer_speed=o)
    lat.append(M.latitude); lon.append(M.longitude); t.append(imu['time'][i])
lat, lon, t = np.array(lat), np.array(lon), np.array(t)
rlat = np.interp(t, ref['time'], ref['lat']); rlon = np.interp(t, ref['time'], ref['lon'])
R = 6378137.0
dn = np.radians(lat - rlat) * R; de = np.radians(lon - rlon) * R * np.cos(np.radians(rlat))
err = np.hypot(dn, de)
d = np.sum(np.hypot(np.diff(np.radians(rlat)) * R, np.diff(np.radians(rlon)) * R * np.cos(np.radians(rlat[1:]))))
print("INS_mech from %.0f to %.0f s: final %.1f m, max %.1f m, RMS %.1f m over %.1f km" % (t[0], t[-1], err[-1], err.max(), np.sqrt(np.mean(err**2)), d / 1000))
if args.errors_csv:
    with open(args.errors_csv + ".partial", "w") as f:
        f.write("t,horizontal_m\n")
        for k in range(0, len(t), 10):
            f.write("%.3f,%.3f\n" % (t[k], err[k]))
    os.replace(args.errors_csv + ".partial", args.errors_csv)
