#include "ldvrig/nav/importers/kf_gins_text.hpp"

#include <numbers>
#include <string>

#include "ldvrig/nav/importers/checked_import.hpp"
#include "ldvrig/nav/importers/recorder_frames.hpp"
#include "ldvrig/nav/importers/text_source.hpp"

namespace ldvrig::nav {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Reads a file's lines of at least `columns` numbers, each line's first `columns` fields parsed
// and handed to take.
template <class Take>
void read_columns(const std::filesystem::path& path, std::size_t columns, const char* what, ImportProgress* progress, Take&& take) {
  TextSource src(path, progress);
  std::vector<double> v(columns);
  while (src.next_line()) {
    const auto& fields = src.split(src.line(), " \t,", true);
    if (fields.size() < columns)
      src.fail(std::to_string(fields.size()) + " columns, and a KF-GINS " + what + " line has " + std::to_string(columns) +
               " (a line cut short?)");
    for (std::size_t i = 0; i < columns; ++i) v[i] = src.number(fields[i], "column " + std::to_string(i + 1));
    deliver(src, [&] { take(src, v); });
  }
}

}  // namespace

void import_kf_gins(const KfGinsFiles& files, GpsTimeLine& time_line, DriveSink& out, ImportProgress* progress) {
  GpsTimeLine::WeeklessSource imu_clock(time_line);
  read_columns(files.imu, 7, "IMU", progress, [&](const TextSource&, const std::vector<double>& v) {
    out.imu({imu_clock.from_seconds(v[0]), b_from_forward_right_down(Vec3(v[1], v[2], v[3])),
             b_from_forward_right_down(Vec3(v[4], v[5], v[6]))});
  });
  GpsTimeLine::WeeklessSource gnss_clock(time_line);
  read_columns(files.gnss, 7, "GNSS", progress, [&](const TextSource&, const std::vector<double>& v) {
    GnssFix f;
    f.t = gnss_clock.from_seconds(v[0]);
    f.pos = {v[1] * kDeg, v[2] * kDeg, v[3]};
    f.sigma_enu = Vec3(v[5], v[4], v[6]);
    out.gnss(f);
  });
  if (!files.reference) return;
  GpsTimeLine::WeeklessSource reference_clock(time_line);
  read_columns(*files.reference, 11, "reference", progress, [&](const TextSource&, const std::vector<double>& v) {
    TruthSample r;
    r.t = reference_clock.from_seconds(v[1]);
    r.pos = {v[2] * kDeg, v[3] * kDeg, v[4]};
    r.v_n = enu_from_ned(Vec3(v[5], v[6], v[7]));
    r.attitude = euler_from_frd_ned(v[8] * kDeg, v[9] * kDeg, v[10] * kDeg);
    out.truth(r);
  });
}

}  // namespace ldvrig::nav
