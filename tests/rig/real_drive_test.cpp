// The 2008 downtown Kingston drive (fixtures/drives/kingston-2008: a real car, a tactical-grade
// IMU, GPS, and NovAtel SPAN's solution as the reference), imported from its MAT files and aligned
// on its own clock (GPS seconds of week) with its IMU's data sheet: the alignment agrees with SPAN
// within its own 3 sigma. On the paper's navigation-grade unit it is refused, as it should be.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "../nav/test_util.hpp"
#include "cli_helpers.hpp"
#include "ldvrig/nav/drive_files/drive_io.hpp"

using ::testing::HasSubstr;
using namespace ldvrig::test;
namespace nav = ldvrig::nav;
namespace fs = std::filesystem;

namespace {
const fs::path kKingston = fs::path(LDVRIG_TEST_SOURCE_DIR) / "../fixtures/drives/kingston-2008";
constexpr double kDeg = std::numbers::pi / 180.0;
}  // namespace

TEST(KingstonDrive, TheAlignmentOnTheImusDataSheetAgreesWithSpanWithinThreeSigma) {
  TempDir scratch;
  const fs::path drive = scratch.path() / "kingston";
  const Result imported = run_ldvrig("-q import matlab " + (kKingston / "mapping.toml").string() + " --imu-spec " +
                                         (kKingston / "imu.json").string() + " --out " + drive.string(),
                                     scratch.path());
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  const nlohmann::json info = json_at(drive / "drive.json");
  EXPECT_NEAR(info["static_s"].get<double>(), 526.0, 10.0);  // the car stood for about 526 s, found from the IMU
  EXPECT_EQ(info["rates_hz"]["imu"], 10.0);
  EXPECT_EQ(info["rates_hz"]["odometer"], 1.0);  // its mean rate, at which a calibration integrates its noise
  EXPECT_EQ(info["generator"]["import"]["records"]["odometer"], 3532);  // the OBD-II speed at 1 Hz

  const Result ins = run_ldvrig("-q ins " + drive.string() + " --out " + (scratch.path() / "ins.json").string(), scratch.path());
  ASSERT_EQ(ins.exit_code, 0) << ins.err;
  const nlohmann::json a = json_at(scratch.path() / "ins.json")["alignment"];
  const double end_t = a["end_t_s"].get<double>();
  nav::TruthSample span;
  for (const nav::TruthSample& r : nav::read_all<nav::TruthSample>(drive))
    if (std::abs(r.t - end_t) < std::abs(span.t - end_t)) span = r;
  ASSERT_LT(std::abs(span.t - end_t), 0.6);
  const double heading_error = std::remainder(a["yaw_deg"].get<double>() * kDeg - span.attitude.yaw, 2.0 * std::numbers::pi) / kDeg;
  const double pitch_error = a["pitch_deg"].get<double>() - span.attitude.pitch / kDeg;
  const double roll_error = a["roll_deg"].get<double>() - span.attitude.roll / kDeg;
  const double sigma_heading = a["sigma_enu_deg"][2].get<double>();
  const double sigma_tilt = std::max(a["sigma_enu_deg"][0].get<double>(), a["sigma_enu_deg"][1].get<double>());
  EXPECT_LT(std::abs(heading_error), 3.0 * sigma_heading);
  EXPECT_LT(std::abs(pitch_error), 3.0 * sigma_tilt);
  EXPECT_LT(std::abs(roll_error), 3.0 * sigma_tilt);
  EXPECT_LT(sigma_heading, 5.0);  // a tactical-grade gyro finds North to a few degrees at 44 deg N
  RecordProperty("heading_error_deg", std::to_string(heading_error));
  RecordProperty("sigma_heading_deg", std::to_string(sigma_heading));
  RecordProperty("pitch_error_deg", std::to_string(pitch_error));
  RecordProperty("roll_error_deg", std::to_string(roll_error));
  RecordProperty("sigma_tilt_deg", std::to_string(sigma_tilt));

  // Without its data sheet the drive is taken for the paper's navigation-grade unit: the biases the
  // alignment finds are beyond that unit's, and it says so rather than trusting a sigma of 0.05 deg.
  const fs::path unspecified = scratch.path() / "unspecified";
  ASSERT_EQ(run_ldvrig("-q import matlab " + (kKingston / "mapping.toml").string() + " --out " + unspecified.string(), scratch.path()).exit_code, 0);
  const Result refused = run_ldvrig("-q ins " + unspecified.string() + " --out " + (scratch.path() / "x.json").string(), scratch.path());
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.err, HasSubstr("(10 times the specification's)"));
}
