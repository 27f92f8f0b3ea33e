// ldvrig import from the recorders' side: a simulated drive written out by an independent writer
// (tests/importers/write_recorder_files.py, from docs/drive-format.md and the formats' own
// documents) as KF-GINS's files and as NovAtel logs, on a GPS week's clock over a rollover, and
// read back: the same records, the same navigation; damaged sources refused naming the line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../nav/test_util.hpp"
#include "cli_helpers.hpp"
#include "ldvrig/nav/drive_files/drive_io.hpp"

using ::testing::HasSubstr;
using namespace ldvrig::test;
namespace nav = ldvrig::nav;
namespace fs = std::filesystem;

namespace {

constexpr double kWeekS = 604800.0, kFirstSow = 604650.0;  // the week rolls over 150 s into the drive
constexpr double kCountGyroRad = 0x1p-33, kCountAccelMps = 0x1p-27 * 0.3048;  // HG1700_AG58

// Debian's python3, whose numpy and scipy write the MAT files (scripts/install-deps.sh).
std::string writer() { return std::string("/usr/bin/python3 ") + LDVRIG_TEST_SOURCE_DIR + "/importers/write_recorder_files.py"; }

int write_sources(const std::string& format, const fs::path& drive, const fs::path& out, const std::string& extra = "") {
  return std::system((writer() + " " + format + " " + drive.string() + " " + out.string() + " --week 2200 --first-sow " +
                      std::to_string(kFirstSow) + " " + extra)
                         .c_str());
}

// The drive's first seconds, as a folder of its own.
void first_seconds(const fs::path& from, const fs::path& to, double seconds) {
  fs::create_directories(to);
  copy_drive_rows(from, to, [seconds](const std::string&, const std::string& line) -> std::optional<std::string> {
    if (std::stod(line.substr(0, line.find(','))) <= seconds) return line;
    return std::nullopt;
  });
}

// One short simulated drive and its sources in both formats, shared by the suite.
class Import : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const Result r = run_ldvrig("-q sim-drive --scenario short --seed 5 --out " + (dir_->path() / "whole").string(), dir_->path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    first_seconds(dir_->path() / "whole", drive(), 300.0);  // 120 s at rest, 180 s driving
    ASSERT_EQ(write_sources("kf-gins", drive(), sources("kf-gins")), 0);
    ASSERT_EQ(write_sources("novatel", drive(), sources("novatel")), 0);
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path drive() { return dir_->path() / "drive"; }
  static fs::path sources(const std::string& format) { return dir_->path() / format; }
  static std::string kf_gins_args(const fs::path& dir) {
    return (dir / "IMU.txt").string() + " " + (dir / "GNSS.txt").string() + " " + (dir / "truth.nav").string();
  }
  TempDir scratch_;
  static TempDir* dir_;
};
TempDir* Import::dir_ = nullptr;

// The imported drive's records against the simulated ones: the same count and, on the clock moved
// by the GPS time of the first IMU sample, the same values within each format's resolution.
void expect_same_records(const fs::path& imported, const fs::path& original, double gyro_tol, double accel_tol, double height_tol) {
  const double shift = kFirstSow - nav::read_all<nav::ImuSample>(original).front().t;
  nav::DriveReader<nav::ImuSample> a(imported), b(original);
  nav::ImuSample x, y;
  std::size_t n = 0;
  double worst_t = 0.0, worst_dtheta = 0.0, worst_dv = 0.0;
  while (b.next(y)) {
    ASSERT_TRUE(a.next(x)) << "imported imu.csv ends after " << n << " rows";
    worst_t = std::max(worst_t, std::abs(x.t - (y.t + shift)));
    worst_dtheta = std::max(worst_dtheta, (x.dtheta - y.dtheta).cwiseAbs().maxCoeff());
    worst_dv = std::max(worst_dv, (x.dv - y.dv).cwiseAbs().maxCoeff());
    ++n;
  }
  EXPECT_FALSE(a.next(x)) << "imported imu.csv has rows beyond the original's " << n;
  EXPECT_LT(worst_t, 1e-6);
  EXPECT_LE(worst_dtheta, gyro_tol);
  EXPECT_LE(worst_dv, accel_tol);

  const auto fixes = nav::read_all<nav::GnssFix>(imported), fixes0 = nav::read_all<nav::GnssFix>(original);
  ASSERT_EQ(fixes.size(), fixes0.size());
  for (std::size_t i = 0; i < fixes.size(); i += 97) {
    EXPECT_NEAR(fixes[i].t, fixes0[i].t + shift, 1e-6);
    EXPECT_NEAR(fixes[i].pos.lat, fixes0[i].pos.lat, 1e-12);
    EXPECT_NEAR(fixes[i].pos.h, fixes0[i].pos.h, height_tol);
    EXPECT_NEAR(fixes[i].sigma_enu.x(), fixes0[i].sigma_enu.x(), 1e-6);
  }
  const auto ref = nav::read_all<nav::TruthSample>(imported), truth = nav::read_all<nav::TruthSample>(original);
  ASSERT_EQ(ref.size(), truth.size());
  for (std::size_t i = 0; i < ref.size(); i += 97) {
    EXPECT_NEAR(ref[i].pos.lon, truth[i].pos.lon, 1e-12);
    EXPECT_NEAR((ref[i].v_n - truth[i].v_n).norm(), 0.0, 1e-4);
    EXPECT_NEAR(ref[i].attitude.pitch, truth[i].attitude.pitch, 1e-9);
    EXPECT_NEAR(ref[i].attitude.roll, truth[i].attitude.roll, 1e-9);
    EXPECT_NEAR(std::remainder(ref[i].attitude.yaw - truth[i].attitude.yaw, 2.0 * M_PI), 0.0, 1e-9);
  }
}

// What drive.json says of the import, and pure INS on it against the simulated drive's.
void expect_same_navigation(const fs::path& imported, const fs::path& original, const fs::path& scratch) {
  const nlohmann::json info = json_at(imported / "drive.json"), info0 = json_at(original / "drive.json");
  EXPECT_EQ(info["rates_hz"]["imu"], 100.0);
  const double static_s = info["static_s"].get<double>(), true_static_s = info0["static_s"].get<double>();
  EXPECT_GE(static_s, true_static_s - 3.0);  // the standstill found from the IMU, a margin short of its end
  EXPECT_LE(static_s, true_static_s);
  const std::string args = " --static-s " + std::to_string(static_s);
  const Result a = run_ldvrig("-q ins " + imported.string() + " --out " + (scratch / "a.json").string() + args, scratch);
  const Result b = run_ldvrig("-q ins " + original.string() + " --out " + (scratch / "b.json").string() + args, scratch);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const double ea = json_at(scratch / "a.json")["max_horizontal_error_truth_m"].get<double>();
  const double eb = json_at(scratch / "b.json")["max_horizontal_error_truth_m"].get<double>();
  EXPECT_GT(ea, 0.0);
  EXPECT_NEAR(ea, eb, 0.02 + 1e-3 * eb);
}

}  // namespace

TEST_F(Import, KfGinsFilesOverAWeekRolloverAreTheDriveTheyWereWrittenFrom) {
  const fs::path out = scratch_.path() / "kf";
  const Result r = run_ldvrig("-q import kf-gins " + kf_gins_args(sources("kf-gins")) + " --out " + out.string(), scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("found from the IMU"));
  EXPECT_THAT(r.err, HasSubstr("NOTE: no --imu-spec"));
  expect_same_records(out, drive(), 1e-15, 1e-15, 1e-6);
  const auto imu = nav::read_all<nav::ImuSample>(out);
  EXPECT_GT(imu.back().t, kWeekS);  // past the rollover, on one time line
  const nlohmann::json info = json_at(out / "drive.json");
  EXPECT_EQ(info["generator"]["import"]["format"], "kf-gins");
  EXPECT_EQ(info["generator"]["import"]["records"]["imu"], imu.size());
  expect_same_navigation(out, drive(), scratch_.path());
}

TEST_F(Import, NovatelLogsAreTheDriveTheyWereWrittenFromInTheImuTypesCounts) {
  const fs::path out = scratch_.path() / "nv";
  const Result r = run_ldvrig("-q import novatel " + (sources("novatel") / "log.ASC").string() + " --out " + out.string(), scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_same_records(out, drive(), 0.5 * kCountGyroRad * 1.0001, 0.5 * kCountAccelMps * 1.0001, 1e-4);
  const nlohmann::json report = json_at(out / "drive.json")["generator"]["import"];
  EXPECT_EQ(report["imu_type"]["name"], "HG1700_AG58");
  EXPECT_EQ(report["logs_skipped"]["RANGECMPA"], report["logs_read"]["BESTPOSA"]);  // a log it does not read, counted
  EXPECT_EQ(report["other_lines"], 1);                                             // the receiver's "<OK"
  EXPECT_EQ(report["velocities_not_used"], report["logs_read"]["BESTVELA"]);
  expect_same_navigation(out, drive(), scratch_.path());
}

// A truncated source, a clock that jumps back, a line whose checksum does not hold: refused, with
// the file and line, and no drive folder left behind; a bad line skipped only when asked.
TEST_F(Import, DamagedSourcesAreRefusedNamingTheirLineAndLeaveNoDrive) {
  struct Case {
    std::string format, damage, file, message;
  };
  const fs::path short_drive = scratch_.path() / "short";
  first_seconds(drive(), short_drive, 160.0);  // damaged sources need not be long
  for (const Case& c : std::vector<Case>{{"kf-gins", "truncate", "IMU.txt", "the last line has no newline"},
                                         {"kf-gins", "clock-jump", "IMU.txt", "time goes backwards or repeats"},
                                         {"novatel", "truncate", "log.ASC", "the last line has no newline"},
                                         {"novatel", "clock-jump", "log.ASC", "time goes backwards or repeats"},
                                         {"novatel", "checksum", "log.ASC", "its checksum says"}}) {
    const fs::path src = scratch_.path() / (c.format + "-" + c.damage), out = scratch_.path() / "out";
    ASSERT_EQ(write_sources(c.format, short_drive, src, "--damage " + c.damage), 0) << c.damage;
    const std::string args = c.format == "kf-gins" ? kf_gins_args(src) : (src / "log.ASC").string();
    const Result r = run_ldvrig("-q import " + c.format + " " + args + " --out " + out.string(), scratch_.path());
    EXPECT_EQ(r.exit_code, 2) << c.format << " " << c.damage << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr((src / c.file).string() + ":")) << c.damage;
    EXPECT_THAT(r.err, HasSubstr(c.message)) << c.damage;
    EXPECT_FALSE(fs::exists(out)) << c.damage;
    for (const auto& e : fs::directory_iterator(scratch_.path()))
      EXPECT_THAT(e.path().filename().string(), ::testing::Not(HasSubstr(".partial"))) << c.damage;
  }
  const fs::path src = scratch_.path() / "novatel-checksum", out = scratch_.path() / "skipped";
  const Result r = run_ldvrig("-q import novatel " + (src / "log.ASC").string() + " --skip-bad-lines --out " + out.string(), scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("import: skipped " + (src / "log.ASC").string() + ":"));
  const nlohmann::json report = json_at(out / "drive.json")["generator"]["import"];
  EXPECT_EQ(report["bad_lines"].size(), 1u);
  EXPECT_EQ(report["records"]["imu"], nav::read_all<nav::ImuSample>(short_drive).size() - 1);
}

// --imu-spec is drive.json's imu section, checked as drive.json's is; RAWIMUSA does not say which
// IMU it is, so its scale factors need --imu-type.
TEST_F(Import, TheImuSpecIsCheckedAsDriveJsonsIsAndRawImusaNeedsItsImuType) {
  const fs::path spec = scratch_.path() / "imu.json", out = scratch_.path() / "out";
  std::ofstream(spec) << R"({"imu": {"gyro_bias_deg_h": 1, "accel_bias_ug": 1000, "arw_deg_rt": 0.12, "vrw_ug_rthz": 65}})";
  const std::string kf = "-q import kf-gins " + kf_gins_args(sources("kf-gins")) + " --out " + out.string() + " --imu-spec " + spec.string();
  const Result typo = run_ldvrig(kf, scratch_.path());
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_THAT(typo.err, HasSubstr("did you mean arw_deg_rth?"));
  EXPECT_FALSE(fs::exists(out));
  std::ofstream(spec) << R"({"imu": {"gyro_bias_deg_h": 1, "accel_bias_ug": 1000, "arw_deg_rth": 0.12, "vrw_ug_rthz": 65}})";
  const Result r = run_ldvrig(kf + " --static-s 100", scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("NOTE")));
  const nlohmann::json info = json_at(out / "drive.json");
  EXPECT_EQ(info["imu"]["arw_deg_rth"], 0.12);
  EXPECT_EQ(info["imu"]["gyro_bias_instability_deg_h"], 1.0 / 30.0);  // drive.json's default, written out
  EXPECT_EQ(info["static_s"], 100.0);
  EXPECT_EQ(info["generator"]["import"]["static_s_from"], "--static-s");

  const fs::path src = scratch_.path() / "rawimusa";
  fs::create_directories(src);
  const fs::path first_minute = scratch_.path() / "first-minute";
  first_seconds(drive(), first_minute, 60.0);
  ASSERT_EQ(write_sources("novatel", first_minute, src, "--imu-log RAWIMUSA"), 0);
  const std::string nv = "-q import novatel " + (src / "log.ASC").string() + " --static-s 30 --out " + out.string();
  const Result untyped = run_ldvrig(nv, scratch_.path());
  EXPECT_EQ(untyped.exit_code, 2);
  EXPECT_THAT(untyped.err, HasSubstr("RAWIMUSA does not say which IMU it is: give --imu-type"));
  const Result wrong = run_ldvrig(nv + " --imu-type ADIS16488", scratch_.path());
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_THAT(wrong.err, HasSubstr("has no scale factors here; known: HG1700_AG11 (1)"));
  const Result typed = run_ldvrig(nv + " --imu-type HG1700_AG58", scratch_.path());
  ASSERT_EQ(typed.exit_code, 0) << typed.err;
  EXPECT_EQ(nav::read_all<nav::ImuSample>(out).size(), nav::read_all<nav::ImuSample>(first_minute).size());
}

// MAT files that scipy wrote (the IMU in structs of forward-right-down fields, one of them negated;
// positions in radians, heights above sea level), their variables named by a mapping file: the
// drive they were written from. As rates, the increments are the trapezoid over each interval.
TEST_F(Import, MatlabFilesNamedByAMappingFileAreTheDriveTheyWereWrittenFrom) {
  const fs::path src = scratch_.path() / "matlab", out = scratch_.path() / "mat";
  ASSERT_EQ(write_sources("matlab", drive(), src), 0);
  const Result r = run_ldvrig("-q import matlab " + (src / "mapping.toml").string() + " --out " + out.string(), scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_same_records(out, drive(), 0.0, 0.0, 1e-9);
  EXPECT_EQ(json_at(out / "drive.json")["generator"]["import"]["format"], "matlab");
  const auto odo = nav::read_all<nav::OdometerSample>(out);  // the truth's speed in km/h, every tenth invalid
  const auto truth = nav::read_all<nav::TruthSample>(drive());
  ASSERT_EQ(odo.size(), truth.size());
  for (std::size_t i = 0; i < odo.size(); i += 7) {
    EXPECT_NEAR(odo[i].speed_mps, std::hypot(truth[i].v_n.x(), truth[i].v_n.y()), 1e-12);
    EXPECT_EQ(odo[i].valid, i % 10 != 3) << i;
  }

  const fs::path rates = scratch_.path() / "rates";
  const Result rr = run_ldvrig("-q import matlab " + (src / "mapping-rates.toml").string() + " --out " + rates.string(), scratch_.path());
  ASSERT_EQ(rr.exit_code, 0) << rr.err;
  const auto a = nav::read_all<nav::ImuSample>(rates), b = nav::read_all<nav::ImuSample>(drive());
  ASSERT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (std::size_t k = 1; k < a.size(); ++k)
    worst = std::max(worst, (a[k].dtheta - 0.5 * (b[k - 1].dtheta + b[k].dtheta)).norm() + (a[k].dv - 0.5 * (b[k - 1].dv + b[k].dv)).norm());
  EXPECT_LT(worst, 1e-8);  // the intervals of seconds of week near 604800 carry 1e-10 s of rounding

  // A misspelt key, a variable the file does not hold: errors that say so.
  std::string mapping = slurp(src / "mapping.toml");
  std::ofstream(src / "typo.toml") << std::string(mapping).replace(mapping.find("h_offset_m"), 10, "h_ofset_m");
  const Result typo = run_ldvrig("-q import matlab " + (src / "typo.toml").string() + " --out " + out.string(), scratch_.path());
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_THAT(typo.err, HasSubstr("gnss.h_ofset_m: unknown key; did you mean h_offset_m?"));
  std::ofstream(src / "missing.toml") << std::string(mapping).replace(mapping.find("\"dvel.x\""), 8, "\"dvel.q\"");
  const Result missing = run_ldvrig("-q import matlab " + (src / "missing.toml").string() + " --out " + out.string(), scratch_.path());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr((src / "imu.mat").string() + ": dvel.q (accel_y): no field q"));
  const std::string before = slurp(out / "imu.csv");
  fs::resize_file(src / "imu.mat", fs::file_size(src / "imu.mat") / 2);  // cut short in its second struct
  const Result cut = run_ldvrig("-q import matlab " + (src / "mapping.toml").string() + " --out " + out.string(), scratch_.path());
  EXPECT_EQ(cut.exit_code, 2);
  EXPECT_THAT(cut.err, HasSubstr((src / "imu.mat").string() + ": dvel.y (accel_x): no such variable (the file holds IMU_second, dth; a file cut short"));
  EXPECT_EQ(slurp(out / "imu.csv"), before);  // the drive imported before is left as it was
}

// Times in another unit than seconds make a rate no IMU has: refused, rather than a drive.json that
// every navigation command would refuse.
TEST_F(Import, AnImuWhoseTimesAreNotSecondsIsRefused) {
  const fs::path src = scratch_.path() / "us";
  fs::create_directories(src);
  std::ofstream imu(src / "IMU.txt"), gnss(src / "GNSS.txt");
  imu.precision(12);
  for (int k = 0; k < 200; ++k) imu << 100.0 + k * 1e-6 << " 0 0 0 0 0 -9.8e-6\n";  // microseconds read as seconds
  gnss << "100 28.2 112.9 50 0.1 0.1 0.2\n";
  imu.close();
  gnss.close();
  const Result r = run_ldvrig("-q import kf-gins " + (src / "IMU.txt").string() + " " + (src / "GNSS.txt").string() + " --out " +
                                  (scratch_.path() / "out").string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("outside 1 Hz .. 100 kHz: not an IMU's times"));
  EXPECT_FALSE(fs::exists(scratch_.path() / "out"));
}
