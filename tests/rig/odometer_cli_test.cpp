// The odometer through the program: calibrate it, dead-reckon and navigate with it, on a drive
// with an LDV beside it and on one without; and the wrong sensor's calibration or options refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "../nav/test_util.hpp"
#include "cli_helpers.hpp"

using ::testing::HasSubstr;
using namespace ldvrig::test;

namespace {

// One short drive (its odometer 2 % fast, misaligned by the LDV's phi_mz) and its odometer's
// calibration, shared by the tests of this suite.
class OdometerCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    Result r = run_ldvrig("-q sim-drive --scenario short --seed 3 --out " + drive().string(), dir_->path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = run_ldvrig("-q calibrate " + drive().string() + " --velocity-sensor odometer --out " + calib().string(), dir_->path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::filesystem::path drive() { return dir_->path() / "drive"; }
  static std::filesystem::path calib() { return dir_->path() / "odo.json"; }
  // A copy of the drive without its LDV: a car with only its wheel speed.
  std::filesystem::path drive_without_ldv() const {
    const auto d = scratch_.path() / "no-ldv";
    std::filesystem::copy(drive(), d);
    std::filesystem::remove(d / "ldv.csv");
    return d;
  }
  TempDir scratch_;
  static TempDir* dir_;
};
TempDir* OdometerCli::dir_ = nullptr;

}  // namespace

TEST_F(OdometerCli, CalibrateEstimatesTheOdometersScaleAndMisalignmentsWithinTheirSigmas) {
  const nlohmann::json j = json_at(calib());
  const nlohmann::json truth = json_at(drive() / "drive.json")["truth"]["odometer"];
  EXPECT_EQ(j["sensor"], "odometer");
  EXPECT_EQ(j["format"], "ldvrig-calibration");
  EXPECT_FALSE(j.contains("phi_mz_deg"));  // no LDV's angles in an odometer's calibration
  EXPECT_EQ(j["options"]["velocity_sensor"], "odometer");
  const nlohmann::json& o = j["odometer"];
  for (const char* k : {"scale", "pitch_misalignment_deg", "heading_misalignment_deg"}) {
    const double sigma = o["sigma_" + std::string(k)].get<double>();
    EXPECT_GT(sigma, 0.0) << k;
    EXPECT_NEAR(o[k].get<double>(), truth[k].get<double>(), 3.5 * sigma) << k;
  }
  EXPECT_NEAR(o["scale"].get<double>(), 0.02, 0.001);
  EXPECT_THAT(slurp(dir_->path() / "odo_convergence.csv"), ::testing::StartsWith("t,scale,pitch_misalignment_deg,heading_misalignment_deg,"));
  EXPECT_TRUE(j["provenance"]["dut_serial"].is_null());  // the serial is the LDV's
}

TEST_F(OdometerCli, DrAndNavigateGoByTheCalibratedOdometer) {
  const auto dr_cal = scratch_.path() / "dr.json", dr_nominal = scratch_.path() / "dr_nominal.json";
  Result r = run_ldvrig("-q dr " + drive().string() + " --calib " + calib().string() + " --out " + dr_cal.string(), scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_ldvrig("-q dr " + drive().string() + " --velocity-sensor odometer --out " + dr_nominal.string(), scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json cal = json_at(dr_cal), nominal = json_at(dr_nominal);
  EXPECT_EQ(cal["velocity_sensor"], "odometer");  // the calibration's sensor, not the drive's LDV
  EXPECT_THAT(cal["odometer"]["source"].get<std::string>(), HasSubstr("odo.json"));
  EXPECT_EQ(nominal["odometer"]["source"], "nominal: no scale error, no misalignment");
  EXPECT_GT(cal["odometer_samples"].get<int>(), 6000);
  // 2 % of scale is 2 % of the displacement (43 m on this loop); calibrated, what is left is the alignment's heading.
  EXPECT_GT(nominal["max_horizontal_error_truth_m"].get<double>(), 20.0);
  EXPECT_LT(cal["max_horizontal_error_truth_m"].get<double>(), 0.1 * nominal["max_horizontal_error_truth_m"].get<double>());

  const auto nav = scratch_.path() / "nav.json";
  r = run_ldvrig("-q navigate " + drive().string() + " --calib " + calib().string() + " --outage 300:120 --out " + nav.string(),
                 scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json n = json_at(nav);
  EXPECT_EQ(n["velocity_sensor"], "odometer");
  EXPECT_THAT(n["solution"].get<std::string>(), HasSubstr("DGPS/INS/odometer"));
  ASSERT_EQ(n["outages"].size(), 1u);
  EXPECT_GT(n["outages"][0]["distance_m"].get<double>(), 500.0);
  EXPECT_LT(n["outages"][0]["error_pct_distance"].get<double>(), 1.0);
}

TEST_F(OdometerCli, ADriveWithoutAnLdvIsNavigatedWithItsOdometer) {
  const auto d = drive_without_ldv();
  const auto out = scratch_.path() / "dr.json";
  Result r = run_ldvrig("-q dr " + d.string() + " --out " + out.string(), scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json_at(out)["velocity_sensor"], "odometer");
  r = run_ldvrig("-q navigate " + d.string() + " --out " + (scratch_.path() / "nav.json").string(), scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json_at(scratch_.path() / "nav.json")["velocity_sensor"], "odometer");
  // Asked for the LDV it does not have: the file is named, and the way out.
  r = run_ldvrig("-q dr " + d.string() + " --velocity-sensor ldv --out " + out.string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr((d / "ldv.csv").string() + ": no such file"));
  EXPECT_THAT(r.err, HasSubstr("--velocity-sensor odometer"));
  r = run_ldvrig("-q calibrate " + d.string() + " --out " + (scratch_.path() / "c.json").string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
}

TEST_F(OdometerCli, TheWrongSensorsCalibrationOrOptionsAreRefused) {
  // The odometer's calibration is not the LDV's, nor the LDV's the odometer's.
  Result r = run_ldvrig("-q dr " + drive().string() + " --calib " + calib().string() + " --velocity-sensor ldv --out x.json", scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("the calibration of the odometer (key 'sensor'), not of the ldv"));
  const auto ldv_calib = scratch_.path() / "ldv.json";
  std::ofstream(ldv_calib) << R"({"phi_mz_deg": -0.28691, "dtheta1_deg": -1.21587, "dtheta2_deg": 0.01007})";
  r = run_ldvrig("-q navigate " + drive().string() + " --calib " + ldv_calib.string() + " --velocity-sensor odometer --out x.json",
                 scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("the calibration of the ldv (key 'sensor'), not of the odometer"));
  // An LDV calibration's options mean nothing for the odometer.
  for (const char* option : {"--scale", "--lever-arm", "--delay", "--serial LDV-1"}) {
    r = run_ldvrig("-q calibrate " + drive().string() + " --velocity-sensor odometer " + option + " --out x.json", scratch_.path());
    EXPECT_EQ(r.exit_code, 2) << option;
    EXPECT_THAT(r.err, HasSubstr("is an LDV calibration's option, and --velocity-sensor is odometer")) << option;
  }
  r = run_ldvrig("-q calibrate " + drive().string() + " --velocity-sensor wheel --out x.json", scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--velocity-sensor"));
  // An odometer's calibration whose numbers are out of range or whose sensor is unknown.
  nlohmann::json bad = json_at(calib());
  bad["odometer"]["scale"] = 0.5;
  std::ofstream(scratch_.path() / "bad.json") << bad.dump();
  r = run_ldvrig("-q dr " + drive().string() + " --calib " + (scratch_.path() / "bad.json").string() + " --out x.json", scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("odometer.scale"));
  bad = json_at(calib());
  bad["sensor"] = "wheel";
  std::ofstream(scratch_.path() / "bad.json", std::ios::trunc) << bad.dump();
  r = run_ldvrig("-q dr " + drive().string() + " --calib " + (scratch_.path() / "bad.json").string() + " --out x.json", scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("key 'sensor' is \"wheel\""));
  EXPECT_FALSE(std::filesystem::exists(scratch_.path() / "x.json"));
}
