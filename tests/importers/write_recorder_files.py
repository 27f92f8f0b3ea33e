#!/usr/bin/env python3
"""Writes a drive folder's records as another recorder would: KF-GINS's text files or NovAtel
OEM ASCII logs, written from their formats as docs/drive-format.md ("Importing") and the sources
it names describe them, not from ldvrig's code: an independent writer for the importers' tests.

  write_recorder_files.py FORMAT DRIVE OUT_DIR --week W --first-sow S [--imu-log LOG] [--damage KIND]

FORMAT is kf-gins, novatel or matlab (MAT v5 files through scipy.io.savemat, with the mapping file
that names their variables: the IMU in a struct of forward-right-down fields as increments,
imu.mat, or as rates in deg/s and m/s^2, imu_rates.mat with mapping-rates.toml). The drive's time is moved so that its first IMU sample lies at GPS
week W, S seconds of week (a rollover follows where S is near 604800). LOG is the NovAtel IMU
log, RAWIMUSXA (the default, HG1700_AG58) or RAWIMUSA (which does not name the IMU). KIND damages the IMU
source: truncate (its last line cut in its last number, no newline), checksum (one line's text
changed under its checksum; novatel), clock-jump (the time of one line put back by 1 s).
"""
import argparse
import csv
import math
import os

WEEK_S = 604800.0
FOOT = 0.3048
GYRO_PER_COUNT = 2.0 ** -33          # HG1700_AG58, rad
ACCEL_PER_COUNT = 2.0 ** -27 * FOOT  # HG1700_AG58, m/s
UNDULATION = -17.0                   # m, the geoid below the ellipsoid


def crc_table():
    """NovAtel's CRC-32 of each byte value, as its manuals give the loop: polynomial 0xEDB88320."""
    table = []
    for byte in range(256):
        value = byte
        for _ in range(8):
            value = (value >> 1) ^ 0xEDB88320 if value & 1 else value >> 1
        table.append(value)
    return table


CRC_TABLE = crc_table()


def novatel_crc(text):
    crc = 0
    for byte in text.encode("ascii"):
        crc = ((crc >> 8) & 0x00FFFFFF) ^ CRC_TABLE[(crc ^ byte) & 0xFF]
    return crc


def rows(path):
    with open(path, newline="") as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def week_and_seconds(t, shift, week0):
    total = t + shift
    weeks = math.floor(total / WEEK_S)
    return week0 + weeks, total - weeks * WEEK_S


def dcm_enu(pitch, roll, yaw):
    """ldvrig's C_b_n = Rz(yaw) Rx(pitch) Ry(roll), b right-forward-up in East-North-Up."""
    def mul(a, b):
        return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    cz, sz, cx, sx, cy, sy = math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch), math.cos(roll), math.sin(roll)
    rz = [[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]]
    rx = [[1, 0, 0], [0, cx, -sx], [0, sx, cx]]
    ry = [[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]]
    return mul(rz, mul(rx, ry))


def frd_ned_euler(pitch, roll, yaw):
    """Roll, pitch, yaw (rad) of forward-right-down in North-East-Down for ldvrig's attitude."""
    c = dcm_enu(pitch, roll, yaw)
    # C_frd_ned = P C_b_n P with P swapping the first two axes and negating the third.
    p = [[0, 1, 0], [1, 0, 0], [0, 0, -1]]
    m = [[sum(p[i][k] * c[k][l] * p[l][j] for k in range(3) for l in range(3)) for j in range(3)] for i in range(3)]
    return math.atan2(m[2][1], m[2][2]), -math.asin(m[2][0]), math.atan2(m[1][0], m[0][0])


def write_kf_gins(drive, out, shift, damage):
    imu = rows(os.path.join(drive, "imu.csv"))
    lines = []
    for i, r in enumerate(imu):
        sow = (r["t"] + shift) % WEEK_S
        if damage == "clock-jump" and i == len(imu) // 2:
            sow -= 1.0
        # The IMU frame forward-right-down: x forward (b's y), y right (b's x), z down.
        lines.append("%.9f %.17g %.17g %.17g %.17g %.17g %.17g\n" % (
            sow, r["dtheta_y"], r["dtheta_x"], -r["dtheta_z"], r["dv_y"], r["dv_x"], -r["dv_z"]))
    if damage == "truncate":
        lines[-1] = lines[-1].rstrip("\n")[:-3]
    with open(os.path.join(out, "IMU.txt"), "w") as f:
        f.writelines(lines)
    with open(os.path.join(out, "GNSS.txt"), "w") as f:
        for r in rows(os.path.join(drive, "gnss.csv")):
            f.write("%.9f %.15f %.15f %.6f %.6f %.6f %.6f\n" % ((r["t"] + shift) % WEEK_S, r["lat_deg"], r["lon_deg"], r["h_m"],
                                                                 r["sigma_n_m"], r["sigma_e_m"], r["sigma_u_m"]))
    with open(os.path.join(out, "truth.nav"), "w") as f:
        for r in rows(os.path.join(drive, "truth.csv")):
            roll, pitch, yaw = frd_ned_euler(math.radians(r["pitch_deg"]), math.radians(r["roll_deg"]), math.radians(r["yaw_deg"]))
            f.write("0 %.9f %.15f %.15f %.6f %.9f %.9f %.9f %.12f %.12f %.12f\n" % (
                (r["t"] + shift) % WEEK_S, r["lat_deg"], r["lon_deg"], r["h_m"], r["vn"], r["ve"], -r["vu"],
                math.degrees(roll), math.degrees(pitch), math.degrees(yaw)))


def novatel_line(sync, name, header, body):
    text = "%s,%s;%s" % (name, header, body)
    return "%s%s*%08x\n" % (sync, text, novatel_crc(text))


def long_header(week, sow):
    return "COM1,0,72.5,FINESTEERING,%d,%.3f,02000020,b1f6,16248" % (week, sow)


def write_novatel(drive, out, shift, week0, damage, imu_log):
    records = []  # (t, line): the logs of every type in time order, as a receiver writes them
    imu = rows(os.path.join(drive, "imu.csv"))
    for i, r in enumerate(imu):
        t = r["t"] - (1.0 if damage == "clock-jump" and i == len(imu) // 2 else 0.0)
        week, sow = week_and_seconds(t, shift, week0)
        counts = [round(r["dv_z"] / ACCEL_PER_COUNT), round(-r["dv_y"] / ACCEL_PER_COUNT), round(r["dv_x"] / ACCEL_PER_COUNT),
                  round(r["dtheta_z"] / GYRO_PER_COUNT), round(-r["dtheta_y"] / GYRO_PER_COUNT), round(r["dtheta_x"] / GYRO_PER_COUNT)]
        body = "%d,%.9f,00000077,%s" % (week, sow, ",".join(str(c) for c in counts))
        if imu_log == "RAWIMUSXA":
            body = "04,11," + body  # IMU info, IMU type (HG1700_AG58)
        hweek, hsow = week_and_seconds(r["t"], shift, week0)
        records.append((r["t"], novatel_line("%", imu_log, "%d,%.3f" % (hweek, hsow), body)))
    for r in rows(os.path.join(drive, "gnss.csv")):
        week, sow = week_and_seconds(r["t"], shift, week0)
        body = 'SOL_COMPUTED,NARROW_INT,%.11f,%.11f,%.4f,%.4f,WGS84,%.4f,%.4f,%.4f,"131",1.000,0.000,12,11,11,11,00,01,03,33' % (
            r["lat_deg"], r["lon_deg"], r["h_m"] - UNDULATION, UNDULATION, r["sigma_n_m"], r["sigma_e_m"], r["sigma_u_m"])
        records.append((r["t"], novatel_line("#", "BESTPOSA", long_header(week, sow), body)))
        records.append((r["t"], novatel_line("#", "BESTVELA", long_header(week, sow),
                                             "SOL_COMPUTED,DOPPLER_VELOCITY,0.150,0.000,1.2345,45.678,0.0123,0.0")))
        records.append((r["t"], novatel_line("#", "RANGECMPA", long_header(week, sow), "0")))
    for r in rows(os.path.join(drive, "truth.csv")):
        week, sow = week_and_seconds(r["t"], shift, week0)
        body = "INS_SOLUTION_GOOD,INS_RTKFIXED,%.11f,%.11f,%.4f,%.4f,%.4f,%.4f,%.4f,%.9f,%.9f,%.9f,0.01,0.01,0.02,0.001,0.001,0.001,0.002,0.002,0.01,00000000,0" % (
            r["lat_deg"], r["lon_deg"], r["h_m"] - UNDULATION, UNDULATION, r["vn"], r["ve"], r["vu"],
            r["roll_deg"], r["pitch_deg"], -r["yaw_deg"])
        records.append((r["t"], novatel_line("#", "INSPVAXA", long_header(week, sow), body)))
    records.sort(key=lambda x: x[0])
    lines = ["<OK\n"] + [line for _, line in records]
    if damage == "checksum":
        i = next(i for i, line in enumerate(lines) if line.startswith("%" + imu_log) and i > len(lines) // 2)
        lines[i] = lines[i].replace(",00000077,", ",00000076,")
    if damage == "truncate":
        last_imu = max(i for i, line in enumerate(lines) if line.startswith("%" + imu_log))
        lines = lines[:last_imu + 1]
        lines[-1] = lines[-1].rstrip("\n")[:-5]
    with open(os.path.join(out, "log.ASC"), "w") as f:
        f.writelines(lines)


def write_matlab(drive, out, shift):
    import numpy as np
    import scipy.io as sio
    imu = rows(os.path.join(drive, "imu.csv"))
    t = np.array([(r["t"] + shift) % WEEK_S for r in imu])
    col = lambda k, sign=1.0: np.array([[sign * r[k] for r in imu]])  # 1 x N, as MATLAB's row vectors
    # Forward-right-down: x forward (b's y), y right (b's x), z down.
    sio.savemat(os.path.join(out, "imu.mat"), {
        "IMU_second": np.array([t]),
        "dth": {"x": col("dtheta_y"), "y": col("dtheta_x"), "z": col("dtheta_z", -1.0)},
        "dvel": {"x": col("dv_y"), "y": col("dv_x"), "z": col("dv_z", -1.0)}}, do_compression=True)
    dt = np.diff(np.array([r["t"] for r in imu]), prepend=imu[0]["t"] - (imu[1]["t"] - imu[0]["t"]))
    sio.savemat(os.path.join(out, "imu_rates.mat"), {
        "IMU_second": np.array([t]),
        "w": {"x": np.degrees(col("dtheta_x") / dt), "y": np.degrees(col("dtheta_y") / dt), "z": np.degrees(col("dtheta_z") / dt)},
        "f": {"x": col("dv_x") / dt, "y": col("dv_y") / dt, "z": col("dv_z") / dt}})
    gnss = rows(os.path.join(drive, "gnss.csv"))
    colg = lambda k, scale=1.0, add=0.0: np.array([[r[k] * scale + add for r in gnss]]).T  # N x 1 columns
    sio.savemat(os.path.join(out, "gnss.mat"), {
        "GPS_second": np.array([[(r["t"] + shift) % WEEK_S for r in gnss]]).T,
        "lat": colg("lat_deg"), "lon": colg("lon_deg"), "alt": colg("h_m", add=-UNDULATION),
        "sd_e": colg("sigma_e_m"), "sd_n": colg("sigma_n_m"), "sd_u": colg("sigma_u_m")})
    truth = rows(os.path.join(drive, "truth.csv"))
    colt = lambda k, scale=1.0: np.array([[r[k] * scale for r in truth]]).T
    sio.savemat(os.path.join(out, "ref.mat"), {
        "INS_second": np.array([[(r["t"] + shift) % WEEK_S for r in truth]]).T,
        "INS_Lat": np.radians(colt("lat_deg")), "INS_Long": np.radians(colt("lon_deg")), "INS_Alt": colt("h_m"),
        "INS_ve": colt("ve"), "INS_vn": colt("vn"), "INS_vu": colt("vu"),
        "INS_Roll": np.radians(colt("roll_deg")), "INS_Pitch": np.radians(colt("pitch_deg")), "INS_Azi": np.radians(colt("yaw_deg", -1.0))})
    # An odometer: the truth's speed over the ground in km/h, every tenth sample marked invalid.
    speed = np.array([[math.hypot(r["ve"], r["vn"]) * 3.6 for r in truth]]).T
    sio.savemat(os.path.join(out, "odo.mat"), {"ODO_second": np.array([[(r["t"] + shift) % WEEK_S for r in truth]]).T,
                                               "ODO_kmh": speed, "ODO_ok": np.array([[i % 10 != 3 for i in range(len(truth))]]).T})
    common = """
[gnss]
file = "gnss.mat"
t = "GPS_second"
lat = "lat"
lon = "lon"
h = "alt"
h_offset_m = %r
sigma_e = "sd_e"
sigma_n = "sd_n"
sigma_u = "sd_u"

[reference]
file = "ref.mat"
t = "INS_second"
angle_unit = "rad"
lat = "INS_Lat"
lon = "INS_Long"
h = "INS_Alt"
ve = "INS_ve"
vn = "INS_vn"
vu = "INS_vu"
roll = "INS_Roll"
pitch = "INS_Pitch"
heading = "INS_Azi"
heading_is = "azimuth"

[odometer]
file = "odo.mat"
t = "ODO_second"
speed = "ODO_kmh"
speed_unit = "km/h"
valid = "ODO_ok"
""" % UNDULATION
    def imu_section(mat, kind, unit, gyro, accel):
        names = "".join('%s_%s = "%s"\n' % (what, axis, name) for what, names in (("gyro", gyro), ("accel", accel))
                        for axis, name in zip("xyz", names))
        return '[imu]\nfile = "%s"\nt = "IMU_second"\nkind = "%s"\n%s%s' % (mat, kind, unit, names)
    with open(os.path.join(out, "mapping.toml"), "w") as f:  # b's x is forward-right-down's y, its z minus z
        f.write(imu_section("imu.mat", "increments", "", ["dth.y", "dth.x", "-dth.z"], ["dvel.y", "dvel.x", "-dvel.z"]) + common)
    with open(os.path.join(out, "mapping-rates.toml"), "w") as f:
        f.write(imu_section("imu_rates.mat", "rates", 'gyro_unit = "deg/s"\n', ["w.x", "w.y", "w.z"], ["f.x", "f.y", "f.z"]) + common)


def main():
    a = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    a.add_argument("format", choices=["kf-gins", "novatel", "matlab"])
    a.add_argument("drive")
    a.add_argument("out")
    a.add_argument("--week", type=int, required=True)
    a.add_argument("--first-sow", type=float, required=True)
    a.add_argument("--imu-log", choices=["RAWIMUSXA", "RAWIMUSA"], default="RAWIMUSXA")
    a.add_argument("--damage", choices=["none", "truncate", "checksum", "clock-jump"], default="none")
    o = a.parse_args()
    os.makedirs(o.out, exist_ok=True)
    first_t = rows(os.path.join(o.drive, "imu.csv"))[0]["t"]
    shift = o.first_sow - first_t
    if o.format == "kf-gins":
        write_kf_gins(o.drive, o.out, shift, o.damage)
    elif o.format == "matlab":
        write_matlab(o.drive, o.out, shift)
    else:
        write_novatel(o.drive, o.out, shift, o.week, o.damage, o.imu_log)


if __name__ == "__main__":
    main()
