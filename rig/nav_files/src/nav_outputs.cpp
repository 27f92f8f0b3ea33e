#include "ldvrig/rig/nav_files/nav_outputs.hpp"

#include <fmt/format.h>

#include <numbers>

#include "ldvrig/rig/files/json_file.hpp"
#include "ldvrig/rig/files/whole_file.hpp"

namespace ldvrig::rig {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

std::filesystem::path series_path_for(const std::filesystem::path& json_path) {
  std::filesystem::path p = json_path;
  p.replace_filename(json_path.stem().string() + "_errors.csv");
  return p;
}

nlohmann::json nav_run_json(const nav::NavRunResult& r, const std::filesystem::path& drive_dir) {
  const nav::Euler e = nav::euler_from_dcm(r.alignment.state.q_b_n.toRotationMatrix());
  const nav::Vec3 gb = r.alignment.gyro_bias * 3600.0 / kDeg;
  const nav::Vec3 ab = r.alignment.accel_bias / (1e-6 * 9.80665);
  const nav::Vec3 sd = r.alignment.attitude_sigma / kDeg;
  nlohmann::json j = {
      {"software", software_json()},
      {"drive", std::filesystem::absolute(drive_dir).string()},
      {"alignment",
       {{"end_t_s", r.alignment.state.t},
        {"pitch_deg", e.pitch / kDeg}, {"roll_deg", e.roll / kDeg}, {"yaw_deg", e.yaw / kDeg},
        {"sigma_enu_deg", {sd.x(), sd.y(), sd.z()}},
        {"gyro_bias_deg_h", {gb.x(), gb.y(), gb.z()}},
        {"accel_bias_ug", {ab.x(), ab.y(), ab.z()}},
        {"motion_t_s", r.alignment.motion_t ? nlohmann::json(*r.alignment.motion_t) : nlohmann::json(nullptr)},
        {"refused_zupts", r.alignment.refused_zupts}}},
      {"duration_s", r.duration_s},
      {"distance_m", r.distance_m},
      {"max_horizontal_error_m", r.vs_dgps.max_horizontal_m},
      {"max_altitude_error_m", r.vs_dgps.max_altitude_m},
      {"dgps_epochs_compared", r.vs_dgps.epochs},
      {"imu_gaps",
       {{"nominal_interval_s", r.imu_gaps.nominal_interval_s}, {"max_bridged_s", r.imu_gaps.max_bridged_s},
        {"gaps", r.imu_gaps.gaps}, {"long_gaps", r.imu_gaps.long_gaps}, {"accumulated", r.imu_gaps.accumulated},
        {"longest_s", r.imu_gaps.longest_s}, {"total_s", r.imu_gaps.total_s}}},
  };
  if (r.vs_truth) {
    j["max_horizontal_error_truth_m"] = r.vs_truth->max_horizontal_m;
    j["max_altitude_error_truth_m"] = r.vs_truth->max_altitude_m;
    j["distance_truth_m"] = r.truth_distance_m.value_or(0.0);
  }
  return j;
}

void write_error_series(const std::filesystem::path& csv_path, const std::vector<nav::ErrorSeriesRow>& rows) {
  const auto cells = [](const std::optional<nav::PositionError>& e) {
    return e ? fmt::format("{:.4f},{:.4f},{:.4f},{:.4f}", e->enu.x(), e->enu.y(), e->enu.z(), e->horizontal()) : std::string(",,,");
  };
  write_file_whole(csv_path, [&](std::FILE* out) {
    fmt::print(out, "t,east_dgps_m,north_dgps_m,up_dgps_m,horizontal_dgps_m,east_truth_m,north_truth_m,up_truth_m,horizontal_truth_m\n");
    for (const nav::ErrorSeriesRow& r : rows) fmt::print(out, "{:.3f},{},{}\n", r.t, cells(r.dgps), cells(r.truth));
  });
}

}  // namespace ldvrig::rig
