// End-to-end runs of the ldvrig program: what a user types, what it prints, what it writes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include <signal.h>

#include <chrono>
#include <functional>
#include <numbers>
#include <thread>

#include "../nav/test_util.hpp"
#include "cli_helpers.hpp"
#include "junit_check.hpp"
#include "pty_pair.hpp"
#include "ldvrig/fixtures/sim_belt.hpp"
#include "ldvrig/fixtures/sim_stage.hpp"
#include "ldvrig/rig/bench/station_config.hpp"
#include "ldvrig/rig/registers/register_map.hpp"

using ::testing::HasSubstr;
using namespace ldvrig::test;

namespace {

// One short error-free drive shared by the tests of this suite.
class Cli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ldvrig::test::TempDir();
    const Result r = run_ldvrig("-q sim-drive --scenario short --seed 3 --out " + drive().string(), dir_->path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::filesystem::path drive() { return dir_->path() / "drive"; }
  ldvrig::test::TempDir scratch_;
  static ldvrig::test::TempDir* dir_;
};
ldvrig::test::TempDir* Cli::dir_ = nullptr;

}  // namespace

TEST_F(Cli, HelpListsEverySubcommandAndWhatItWrites) {
  const Result r = run_ldvrig("--help", scratch_.path());
  EXPECT_EQ(r.exit_code, 0);
  for (const char* cmd : {"sim-drive", "ins", "dr", "paper"}) EXPECT_THAT(r.out, HasSubstr(cmd));
  const Result dr = run_ldvrig("dr --help", scratch_.path());
  EXPECT_EQ(dr.exit_code, 0);
  EXPECT_THAT(dr.out, HasSubstr("max_altitude_error_m"));
  EXPECT_THAT(dr.out, HasSubstr("--calib"));
  EXPECT_THAT(r.out, HasSubstr("Usage: ldvrig [OPTIONS] SUBCOMMAND"));  // the usage lines name the program
  EXPECT_THAT(dr.out, HasSubstr("Usage: ldvrig dr [OPTIONS]"));
}

// A slip of the keyboard is answered with the nearest right name, at every level of the command.
TEST_F(Cli, AMisspeltSubcommandOrOptionIsAnsweredWithTheNearestRightOne) {
  for (const auto& [args, hint] : std::vector<std::pair<std::string, std::string>>{
           {"fta", "ldvrig: fta: did you mean fat?"},
           {"results verfy", "ldvrig: verfy: did you mean verify?"},
           {"stage mvoe --sim", "ldvrig: mvoe: did you mean move?"},
           {"fat --sim --ouut x", "ldvrig: --ouut: did you mean --out?"},
           {"dr " + drive().string() + " --imu-bias --out x.json", "ldvrig: --imu-bias: did you mean --imu-biases?"}}) {
    const Result r = run_ldvrig(args, scratch_.path());
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_THAT(r.err, HasSubstr(hint)) << args;
  }
  const Result far = run_ldvrig("xyzzy", scratch_.path());
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_THAT(far.err, ::testing::Not(HasSubstr("did you mean")));  // nothing near: no guess
}

TEST_F(Cli, SimDriveWritesTheDriveFormatWithInjectedTruth) {
  const Result r = run_ldvrig("-q sim-drive --scenario short --seed 9 --ldv-phi-mz-deg 0.8 --ldv-dtheta1-deg 0.5 "
                          "--ldv-dtheta2-deg -0.9 --out " + (scratch_.path() / "d").string(), scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"imu.csv", "ldv.csv", "gnss.csv", "truth.csv", "drive.json"})
    EXPECT_TRUE(std::filesystem::exists(scratch_.path() / "d" / f)) << f;
  const nlohmann::json j = json_at(scratch_.path() / "d" / "drive.json");
  EXPECT_DOUBLE_EQ(j["truth"]["ldv"]["phi_mz_deg"].get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(j["truth"]["ldv"]["dtheta1_deg"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["truth"]["ldv"]["dtheta2_deg"].get<double>(), -0.9);
  EXPECT_EQ(j["generator"]["seed"].get<int>(), 9);
  EXPECT_THAT(slurp(scratch_.path() / "d" / "imu.csv"), ::testing::StartsWith("t,dtheta_x,dtheta_y,dtheta_z,dv_x,dv_y,dv_z\n"));
}

TEST_F(Cli, SameSeedSameDrive) {
  for (const char* name : {"a", "b"})
    ASSERT_EQ(run_ldvrig(std::string("-q sim-drive --scenario short --seed 5 --out ") + (scratch_.path() / name).string(),
                     scratch_.path()).exit_code, 0);
  EXPECT_EQ(slurp(scratch_.path() / "a" / "imu.csv"), slurp(scratch_.path() / "b" / "imu.csv"));
  EXPECT_EQ(slurp(scratch_.path() / "a" / "ldv.csv"), slurp(scratch_.path() / "b" / "ldv.csv"));
}

TEST_F(Cli, InsAndDrWriteTheirKeysAndSeries) {
  const auto ins = scratch_.path() / "ins.json";
  Result r = run_ldvrig("-q ins " + drive().string() + " --out " + ins.string(), scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j = json_at(ins);
  for (const char* k : {"max_horizontal_error_m", "max_horizontal_error_truth_m"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_TRUE(std::filesystem::exists(scratch_.path() / "ins_errors.csv"));

  const auto dr = scratch_.path() / "dr.json";
  r = run_ldvrig("-q dr " + drive().string() + " --out " + dr.string(), scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = json_at(dr);
  for (const char* k : {"max_horizontal_error_m", "max_altitude_error_m", "distance_m", "max_horizontal_error_truth_m",
                        "max_altitude_error_truth_m", "distance_truth_m"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_THAT(slurp(scratch_.path() / "dr_errors.csv"), ::testing::StartsWith("t,east_dgps_m,"));
}

TEST_F(Cli, DrWithTheTrueParametersBeatsTheDesignValues) {
  // The seed-3 short drive carries the paper's LDV errors: design values drift, truth does not.
  const auto calib = scratch_.path() / "calib.json";
  std::ofstream(calib) << R"({"phi_mz_deg": -0.28691, "dtheta1_deg": -1.21587, "dtheta2_deg": 0.01007})";
  ASSERT_EQ(run_ldvrig("-q dr " + drive().string() + " --out " + (scratch_.path() / "design.json").string(), scratch_.path()).exit_code, 0);
  ASSERT_EQ(run_ldvrig("-q dr " + drive().string() + " --calib " + calib.string() + " --out " + (scratch_.path() / "true.json").string(),
                   scratch_.path()).exit_code, 0);
  const nlohmann::json design = json_at(scratch_.path() / "design.json"), truth = json_at(scratch_.path() / "true.json");
  // About 1 % of the 5.1 km driven goes into height with the design values (the paper's Fig. 7b).
  EXPECT_GT(design["max_altitude_error_truth_m"].get<double>(), 30.0);
  EXPECT_LT(truth["max_altitude_error_truth_m"].get<double>(), 0.5);
  EXPECT_LT(truth["max_horizontal_error_truth_m"].get<double>(), 2.0);
}

TEST_F(Cli, BadInputEndsWithExitCode2AndSaysWhatToFix) {
  // A truncated drive: the IMU file cut mid-line, after the third field of a line half-way down
  // (cut at a byte count, it would fall wherever the simulator's digits put it).
  const auto bad = scratch_.path() / "bad";
  std::filesystem::copy(drive(), bad);
  const std::string imu = slurp(bad / "imu.csv");
  std::size_t cut = imu.find('\n', imu.size() / 2);
  for (int field = 0; field < 3; ++field) cut = imu.find(',', cut + 1);
  std::ofstream(bad / "imu.csv", std::ios::trunc) << imu.substr(0, cut);
  Result r = run_ldvrig("-q dr " + bad.string() + " --out " + (scratch_.path() / "x.json").string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("imu.csv:"));
  EXPECT_THAT(r.err, HasSubstr("expected 7 fields, found 3 (truncated line?)"));

  const auto calib = scratch_.path() / "calib.json";
  std::ofstream(calib) << R"({"phi_mz_deg": 0.1, "dtheta1_deg": "x"})";
  r = run_ldvrig("-q dr " + drive().string() + " --calib " + calib.string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("calib.json: key 'dtheta1_deg' must be a finite number"));

  r = run_ldvrig("sim-drive --scenario nowhere --out x", scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("nowhere"));

  r = run_ldvrig("-q sim-drive --scenario short --gnss-outage 12 --out " + (scratch_.path() / "y").string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("expected START_S:DURATION_S"));

  r = run_ldvrig("ins /no/such/drive", scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("/no/such/drive"));

  // A number that is no number, or out of its range, is refused by its option's name before any
  // work: nan passes CLI11's own range checks (no comparison with nan is true).
  const std::string out = " --out " + (scratch_.path() / "z").string();
  for (const std::string option : {"--gnss-antenna-m nan,0,0", "--no-slip-point-m 0,inf,0", "--ldv-lever-arm-m 0,0,11", "--lat-deg nan",
                                   "--ldv-dtheta1-deg nan", "--gnss-outlier-fraction nan", "--imu-substep-hz inf"}) {
    r = run_ldvrig("-q sim-drive --scenario short " + option + out, scratch_.path());
    EXPECT_EQ(r.exit_code, 2) << option;
    EXPECT_THAT(r.err, HasSubstr(option.substr(0, option.find(' ')) + ": Value ")) << option;
    EXPECT_THAT(r.err, HasSubstr("is not a finite number")) << option;
  }
  r = run_ldvrig("-q sim-drive --scenario short --gnss-time-offset-s 0.02" + out, scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--gnss-time-offset-s 0.02 is not within one IMU interval (0.01 s at 100 Hz)"));
  r = run_ldvrig("-q sim-drive --scenario short --imu-substep-hz 50" + out, scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--imu-substep-hz 50 is below the IMU's rate of 100 Hz"));
  EXPECT_FALSE(std::filesystem::exists(scratch_.path() / "z"));
  r = run_ldvrig("-q calibrate " + drive().string() + " --gnss-latency-s nan --out " + (scratch_.path() / "c.json").string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--gnss-latency-s: Value nan is not a finite number from 0 to 1"));
  r = run_ldvrig("stage jog --sim --axis tilt --deg nan", scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--deg: Value nan is not a finite number from -5 to 5"));
}

TEST_F(Cli, CalibrateWritesTheKeysAndTheConvergenceSeries) {
  const auto calib = scratch_.path() / "calib.json";
  const Result r = run_ldvrig("-q calibrate " + drive().string() + " --out " + calib.string(), scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = json_at(calib);
  for (const char* k : {"phi_mz_deg", "dtheta1_deg", "dtheta2_deg", "sigma_phi_mz_deg", "sigma_dtheta1_deg",
                        "sigma_dtheta2_deg", "gyro_bias_deg_h", "accel_bias_ug", "options", "rejected_fixes", "warnings"})
    EXPECT_TRUE(j.contains(k)) << k;
  // The drive carries the paper's values; a 10-minute drive gets them to a few thousandths of a degree.
  EXPECT_NEAR(j["phi_mz_deg"].get<double>(), -0.28691, 3.0 * j["sigma_phi_mz_deg"].get<double>());
  EXPECT_NEAR(j["dtheta1_deg"].get<double>(), -1.21587, 3.0 * j["sigma_dtheta1_deg"].get<double>());
  EXPECT_THAT(slurp(scratch_.path() / "calib_convergence.csv"), ::testing::StartsWith("t,phi_mz_deg,dtheta1_deg,"));
  // With the smoother the forward filter's estimate is kept beside the smoothed one.
  const Result s = run_ldvrig("-q calibrate " + drive().string() + " --smoother --out " + (scratch_.path() / "s.json").string(),
                              scratch_.path());
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_TRUE(json_at(scratch_.path() / "s.json").contains("forward_filter"));
  // And dr reads it.
  const Result dr = run_ldvrig("-q dr " + drive().string() + " --calib " + calib.string() + " --out " +
                               (scratch_.path() / "dr.json").string(), scratch_.path());
  EXPECT_EQ(dr.exit_code, 0) << dr.err;
  EXPECT_EQ(json_at(scratch_.path() / "dr.json")["imu_biases"], "none: the alignment's own estimates");
  // The LDV's rate, at which the track integrates the probes' noise, is the drive's own.
  EXPECT_EQ(j["options"]["ldv_rate_hz"], json_at(drive() / "drive.json")["rates_hz"]["ldv"]);
  const auto other = scratch_.path() / "at-50-hz";
  std::filesystem::copy(drive(), other);
  nlohmann::json info = json_at(other / "drive.json");
  info["rates_hz"]["ldv"] = 50.0;
  std::ofstream(other / "drive.json", std::ios::trunc) << info.dump(2);
  info["ldv"]["serial"] = "LDV-0042";  // and the LDV that recorded it
  std::ofstream(other / "drive.json", std::ios::trunc) << info.dump(2);
  const Result at50 = run_ldvrig("-q calibrate " + other.string() + " --out " + (scratch_.path() / "c50.json").string(), scratch_.path());
  ASSERT_EQ(at50.exit_code, 0) << at50.err;
  EXPECT_EQ(json_at(scratch_.path() / "c50.json")["options"]["ldv_rate_hz"], 50.0);
  // Whose calibration it is: drive.json's ldv.serial, else --serial, else none (and the user is told).
  EXPECT_EQ(json_at(scratch_.path() / "c50.json")["provenance"]["dut_serial"], "LDV-0042");
  EXPECT_TRUE(j["provenance"]["dut_serial"].is_null());
  EXPECT_THAT(r.out, HasSubstr(calib.string() + " names no LDV (give --serial, or ldv.serial in drive.json)"));
  const Result named = run_ldvrig("-q calibrate " + drive().string() + " --serial LDV-0007 --out " + (scratch_.path() / "n.json").string(),
                                  scratch_.path());
  ASSERT_EQ(named.exit_code, 0) << named.err;
  EXPECT_EQ(json_at(scratch_.path() / "n.json")["provenance"]["dut_serial"], "LDV-0007");
  const Result clash = run_ldvrig("-q calibrate " + other.string() + " --serial LDV-0007 --out " + (scratch_.path() / "x.json").string(),
                                  scratch_.path());
  EXPECT_EQ(clash.exit_code, 2);
  EXPECT_THAT(clash.err, HasSubstr("--serial LDV-0007: " + (other / "drive.json").string() + " says the drive was recorded by LDV LDV-0042"));
  EXPECT_FALSE(std::filesystem::exists(scratch_.path() / "x.json"));
  const Result spaced = run_ldvrig("-q calibrate " + drive().string() + " --serial 'LDV 7' --out x.json", scratch_.path());
  EXPECT_EQ(spaced.exit_code, 2);
  EXPECT_THAT(spaced.err, HasSubstr("must be 1..16 printable ASCII characters without spaces"));
}

TEST_F(Cli, NavigateBridgesAnOutageAndScoresIt) {
  const auto calib = scratch_.path() / "calib.json";
  std::ofstream(calib) << R"({"phi_mz_deg": -0.28691, "dtheta1_deg": -1.21587, "dtheta2_deg": 0.01007})";
  const auto out = scratch_.path() / "nav.json";
  const Result r = run_ldvrig("-q navigate " + drive().string() + " --calib " + calib.string() + " --outage 300:120 --out " + out.string(),
                              scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("outage 300 s + 120 s"));
  const nlohmann::json j = json_at(out);
  ASSERT_EQ(j["outages"].size(), 1u);
  const nlohmann::json& o = j["outages"][0];
  for (const char* k : {"start_s", "duration_s", "distance_m", "max_horizontal_error_m", "max_altitude_error_m", "error_pct_distance"})
    EXPECT_TRUE(o.contains(k)) << k;
  EXPECT_EQ(o["against"], "truth");
  EXPECT_GT(o["distance_m"].get<double>(), 500.0);
  EXPECT_LT(o["max_horizontal_error_m"].get<double>(), 1.0);
  EXPECT_THAT(j["ldv"]["source"].get<std::string>(), HasSubstr("calib.json"));
  EXPECT_TRUE(std::filesystem::exists(scratch_.path() / "nav_errors.csv"));

  // An outage must be a time and a duration of the drive after its alignment.
  Result e = run_ldvrig("-q navigate " + drive().string() + " --outage 300", scratch_.path());
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_THAT(e.err, HasSubstr("--outage '300': expected START_S:DURATION_S"));
  e = run_ldvrig("-q navigate " + drive().string() + " --outage 10:60", scratch_.path());
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_THAT(e.err, HasSubstr("starts in the static period (the first 120 s, the alignment's, to t = 120 s)"));
  // On a logger's clock (a GPS week's seconds) the static period is the drive's first 120 s there.
  const auto moved = scratch_.path() / "week-clock";
  std::filesystem::create_directories(moved);
  ldvrig::test::copy_with_clock_moved(drive(), moved, 345600.0);
  e = run_ldvrig("-q navigate " + moved.string() + " --outage 345610:60", scratch_.path());
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_THAT(e.err, HasSubstr("starts in the static period (the first 120 s, the alignment's, to t = 345720 s)"));
}

TEST_F(Cli, DrTakesTheCalibratedImuBiasesOutWhenAsked) {
  const auto calib = scratch_.path() / "calib.json";
  ASSERT_EQ(run_ldvrig("-q calibrate " + drive().string() + " --out " + calib.string(), scratch_.path()).exit_code, 0);
  const auto out = scratch_.path() / "dr.json";
  const Result r = run_ldvrig("-q dr " + drive().string() + " --calib " + calib.string() + " --imu-biases --out " + out.string(),
                              scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json used = json_at(out)["imu_biases"], estimated = json_at(calib)["gyro_bias_deg_h"];
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(used["gyro_bias_deg_h"][k].get<double>(), estimated[k].get<double>(), 1e-9);
  EXPECT_THAT(used["source"].get<std::string>(), HasSubstr("calib.json"));

  // The biases come from a calibration: without --calib, or from a file without them, nothing runs.
  Result e = run_ldvrig("-q dr " + drive().string() + " --imu-biases", scratch_.path());
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_THAT(e.err, HasSubstr("--calib"));
  const auto bare = scratch_.path() / "bare.json";
  std::ofstream(bare) << R"({"phi_mz_deg": -0.28691, "dtheta1_deg": -1.21587, "dtheta2_deg": 0.01007, "gyro_bias_deg_h": [0.003, 1e9, 0]})";
  e = run_ldvrig("-q dr " + drive().string() + " --calib " + bare.string() + " --imu-biases", scratch_.path());
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_THAT(e.err, HasSubstr("bare.json: key 'gyro_bias_deg_h' has 1000000000.0: each must be -100 .. 100 deg/h"));
}

// drive.json's imu is the IMU's data sheet: a tactical-grade unit (1 deg/h, 300 ug, 0.1 deg/sqrt(h))
// aligns with its own priors, its heading within three of its sigmas; without the sheet the
// paper's navigation-grade unit is assumed, said, and its bias check refuses the gyros.
TEST_F(Cli, TheImuOfDriveJsonIsTheOneTheAlignmentAssumes) {
  const auto drive = scratch_.path() / "tactical";
  ASSERT_EQ(run_ldvrig("-q sim-drive --scenario short --seed 3 --gyro-bias-deg-h 1 --accel-bias-ug 300 --arw-deg-rth 0.1 "
                       "--vrw-ug-rthz 50 --out " + drive.string(), scratch_.path()).exit_code, 0);
  nlohmann::json info = json_at(drive / "drive.json");
  EXPECT_EQ(info["imu"]["gyro_bias_deg_h"], 1.0);
  Result r = run_ldvrig("-q ins " + drive.string() + " --out " + (scratch_.path() / "t.json").string(), scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("NOTE: drive.json gives no imu")));
  const nlohmann::json a = json_at(scratch_.path() / "t.json")["alignment"];
  const double yaw_error = a["yaw_deg"].get<double>() - info["truth"]["route"]["initial_yaw_deg"].get<double>();
  EXPECT_LT(std::abs(yaw_error), 3.0 * a["sigma_enu_deg"][2].get<double>());
  EXPECT_GT(a["sigma_enu_deg"][2].get<double>(), 0.5);  // a tactical gyro's gyrocompassing in 2 minutes

  info.erase("imu");
  std::ofstream(drive / "drive.json") << info.dump(2);
  r = run_ldvrig("-q ins " + drive.string() + " --out " + (scratch_.path() / "u.json").string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("NOTE: drive.json gives no imu specification"));
  EXPECT_THAT(r.err, HasSubstr("(10 times the specification's)"));
}

TEST_F(Cli, CalibrateWarnsWhenTheDriveHasNoManeuvers) {
  const auto straight = scratch_.path() / "straight";
  ASSERT_EQ(run_ldvrig("-q sim-drive --scenario straight --seed 2 --out " + straight.string(), scratch_.path()).exit_code, 0);
  const Result r = run_ldvrig("-q calibrate " + straight.string() + " --out " + (scratch_.path() / "c.json").string(),
                              scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Without turns the INS's tilt and its accelerometer biases stay one: the vertical speed, and
  // with it dtheta_1 - dtheta_2, is known no better than the biases' prior.
  EXPECT_THAT(r.err, HasSubstr("WARNING: dtheta1 not calibrated"));
  EXPECT_THAT(r.err, HasSubstr("turned 0 deg"));
  const nlohmann::json j = json_at(scratch_.path() / "c.json");
  EXPECT_FALSE(j["calibrated"].get<bool>());
}

TEST_F(Cli, CalibrateRefusesBadDrivesWithExitCode2) {
  const auto bad = scratch_.path() / "bad";
  std::filesystem::copy(drive(), bad);
  std::string ldv = slurp(bad / "ldv.csv");
  ldv.replace(ldv.find("\n", ldv.size() / 2) + 1, 0, "1.0e9,nan,1,1\n");
  std::ofstream(bad / "ldv.csv", std::ios::trunc) << ldv;
  Result r = run_ldvrig("-q calibrate " + bad.string() + " --out " + (scratch_.path() / "c.json").string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("ldv.csv:"));
  EXPECT_THAT(r.err, HasSubstr("column 'v1': not a finite number"));

  std::filesystem::copy_file(drive() / "ldv.csv", bad / "ldv.csv", std::filesystem::copy_options::overwrite_existing);
  std::string gnss = slurp(bad / "gnss.csv");
  const std::size_t line3 = gnss.find('\n', gnss.find('\n') + 1) + 1;
  gnss.insert(line3, "0,28.2,112.9,50,0.1,0.1,0.02\n");  // time going backwards
  std::ofstream(bad / "gnss.csv", std::ios::trunc) << gnss;
  r = run_ldvrig("-q calibrate " + bad.string() + " --out " + (scratch_.path() / "c.json").string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("gnss.csv:3: time goes backwards or repeats"));
}

namespace {
// A station file whose stage and belt are simulated devices started by the test.
struct StationOnLoopback {
  ldvrig::fixtures::SimStage stage{std::filesystem::path(LDVRIG_FIXTURE_MAPS_DIR) / "sim-stage.toml",
                                   ldvrig::fixtures::ModbusServer::tcp()};
  ldvrig::fixtures::SimBelt belt{std::filesystem::path(LDVRIG_FIXTURE_MAPS_DIR) / "sim-belt.toml",
                                 ldvrig::fixtures::ModbusServer::tcp()};
  std::filesystem::path write(const std::filesystem::path& dir) {
    const auto f = dir / "station.toml";
    const std::string maps = LDVRIG_FIXTURE_MAPS_DIR;
    std::ofstream(f) << "[station]\nid = \"test\"\n"
                     << "[stage]\ntransport = \"tcp\"\nhost = \"127.0.0.1\"\nport = " << stage.server().port()
                     << "\nmap = \"" << maps << "/sim-stage.toml\"\n"
                     << "[belt]\ntransport = \"tcp\"\nhost = \"127.0.0.1\"\nport = " << belt.server().port()
                     << "\nmap = \"" << maps << "/sim-belt.toml\"\n"
                     << "[limits]\ntilt_deg = [-15, 15]\nrotation_deg = [-30, 30]\naxis_max_speed_deg_s = 20\n"
                     << "axis_max_acceleration_deg_s2 = 80\nbelt_max_speed_mps = 2\n";
    return f;
  }
};
}  // namespace

// A record is signed: on a real bench the run names its operator, or the station says the login
// does; nothing opens before (no database, no LDV, no bench).
TEST_F(Cli, ARunOnARealBenchNeedsANamedOperator) {
  StationOnLoopback bench;
  const auto station = bench.write(scratch_.path());
  const std::string args = " --station " + station.string() + " --db " + (scratch_.path() / "r.db").string() + " --out ";
  Result r = run_ldvrig("-q fat" + args + (scratch_.path() / "a").string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("a run on a real bench is signed by its operator: give --operator NAME"));
  EXPECT_FALSE(std::filesystem::exists(scratch_.path() / "r.db"));
  r = run_ldvrig("-q fat --operator ''" + args + (scratch_.path() / "b").string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--operator: the operator must be 1..64 characters"));
  // Named, or the station's policy: the run goes on to look for its LDV (there is none here).
  r = run_ldvrig("-q fat --operator 'Ann Operator'" + args + (scratch_.path() / "c").string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("no LDV (USB 1209:0001)"));
  std::string text = slurp(station);
  text.replace(text.find("id = \"test\"\n"), 12, "id = \"test\"\noperator_policy = \"login\"\n");
  std::ofstream(station, std::ios::trunc) << text;
  r = run_ldvrig("-q fat" + args + (scratch_.path() / "d").string(), scratch_.path(), "USER=ann ");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("no LDV (USB 1209:0001)"));
  text.replace(text.find("\"login\""), 7, "\"logni\"");
  std::ofstream(station, std::ios::trunc) << text;
  r = run_ldvrig("-q fat" + args + (scratch_.path() / "e").string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("station.operator_policy: must be \"named\" (each run names its operator) or \"login\""));
  EXPECT_THAT(r.err, HasSubstr("did you mean login?"));
}

TEST_F(Cli, StageAndBeltAgainstAStationFile) {
  StationOnLoopback bench;
  const std::string station = " --station " + bench.write(scratch_.path()).string();
  Result r = run_ldvrig("stage home" + station, scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_ldvrig("stage move --tilt-deg 7.5 --rot-deg -3 --json" + station, scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["tilt"]["position_deg"].get<double>(), 7.5, 0.001);
  EXPECT_NEAR(j["rotation"]["position_deg"].get<double>(), -3.0, 0.001);
  EXPECT_TRUE(j["tilt"]["in_position"].get<bool>());
  EXPECT_NEAR(bench.stage.true_position("tilt"), 7.5 * std::numbers::pi / 180.0, 2e-5);

  // The belt runs while watched, and never outlives the command: held --seconds, then stopped.
  r = run_ldvrig("belt run --speed-mps 1.2 --seconds 0.3" + station, scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::ContainsRegex("encoder +\\+1\\.(19|20)[0-9]* m/s +running"));
  EXPECT_THAT(r.out, ::testing::ContainsRegex("encoder +[+-]0\\.00[0-9]* m/s +stopped"));
  EXPECT_NEAR(bench.belt.surface_speed(), 0.0, 0.01);
  r = run_ldvrig("belt stop --json" + station, scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(r.out)["running"].get<bool>());
}

TEST_F(Cli, SoftLimitsRefuseOnTheCommandLineAndSendNothing) {
  StationOnLoopback bench;
  const std::string station = " --station " + bench.write(scratch_.path()).string();
  const std::uint64_t stage_before = bench.stage.server().requests(), belt_before = bench.belt.server().requests();
  Result r = run_ldvrig("stage move --tilt-deg 16 --rot-deg 0" + station, scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("tilt target 16.0000 deg is outside the soft limits [-15.0000, 15.0000] deg"));
  EXPECT_THAT(r.err, HasSubstr("limits.tilt_deg"));
  r = run_ldvrig("belt run --speed-mps -2.5" + station, scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("limits.belt_max_speed_mps"));
  EXPECT_EQ(bench.stage.server().requests(), stage_before);
  EXPECT_EQ(bench.belt.server().requests(), belt_before);
}

TEST_F(Cli, StageMoveOnTheSimulatedBench) {
  const Result r = run_ldvrig("stage move --sim --tilt-deg -4 --rot-deg 12 --json", scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["rotation"]["position_deg"].get<double>(), 12.0, 0.001);
  EXPECT_EQ(run_ldvrig("stage status", scratch_.path()).exit_code, 2);  // which bench?
}

TEST_F(Cli, SigintDuringABeltRunAbortsWithCode3AndStopsTheBelt) {
  StationOnLoopback bench;
  const std::string station = " --station " + bench.write(scratch_.path()).string();
  Spawned run("belt run --speed-mps 1.5" + station, scratch_.path());
  ASSERT_TRUE(eventually([&] { return bench.belt.surface_speed() > 0.3; }));  // it is running
  kill(run.pid, SIGINT);
  EXPECT_EQ(run.wait_exit(), 3);
  EXPECT_THAT(slurp(scratch_.path() / "bg-err.txt"), HasSubstr("aborted: interrupted by SIGINT"));
  const Result status = run_ldvrig("belt status --json" + station, scratch_.path());
  EXPECT_FALSE(nlohmann::json::parse(status.out)["running"].get<bool>());
}

TEST_F(Cli, SimBenchServesUntilSigterm) {
  const auto station = scratch_.path() / "sim.toml";
  Spawned bench("sim-bench --write-station " + station.string(), scratch_.path());
  ASSERT_TRUE(eventually([&] { return std::filesystem::exists(station) && slurp(scratch_.path() / "bg-out.txt").find("station:") != std::string::npos; }));
  EXPECT_THAT(slurp(scratch_.path() / "bg-out.txt"), HasSubstr("stage: tcp 127.0.0.1:"));
  EXPECT_TRUE(ldvrig::rig::StationConfig::load(station).simulated);  // its runs are marked, and left out of stats and sync
  const Result r = run_ldvrig("stage status --json --station " + station.string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  kill(bench.pid, SIGTERM);
  EXPECT_EQ(bench.wait_exit(), 0);
}

namespace {
// `ldvrig sim-bench --config` in the background, and the station file it wrote.
struct SimBenchProcess {
  SimBenchProcess(const std::string& config_text, const std::filesystem::path& scratch)
      : config(scratch / "sim-bench.toml"), station(scratch / "station.toml") {
    std::ofstream(config) << config_text;
    process = std::make_unique<Spawned>("sim-bench --config " + config.string() + " --write-station " + station.string(), scratch);
    ready = eventually([&] { return slurp(scratch / "bg-out.txt").find("station:") != std::string::npos; });
  }
  ~SimBenchProcess() {
    kill(process->pid, SIGTERM);
    process->wait_exit();
  }
  std::filesystem::path config, station;
  std::unique_ptr<Spawned> process;
  bool ready = false;
};
}  // namespace

// The issue's scenario: a status command beside a mover, then the mover killed. The status command
// wrote nothing, so the mover's watchdog still stands and brings the stage to rest; a second mover
// is refused naming the first.
TEST_F(Cli, OneMoverPerBenchAndAStatusCommandLeavesItsWatchdogArmed) {
  SimBenchProcess bench("", scratch_.path());
  ASSERT_TRUE(bench.ready) << slurp(scratch_.path() / "bg-err.txt");
  const std::string station = " --station " + bench.station.string();
  ASSERT_EQ(run_ldvrig("stage home" + station, scratch_.path()).exit_code, 0);
  const auto mover_out = scratch_.path() / "mover";
  std::filesystem::create_directories(mover_out);
  Spawned mover("stage move --tilt-deg 15 --rot-deg 0 --speed-deg-s 1" + station, mover_out);  // 15 s of travel
  ASSERT_TRUE(eventually([&] {
    const Result s = run_ldvrig("stage status --json" + station, scratch_.path());
    return s.exit_code == 0 && nlohmann::json::parse(s.out)["tilt"]["moving"].get<bool>();
  }));
  Result r = run_ldvrig("belt run --speed-mps 1" + station, scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("the bench is controlled by another session (pid " + std::to_string(mover.pid) + " ("));
  EXPECT_THAT(r.err, HasSubstr("stage move --tilt-deg 15"));
  r = run_ldvrig("belt status" + station, scratch_.path());  // read-only: no lock needed, nothing written
  EXPECT_EQ(r.exit_code, 0) << r.err;
  kill(mover.pid, SIGKILL);
  mover.wait_exit();
  // The stage's watchdog (4.6 s, the shortest for the written station's links) brakes the axis: it stops short of 15 deg with the watchdog's code.
  nlohmann::json tilt;
  EXPECT_TRUE(eventually([&] {
    const Result s = run_ldvrig("stage status --json" + station, scratch_.path());
    if (s.exit_code != 0) return false;
    tilt = nlohmann::json::parse(s.out)["tilt"];
    return !tilt["moving"].get<bool>() && tilt["fault_code"].get<int>() == 3;
  }));
  EXPECT_LT(tilt["position_deg"].get<double>(), 14.0);
  EXPECT_EQ(run_ldvrig("stage home" + station, scratch_.path()).exit_code, 0);  // the lock died with the mover
}

// A second controller that may wait (--wait-for-bench) queues: bench who lists the holder and it,
// one whose wait runs out exits 2 naming the holder, and the waiter gets the bench once the holder
// has ended (here by Ctrl-C).
TEST_F(Cli, ASecondControllerWaitsItsTurnAndBenchWhoShowsTheHolderAndTheQueue) {
  SimBenchProcess bench("", scratch_.path());
  ASSERT_TRUE(bench.ready) << slurp(scratch_.path() / "bg-err.txt");
  const std::string station = " --station " + bench.station.string();
  const auto mover_out = scratch_.path() / "mover", waiter_out = scratch_.path() / "waiter";
  std::filesystem::create_directories(mover_out);
  std::filesystem::create_directories(waiter_out);
  ASSERT_EQ(run_ldvrig("stage home" + station, scratch_.path()).exit_code, 0);
  Spawned mover("stage move --tilt-deg 15 --rot-deg 0 --speed-deg-s 1" + station, mover_out);  // 15 s of travel
  const auto who = [&] { return nlohmann::json::parse(run_ldvrig("bench who --json" + station, scratch_.path()).out); };
  ASSERT_TRUE(eventually([&] { return who()["holder"].is_object(); }));
  EXPECT_EQ(who()["holder"]["pid"], mover.pid);
  EXPECT_THAT(who()["holder"]["command"].get<std::string>(), HasSubstr("stage move --tilt-deg 15"));
  Result late = run_ldvrig("belt run --speed-mps 0.5 --seconds 0.5 --wait-for-bench 0.2s" + station, scratch_.path());
  EXPECT_EQ(late.exit_code, 2);
  EXPECT_THAT(late.err, HasSubstr("waited 0.2 s for the bench (--wait-for-bench), and it is still controlled by another session (pid " +
                                  std::to_string(mover.pid) + " ("));
  // The conformance suite on a station takes its bench too (no FAT may use the LDV meanwhile).
  const auto junit = scratch_.path() / "conformance.xml";
  Result suite = run_ldvrig("-q ldv conformance --sim --wait-for-bench 0.2s --junit " + junit.string() + station, scratch_.path());
  EXPECT_EQ(suite.exit_code, 2);
  EXPECT_THAT(suite.err, HasSubstr("still controlled by another session (pid " + std::to_string(mover.pid) + " ("));
  EXPECT_EQ(junit_schema_problems(junit), "");
  EXPECT_EQ(junit_xpath(junit, "/testsuite/@hostname"), "sim-bench");
  EXPECT_THAT(junit_xpath(junit, "//testcase/error/@message"), HasSubstr("waited 0.2 s for the bench"));
  Spawned waiter("belt run --speed-mps 0.5 --seconds 0.5 --wait-for-bench 10min" + station, waiter_out);
  ASSERT_TRUE(eventually([&] { return who()["queue"].size() == 1; }));
  EXPECT_EQ(who()["queue"][0]["pid"], waiter.pid);
  EXPECT_EQ(who()["queue"][0]["position"], 1);
  const Result text = run_ldvrig("bench who" + station, scratch_.path());
  EXPECT_THAT(text.out, HasSubstr("held by pid " + std::to_string(mover.pid) + " ("));
  EXPECT_THAT(text.out, HasSubstr("  1. pid " + std::to_string(waiter.pid) + " ("));
  EXPECT_THAT(run_ldvrig("belt run --speed-mps 0.5" + station, scratch_.path()).err, HasSubstr("promised to 1 session queued first"));
  kill(mover.pid, SIGINT);
  EXPECT_EQ(mover.wait_exit(), 3);
  EXPECT_EQ(waiter.wait_exit(), 0) << slurp(waiter_out / "bg-err.txt");
  EXPECT_THAT(slurp(waiter_out / "bg-err.txt"), HasSubstr("ldvrig: waiting for the bench (up to 600 s): it is controlled by another session"));
  EXPECT_THAT(slurp(waiter_out / "bg-err.txt"), HasSubstr("ldvrig: the bench is ours, after "));
  EXPECT_EQ(who()["holder"], nullptr);
  EXPECT_EQ(who()["queue"], nlohmann::json::array());
  // Read-only commands neither queue nor take the option.
  EXPECT_EQ(run_ldvrig("belt status --wait-for-bench 1s" + station, scratch_.path()).exit_code, 2);
  EXPECT_THAT(run_ldvrig("belt run --speed-mps 0.5 --wait-for-bench 5parsecs" + station, scratch_.path()).err, HasSubstr("not a duration"));
}

TEST_F(Cli, SimBenchInjectsTheConfiguredFaultAndTheMoveEndsWithItsCode) {
  SimBenchProcess bench("[[stage.faults]]\nkind = \"following_error\"\naxis = \"tilt\"\nafter_s = 0.3\n", scratch_.path());
  ASSERT_TRUE(bench.ready) << slurp(scratch_.path() / "bg-err.txt");
  EXPECT_THAT(slurp(scratch_.path() / "bg-out.txt"), HasSubstr("stage: will inject following_error on tilt after 0.300 s"));
  const std::string station = " --station " + bench.station.string();
  ASSERT_EQ(run_ldvrig("stage home" + station, scratch_.path()).exit_code, 0);  // the homing move starts the clock
  Result r = run_ldvrig("stage move --tilt-deg 15 --rot-deg 0 --speed-deg-s 5" + station, scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("tilt axis fault (code 1, following error"));
  r = run_ldvrig("stage status --json" + station, scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["tilt"]["fault_code"].get<int>(), 1);
  EXPECT_FALSE(nlohmann::json::parse(r.out)["tilt"]["moving"].get<bool>());
  // Homing resets the fault.
  r = run_ldvrig("stage home --json" + station, scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(r.out)["tilt"]["fault"].get<bool>());
}

TEST_F(Cli, SimBenchServesRtuOnAPtyAndTheStationReachesIt) {
  const ldvrig::test::PtyPair pty(scratch_.path());
  SimBenchProcess bench("[belt]\ntransport = \"rtu\"\nserial_port = \"" + pty.a().string() + "\"\nclient_serial_port = \"" +
                            pty.b().string() + "\"\nunit_id = 7\n",
                        scratch_.path());
  ASSERT_TRUE(bench.ready) << slurp(scratch_.path() / "bg-err.txt");
  EXPECT_THAT(slurp(scratch_.path() / "bg-out.txt"), HasSubstr("belt:  rtu " + pty.a().string() + " 115200 N unit 7"));
  const std::string station = " --station " + bench.station.string();
  Result r = run_ldvrig("belt run --speed-mps -0.8 --seconds 0.2 --json" + station, scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["speed_mps"].get<double>(), -0.8, 0.01);
  r = run_ldvrig("belt stop" + station, scratch_.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

namespace {
// A one-line configuration of fixtures/sim-bench/ with its pty ends filled in and its maps absolute.
std::string one_line_config(const std::string& name, const ldvrig::test::PtyPair& pty) {
  std::string config = slurp(std::filesystem::path(LDVRIG_FIXTURE_MAPS_DIR) / ".." / "sim-bench" / name);
  for (const auto& [from, to] : {std::pair{std::string("/dev/pts/3"), pty.a().string()}, std::pair{std::string("/dev/pts/4"), pty.b().string()}})
    for (std::size_t at = config.find(from); at != std::string::npos; at = config.find(from, at + to.size())) config.replace(at, from.size(), to);
  const std::string maps = "\"../maps/", absolute = "\"" + std::string(LDVRIG_FIXTURE_MAPS_DIR) + "/";
  for (std::size_t at = config.find(maps); at != std::string::npos; at = config.find(maps, at)) config.replace(at, maps.size(), absolute);
  return config;
}
}  // namespace

// fixtures/sim-bench/one-line.toml with its ports filled in: stage and belt on one RS-485 line,
// reached through the station file that sim-bench writes.
TEST_F(Cli, SimBenchServesStageAndBeltOnOneRtuLine) {
  const ldvrig::test::PtyPair pty(scratch_.path());
  SimBenchProcess bench(one_line_config("one-line.toml", pty), scratch_.path());
  ASSERT_TRUE(bench.ready) << slurp(scratch_.path() / "bg-err.txt");
  const std::string out = slurp(scratch_.path() / "bg-out.txt");
  EXPECT_THAT(out, HasSubstr("stage: rtu " + pty.a().string() + " 115200 N unit 1"));
  EXPECT_THAT(out, HasSubstr("belt:  rtu " + pty.a().string() + " 115200 N unit 2"));
  const std::string station = " --station " + bench.station.string();
  Result r = run_ldvrig("stage home" + station, scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_ldvrig("belt run --speed-mps 1.2 --seconds 0.2 --json" + station, scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["speed_mps"].get<double>(), 1.2, 0.01);
  r = run_ldvrig("stage move --tilt-deg 3 --rot-deg -2 --json" + station, scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_ldvrig("belt stop" + station, scratch_.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// fixtures/sim-bench/per-axis-one-line.toml: a catalogue bench, two AZ drives (units 1, 2) and a
// Delta MS300 belt (unit 3) on one RS-485 line, driven command by command through the station file
// that sim-bench writes; between commands each drive's own time-out may run out, and the next
// controlling command clears that alarm.
TEST_F(Cli, SimBenchServesADrivePerAxisAndAVfdOnOneRtuLine) {
  const ldvrig::test::PtyPair pty(scratch_.path());
  SimBenchProcess bench(one_line_config("per-axis-one-line.toml", pty), scratch_.path());
  ASSERT_TRUE(bench.ready) << slurp(scratch_.path() / "bg-err.txt");
  const std::string out = slurp(scratch_.path() / "bg-out.txt");
  EXPECT_THAT(out, HasSubstr("tilt:  rtu " + pty.a().string() + " 115200 N unit 1"));
  EXPECT_THAT(out, HasSubstr("rotation: rtu " + pty.a().string() + " 115200 N unit 2"));
  EXPECT_THAT(out, HasSubstr("belt:  rtu " + pty.a().string() + " 115200 N unit 3"));
  const std::string station = " --station " + bench.station.string();
  Result r = run_ldvrig("station check --no-ldv --json" + station, scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  std::set<std::string> devices;
  const nlohmann::json check = nlohmann::json::parse(r.out);
  for (const auto& c : check["checks"]) devices.insert(c["device"].get<std::string>());
  EXPECT_EQ(devices, (std::set<std::string>{"tilt", "rotation", "belt", "io", "station", "ldv"}));
  r = run_ldvrig("stage home" + station, scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_ldvrig("stage move --tilt-deg 4 --rot-deg -6 --json" + station, scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_ldvrig("modbus read tilt target --json" + station, scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["value"].get<double>(), 4 * std::numbers::pi / 180.0, 1e-9);
  EXPECT_EQ(nlohmann::json::parse(r.out)["address"].get<int>(), 0x5C);
  r = run_ldvrig("modbus write rotation target 0.9" + station, scratch_.path());  // 51.6 deg: beyond the soft limit
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("rotation target 51.5662 deg is outside the soft limits"));
  r = run_ldvrig("modbus read stage tilt_target" + station, scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("no device 'stage' on this station: \"tilt\", \"rotation\", \"belt\""));
  r = run_ldvrig("belt run --speed-mps 1.2 --seconds 0.2 --json" + station, scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["speed_mps"].get<double>(), 1.2, 0.01);
  r = run_ldvrig("belt stop" + station, scratch_.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::this_thread::sleep_for(std::chrono::milliseconds(9500));  // past the drives' 9 s time-out
  r = run_ldvrig("stage status --json" + station, scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["tilt"]["fault_code"].get<int>(), 133);
  r = run_ldvrig("stage move --tilt-deg 1 --rot-deg 1 --json" + station, scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("tilt axis: cleared the drive's communication time-out alarm"));
}

TEST_F(Cli, SimBenchRefusesABadConfigurationNamingTheKey) {
  const auto config = scratch_.path() / "bad.toml";
  std::ofstream(config) << "[[belt.faults]]\nkind = \"axis_alarm\"\naxis = \"tilt\"\n";
  Result r = run_ldvrig("sim-bench --config " + config.string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("bad.toml: belt.faults[0].kind: 'axis_alarm' is a fault of the stage"));
  std::ofstream(config) << "[stage]\ntransport = \"rtu\"\n";
  r = run_ldvrig("sim-bench --config " + config.string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("bad.toml: stage.serial_port: missing"));
  std::ofstream(config) << "[stage]\ntransport = \"rtu\"\nserial_port = \"/dev/null\"\n"
                           "[belt]\ntransport = \"rtu\"\nserial_port = \"/dev/null\"\n";
  r = run_ldvrig("sim-bench --config " + config.string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("bad.toml: belt.unit_id: stage and belt share the serial line /dev/null: they need two unit ids"));
}

// Two LDVs on the bus: every command that would open one without --serial refuses, naming both,
// before anything moves or is written; --serial takes the one named.
TEST_F(Cli, TwoLdvsOnTheBusAndNoSerialIsAnErrorNamingBoth) {
  Result r = run_ldvrig("ldv list --sim --sim-other-ldv LDV-B --json", scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json listed = nlohmann::json::parse(r.out);
  ASSERT_EQ(listed.size(), 2u);
  const std::string both = "2 LDVs are connected: ";
  r = run_ldvrig("ldv info --sim --sim-other-ldv LDV-B", scratch_.path());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.err, HasSubstr(both));
  EXPECT_THAT(r.err, HasSubstr("LDV-SIM-0001 (bus 1 address 2)"));
  EXPECT_THAT(r.err, HasSubstr("LDV-B (bus 1 address 3)"));
  EXPECT_THAT(r.err, HasSubstr("say which with its serial (--serial)"));
  r = run_ldvrig("ldv info --sim --sim-other-ldv LDV-B --serial LDV-B --json", scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["serial"], "LDV-B");
  const auto out = scratch_.path() / "fat";
  r = run_ldvrig("-q fat --sim --sim-other-ldv LDV-B --out " + out.string() + " --db " + (scratch_.path() / "r.db").string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.err, HasSubstr(both));
  EXPECT_FALSE(std::filesystem::exists(out / "record.json"));  // no run began
}

TEST_F(Cli, LdvListInfoAndCaptureOnTheEmulatedLdv) {
  Result r = run_ldvrig("ldv list --sim --json", scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)[0]["serial"], "LDV-SIM-0001");
  r = run_ldvrig("ldv info --sim --json", scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(r.out)["wavelength_nm"].get<double>(), 532.0);
  const auto file = scratch_.path() / "ldv.csv";
  r = run_ldvrig("ldv capture --sim --sim-belt-mps 2 --seconds 1 --rate-hz 1000 --json --out " + file.string(), scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], 1000);
  EXPECT_EQ(j["gaps"], 0);
  EXPECT_EQ(j["crc_errors"], 0);
  EXPECT_EQ(j["overflow"], 0);
  EXPECT_THAT(r.err, HasSubstr("capture LDV-SIM-0001"));  // the progress line
  // The drive format's ldv.csv: at 2 m/s and the design inclination, v1 = v2 = 2 cos(70 deg).
  std::ifstream in(file);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "t,v1,v2,valid,quality1,quality2,flags,sequence");
  int lines = 0;
  double sum_v1 = 0.0;
  while (std::getline(in, line)) {
    ++lines;
    sum_v1 += std::stod(line.substr(line.find(',') + 1));
  }
  EXPECT_EQ(lines, 1000);
  EXPECT_NEAR(sum_v1 / lines, 2.0 * std::cos(70.0 * std::numbers::pi / 180.0), 1e-4);
}

// ldv conformance as a firmware engineer runs it: the emulated LDV conforms (exit 0, every rule
// PASS in the JSON), a mutant that breaks the CRC exits 1 naming that rule in the table, an unknown
// mutant or one without --sim is refused before anything runs, and the device is left stopped.
TEST_F(Cli, LdvConformanceJudgesTheEmulatedLdvAndAMutant) {
  Result r = run_ldvrig("-q ldv conformance --sim --json", scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["conforms"].get<bool>());
  EXPECT_EQ(j["failed"], 0);
  EXPECT_EQ(j["rules"].size(), j["passed"].get<std::size_t>());
  EXPECT_EQ(j["rules"][0]["section"], "1");
  r = run_ldvrig("-q ldv conformance --sim --sim-mutant crc --junit " + (scratch_.path() / "conformance.xml").string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  const auto junit = scratch_.path() / "conformance.xml";
  EXPECT_EQ(junit_schema_problems(junit), "");
  EXPECT_EQ(junit_xpath(junit, "/testsuite/@tests"), std::to_string(j["rules"].size()));
  EXPECT_EQ(junit_xpath(junit, "/testsuite/@failures"), "1");
  EXPECT_EQ(junit_xpath(junit, "//testcase[failure]/@name"), "crc");
  EXPECT_EQ(junit_xpath(junit, "//testcase[@name='crc']/@classname"), "conformance.stream");
  EXPECT_GT(std::stod(junit_xpath(junit, "//testcase[@name='crc']/@time")), 0.0);
  EXPECT_THAT(r.out, ::testing::ContainsRegex("crc +3 +FAIL +[0-9]+ of [0-9]+ frames have a wrong CRC"));
  EXPECT_THAT(r.out, HasSubstr("does NOT conform to PROTOCOL.md 1.0: 1 of 22 rules broken (crc)"));
  r = run_ldvrig("ldv conformance --sim --sim-mutant crcc", scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--sim-mutant"));
  r = run_ldvrig("ldv conformance --sim-mutant crc", scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("requires --sim"));
}

TEST_F(Cli, AnUnplugMidCaptureExitsWithCode2AndKeepsTheFrames) {
  const auto file = scratch_.path() / "ldv.csv";
  const Result r =
      run_ldvrig("ldv capture --sim --seconds 5 --rate-hz 1000 --sim-unplug-after-s 0.5 --out " + file.string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("the LDV was disconnected; the "));
  EXPECT_THAT(r.err, HasSubstr("frames received are in " + file.string()));
  std::ifstream in(file);
  int lines = -1;  // the header
  for (std::string line; std::getline(in, line);) ++lines;
  EXPECT_GT(lines, 300);
  EXPECT_LT(lines, 5000);
}

// Text that is not UTF-8 would reach the record and the database: refused at the command line,
// naming the option, before any work and before any row.
TEST_F(Cli, AnOperatorThatIsNotUtf8IsRefusedNamingTheOption) {
  const auto db = scratch_.path() / "r.db";
  Result r = run_ldvrig("fat --sim --operator $(printf '\\377tester') --out x --db " + db.string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--operator is not valid UTF-8 text"));
  EXPECT_FALSE(std::filesystem::exists(db));
  r = run_ldvrig("fat --sim --operator=$(printf 'a\\300\\257') --out x --db " + db.string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--operator is not valid UTF-8 text"));
}

namespace {
// Interrupts a background ldvrig mid-work, without a race against its end: frozen first, signalled,
// then let go, so it meets the signal at its next progress report.
void interrupt_mid_work(pid_t pid, int signal) {
  kill(pid, SIGSTOP);
  kill(pid, signal);
  kill(pid, SIGCONT);
}
}  // namespace

// SIGINT or SIGTERM ends the navigation commands with code 3, and leaves nothing that looks like a
// result: no drive folder, no summary, no series, no temporary beside them.
TEST_F(Cli, SignalsEndTheNavigationCommandsWithCode3AndNoOutput) {
  const auto drive = scratch_.path() / "drive";
  ASSERT_EQ(run_ldvrig("-q sim-drive --scenario paper --seed 1 --out " + drive.string(), scratch_.path()).exit_code, 0);
  const auto started = [&](const std::filesystem::path& dir) {
    return eventually([&] { return !slurp(dir / "bg-err.txt").empty(); }, std::chrono::seconds(60));  // its first progress line
  };
  const auto nothing_beside = [](const std::filesystem::path& dir, const std::string& stem) {
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().filename().string().rfind(stem, 0) == 0) return false;
    return true;
  };
  struct Case {
    std::string command, stem;
    int signal;
  };
  for (const Case& c : {Case{"sim-drive --scenario paper --seed 2 --out ", "drive2", SIGINT},
                        Case{"ins " + drive.string() + " --out ", "ins", SIGTERM},
                        Case{"dr " + drive.string() + " --out ", "dr", SIGINT},
                        Case{"calibrate " + drive.string() + " --out ", "calib", SIGTERM}}) {
    SCOPED_TRACE(c.command);
    const auto dir = scratch_.path() / ("run-" + c.stem);
    std::filesystem::create_directories(dir);
    const auto out = dir / (c.stem == "drive2" ? c.stem : c.stem + ".json");
    Spawned p(c.command + out.string(), dir);
    ASSERT_TRUE(started(dir)) << slurp(dir / "bg-err.txt");
    interrupt_mid_work(p.pid, c.signal);
    EXPECT_EQ(p.wait_exit(), 3) << slurp(dir / "bg-err.txt");
    EXPECT_THAT(slurp(dir / "bg-err.txt"), HasSubstr("ldvrig: aborted: interrupted by SIG"));
    EXPECT_TRUE(nothing_beside(dir, c.stem)) << "output left in " << dir;
  }
}

TEST_F(Cli, NoLdvOnTheBusIsAClearError) {
  const Result r = run_ldvrig("ldv info --serial LDV-0042", scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("no LDV (USB 1209:0001) with serial LDV-0042"));
}

TEST_F(Cli, ThePlannerWritesAPlanThatReachesItsTargetAndEvaluatesPlans) {
  const auto plan = scratch_.path() / "plan.toml";
  Result r = run_ldvrig("plan --target-sigma-deg 0.0003 --out " + plan.string(), scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("s of bench time; Cramer-Rao sigma"));
  r = run_ldvrig("plan --evaluate " + plan.string(), scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto at = r.out.find("Cramer-Rao sigma ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_LE(std::stod(r.out.substr(at + 17)), 0.0003);
  EXPECT_EQ(run_ldvrig("plan --target-sigma-deg 0.0003", scratch_.path()).exit_code, 2);  // where to?
}

namespace {

// ldvrig modbus read|write: a quantity by its map name, in SI units; reading all of them lists the
// map's quantities, every one; writes are checked before anything is sent.
TEST_F(Cli, ModbusReadAndWriteAQuantityByItsMapName) {
  Result r = run_ldvrig("modbus read --sim --json stage", scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const ldvrig::rig::RegisterMap map = ldvrig::rig::RegisterMap::load(std::filesystem::path(LDVRIG_FIXTURE_MAPS_DIR) / "sim-stage.toml");
  const nlohmann::json all = nlohmann::json::parse(r.out);
  ASSERT_EQ(all.size(), map.quantities().size());
  for (const nlohmann::json& q : all) {
    const ldvrig::rig::Quantity& m = map.quantity(q["quantity"].get<std::string>());
    EXPECT_EQ(q["address"].get<int>(), m.address);
    EXPECT_EQ(q["writable"].get<bool>(), m.writable);
    EXPECT_EQ(q["unit"], m.unit);
  }
  // Each value with its unit, as the map gives it: the encoder in rad, the temperature in K.
  r = run_ldvrig("modbus read --sim stage tilt_position", scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::ContainsRegex("^stage tilt_position +-?[0-9.e+-]+ rad +holding register 102\\.\\.103 i32"));
  r = run_ldvrig("modbus read --sim stage temperature", scratch_.path());
  EXPECT_THAT(r.out, ::testing::ContainsRegex("^stage temperature +2[0-9.]+ K +holding register 300"));
  r = run_ldvrig("modbus write --sim --json stage tilt_target 0.1", scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["value"].get<double>(), 0.1, 2e-6);  // read back, to the map's resolution
  r = run_ldvrig("modbus write --sim stage tilt_target 1.0", scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("tilt target 57.2958 deg is outside the soft limits [-20.0000, 20.0000] deg"));
  EXPECT_THAT(r.err, HasSubstr("nothing was sent"));
  r = run_ldvrig("modbus write --sim belt speed_command 4", scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("belt speed 4.000 m/s is outside the soft limit"));
  r = run_ldvrig("modbus write --sim stage tilt_position 0.1", scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("quantities.tilt_position is read-only"));
  // A control word has no soft limit: a value that is no number, or does not fit its register, is
  // refused before the session opens.
  for (const char* bad : {"nan", "70000"}) {
    r = run_ldvrig(std::string("modbus write --sim stage tilt_control ") + bad, scratch_.path());
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_THAT(r.err, HasSubstr("stage tilt_control: ")) << bad;
    EXPECT_THAT(r.err, HasSubstr("nothing was sent")) << bad;
  }
  // The other tables: a bit reads 0 or 1 (true or false in --json), an input register in its unit;
  // a write to an input register or a discrete input is refused by name, before anything is sent.
  r = run_ldvrig("modbus read --sim belt", scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::ContainsRegex("belt drive_ready +1 +discrete input 0\n"));
  EXPECT_THAT(r.out, ::testing::ContainsRegex("belt motor_current +0\\.5 +A +input register 0 u16"));
  r = run_ldvrig("modbus read --sim --json belt drive_ready", scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["value"], true);
  EXPECT_EQ(nlohmann::json::parse(r.out)["table"], "discrete_input");
  r = run_ldvrig("modbus write --sim --json belt cooling_fan 1", scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["value"], true);
  r = run_ldvrig("modbus write --sim belt motor_current 1", scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("quantities.motor_current is an input register, read-only by the protocol; nothing was sent"));
  r = run_ldvrig("modbus write --sim belt drive_ready 0", scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("quantities.drive_ready is a discrete input, read-only by the protocol; nothing was sent"));
  r = run_ldvrig("modbus write --sim belt cooling_fan 0.5", scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("a bit is 0 or 1"));
  r = run_ldvrig("modbus read --sim belt speed_comand", scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("no quantity 'speed_comand' in this map; did you mean speed_command?"));
  r = run_ldvrig("modbus read --sim table speed_command", scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
}

TEST_F(Cli, StageJogMovesOneAxisByASmallAngleInsideTheSoftLimits) {
  Result r = run_ldvrig("stage jog --sim --json --axis rotation --deg -0.5", scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["rotation"]["position_deg"].get<double>(), -0.5, 0.002);
  EXPECT_NEAR(nlohmann::json::parse(r.out)["tilt"]["position_deg"].get<double>(), 0.0, 0.002);
  r = run_ldvrig("stage jog --sim --axis tilt --deg 6", scratch_.path());
  EXPECT_EQ(r.exit_code, 2);  // more than a jog
}

}  // namespace

namespace {

TEST_F(Cli, StationCheckSaysWhetherTheStationIsUsable) {
  Result r = run_ldvrig("station check --sim --json", scratch_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["usable"].get<bool>());
  EXPECT_EQ(j["checks"].back()["device"], "ldv");
  EXPECT_EQ(j["checks"].back()["verdict"], "ok");
  // A station whose devices are not there: exit 2, naming them.
  const auto station = scratch_.path() / "station.toml";
  std::ifstream in(std::filesystem::path(LDVRIG_FIXTURE_MAPS_DIR) / ".." / "stations" / "example-station.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (std::size_t at = text.find("\"../maps/"); at != std::string::npos; at = text.find("\"../maps/", at))
    text.replace(at, 9, "\"" + std::string(LDVRIG_FIXTURE_MAPS_DIR) + "/");
  text.replace(text.find("port = 1502"), 11, "port = 1");
  std::ofstream(station) << text;
  r = run_ldvrig("station check --no-ldv --station " + station.string() + " --junit " + (scratch_.path() / "check.xml").string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("verdict: NOT usable: stage answers, belt answers"));
  const auto junit = scratch_.path() / "check.xml";
  EXPECT_EQ(junit_schema_problems(junit), "");
  EXPECT_EQ(junit_xpath(junit, "//testcase[@classname='station_check.stage' and @name='answers']/failure/@type"), "FAIL");
  EXPECT_EQ(junit_xpath(junit, "/testsuite/@hostname"), "example-bench-01");
  // One that cannot even be read is one error, in the same file.
  std::ofstream(station) << "[station]\nid = \"x\"\nbogus = 1\n";
  r = run_ldvrig("station check --no-ldv --station " + station.string() + " --junit " + (scratch_.path() / "check.xml").string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(junit_schema_problems(junit), "");
  EXPECT_THAT(junit_xpath(junit, "//testcase/error/@message"), HasSubstr("stage: missing section"));
  // An expired certificate of the bench's instruments makes it unusable for a FAT.
  const auto config = scratch_.path() / "bench.toml";
  std::ofstream(config) << "[[certificates]]\ninstrument = \"tilt encoder\"\nid = \"CAL-1\"\ndue = 2020-01-31\n";
  r = run_ldvrig("station check --sim --sim-config " + config.string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("expired: tilt encoder (CAL-1 was due 2020-01-31)"));
}

}  // namespace
