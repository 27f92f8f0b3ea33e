#include "ldvrig/nav/drive_files/record_format.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "ldvrig/nav/earth/earth.hpp"

namespace ldvrig::nav {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

Geodetic geodetic_from_deg(double lat_deg, double lon_deg, double h) {
  if (std::abs(lat_deg) > 90.0) throw std::invalid_argument("lat_deg must lie in [-90, 90]");
  if (std::abs(lon_deg) > 360.0) throw std::invalid_argument("lon_deg must lie in [-360, 360]");
  return {lat_deg * kDeg, wrap_longitude(lon_deg * kDeg), h};
}

void put_geodetic(const Geodetic& p, std::span<double> v) {
  v[1] = p.lat / kDeg;
  v[2] = wrap_longitude(p.lon) / kDeg;
  v[3] = p.h;
}
}  // namespace

ImuSample RecordFormat<ImuSample>::from(std::span<const double> v) {
  return {v[0], Vec3(v[1], v[2], v[3]), Vec3(v[4], v[5], v[6])};
}
std::string RecordFormat<ImuSample>::step_error(double dt, const ImuSample& r) {
  constexpr double kMaxStepS = 10.0, kMaxRateRadS = 2000.0 * kDeg, kMaxAccelMps2 = 100.0 * 9.80665;
  // The stream is made only for a sample that fails: this runs for every IMU sample of a drive.
  const auto message = [](const auto&... parts) {
    std::ostringstream e;
    (e << ... << parts);
    return e.str();
  };
  if (dt > kMaxStepS) return message(dt, " s after the sample before: an IMU interval of more than ", kMaxStepS, " s");
  if (const double a = r.dtheta.cwiseAbs().maxCoeff(); a > kMaxRateRadS * dt)  // per axis: a norm of 1e308 overflows
    return message("an angle increment of ", a, " rad in ", dt, " s: beyond 2000 deg/s");
  if (const double v = r.dv.cwiseAbs().maxCoeff(); v > kMaxAccelMps2 * dt)
    return message("a velocity increment of ", v, " m/s in ", dt, " s: beyond 100 g");
  return {};
}

void RecordFormat<ImuSample>::to(const ImuSample& r, std::span<double> v) {
  v[0] = r.t;
  for (int i = 0; i < 3; ++i) {
    v[1 + i] = r.dtheta[i];
    v[4 + i] = r.dv[i];
  }
}

LdvSample RecordFormat<LdvSample>::from(std::span<const double> v) {
  if (v[3] != 0.0 && v[3] != 1.0) throw std::invalid_argument("valid must be 0 or 1");
  return {v[0], v[1], v[2], v[3] == 1.0};
}
void RecordFormat<LdvSample>::to(const LdvSample& r, std::span<double> v) {
  v[0] = r.t;
  v[1] = r.v1;
  v[2] = r.v2;
  v[3] = r.valid ? 1.0 : 0.0;
}

OdometerSample RecordFormat<OdometerSample>::from(std::span<const double> v) {
  if (v[2] != 0.0 && v[2] != 1.0) throw std::invalid_argument("valid must be 0 or 1");
  if (!(std::abs(v[1]) <= 100.0)) throw std::invalid_argument("speed_mps must lie in [-100, 100] (360 km/h)");
  return {v[0], v[1], v[2] == 1.0};
}
void RecordFormat<OdometerSample>::to(const OdometerSample& r, std::span<double> v) {
  v[0] = r.t;
  v[1] = r.speed_mps;
  v[2] = r.valid ? 1.0 : 0.0;
}

GnssFix RecordFormat<GnssFix>::from(std::span<const double> v) {
  GnssFix f;
  f.t = v[0];
  f.pos = geodetic_from_deg(v[1], v[2], v[3]);
  f.sigma_enu = Vec3(v[4], v[5], v[6]);
  if ((f.sigma_enu.array() < 0.0).any()) throw std::invalid_argument("sigma_e_m, sigma_n_m and sigma_u_m must not be negative");
  return f;
}
void RecordFormat<GnssFix>::to(const GnssFix& r, std::span<double> v) {
  v[0] = r.t;
  put_geodetic(r.pos, v);
  for (int i = 0; i < 3; ++i) v[4 + i] = r.sigma_enu[i];
}

TruthSample RecordFormat<TruthSample>::from(std::span<const double> v) {
  TruthSample s;
  s.t = v[0];
  s.pos = geodetic_from_deg(v[1], v[2], v[3]);
  s.v_n = Vec3(v[4], v[5], v[6]);
  s.attitude = {v[7] * kDeg, v[8] * kDeg, v[9] * kDeg};
  return s;
}
void RecordFormat<TruthSample>::to(const TruthSample& r, std::span<double> v) {
  v[0] = r.t;
  put_geodetic(r.pos, v);
  for (int i = 0; i < 3; ++i) v[4 + i] = r.v_n[i];
  v[7] = r.attitude.pitch / kDeg;
  v[8] = r.attitude.roll / kDeg;
  v[9] = r.attitude.yaw / kDeg;
}

}  // namespace ldvrig::nav
