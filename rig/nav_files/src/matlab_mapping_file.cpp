#include "ldvrig/rig/nav_files/matlab_mapping_file.hpp"

#include <map>
#include <numbers>

#include "ldvrig/rig/files/toml_file.hpp"

namespace ldvrig::rig {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0, kStandardGravity = 9.80665;

// A unit's name and its factor to SI; an unknown name is an error listing the known.
double unit(const TomlReader& r, const std::string& key, const std::map<std::string, double>& known, const std::string& fallback) {
  const std::string name = r.text(key, fallback);
  if (const auto it = known.find(name); it != known.end()) return it->second;
  std::string list;
  for (const auto& [n, f] : known) list += (list.empty() ? "" : ", ") + n;
  r.fail(key, "unknown unit \"" + name + "\"; one of " + list);
}

void read_positions(const TomlReader& r, const std::string& s, nav::MatlabPositions& p) {
  p.file = r.file_beside(s + ".file");
  p.t = r.text(s + ".t");
  p.lat = r.text(s + ".lat");
  p.lon = r.text(s + ".lon");
  p.h = r.text(s + ".h");
  p.angle_to_rad = unit(r, s + ".angle_unit", {{"deg", kDeg}, {"rad", 1.0}}, "deg");
  p.h_offset_m = r.number(s + ".h_offset_m", 0.0);
  if (std::abs(p.h_offset_m) > 200.0) r.fail(s + ".h_offset_m", "must be -200 .. 200 m (the geoid lies within 110 m of the ellipsoid)");
}

}  // namespace

nav::MatlabMapping read_matlab_mapping(const std::filesystem::path& file) {
  return TomlReader::read(file, [](const TomlReader& r) {
    nav::MatlabMapping m;
    nav::MatlabImu& imu = m.imu;
    imu.file = r.file_beside("imu.file");
    imu.t = r.text("imu.t");
    const char* axes[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      imu.gyro[k] = r.text(std::string("imu.gyro_") + axes[k]);
      imu.accel[k] = r.text(std::string("imu.accel_") + axes[k]);
    }
    const std::map<std::string, double> gyro_rates{{"rad/s", 1.0}, {"deg/s", kDeg}, {"deg/h", kDeg / 3600.0}},
        gyro_increments{{"rad", 1.0}, {"deg", kDeg}}, accel_rates{{"m/s^2", 1.0}, {"g", kStandardGravity}},
        accel_increments{{"m/s", 1.0}};
    const std::string kind = r.text("imu.kind", "rates");
    if (kind != "rates" && kind != "increments") r.fail("imu.kind", "must be \"rates\" or \"increments\"");
    imu.rates = kind == "rates";
    imu.gyro_to_si = unit(r, "imu.gyro_unit", imu.rates ? gyro_rates : gyro_increments, imu.rates ? "rad/s" : "rad");
    imu.accel_to_si = unit(r, "imu.accel_unit", imu.rates ? accel_rates : accel_increments, imu.rates ? "m/s^2" : "m/s");

    read_positions(r, "gnss", m.gnss);
    const char* sigmas[3] = {"gnss.sigma_e", "gnss.sigma_n", "gnss.sigma_u"};
    for (int k = 0; k < 3; ++k)
      if (r.has(sigmas[k])) m.gnss.sigma[k] = r.text(sigmas[k]);
    if (!m.gnss.sigma[0] || !m.gnss.sigma[1]) m.gnss.sigma_horizontal_m = r.positive("gnss.sigma_horizontal_m");
    if (!m.gnss.sigma[2]) m.gnss.sigma_up_m = r.positive("gnss.sigma_up_m");

    if (r.has("reference")) {
      nav::MatlabReference ref;
      read_positions(r, "reference", ref);
      const char* v[3] = {"reference.ve", "reference.vn", "reference.vu"};
      for (int k = 0; k < 3; ++k) ref.v[k] = r.text(v[k]);
      ref.roll = r.text("reference.roll");
      ref.pitch = r.text("reference.pitch");
      ref.heading = r.text("reference.heading");
      const std::string convention = r.text("reference.heading_is", "azimuth");
      if (convention != "azimuth" && convention != "yaw")
        r.fail("reference.heading_is", "must be \"azimuth\" (clockwise from North) or \"yaw\" (counter-clockwise)");
      ref.heading_is_azimuth = convention == "azimuth";
      m.reference = ref;
    }
    if (r.has("odometer")) {
      nav::MatlabOdometer odo;
      odo.file = r.file_beside("odometer.file");
      odo.t = r.text("odometer.t");
      odo.speed = r.text("odometer.speed");
      odo.speed_to_si = unit(r, "odometer.speed_unit", {{"m/s", 1.0}, {"km/h", 1.0 / 3.6}, {"mph", 0.44704}}, "m/s");
      if (r.has("odometer.valid")) odo.valid = r.text("odometer.valid");
      m.odometer = odo;
    }
    return m;
  });
}

}  // namespace ldvrig::rig
