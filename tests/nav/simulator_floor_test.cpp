// The simulator's floor on the whole paper drive: with error-free sensors, pure inertial
// navigation and dead reckoning must follow the truth far below every result we claim.
#include <gtest/gtest.h>

#include "ldvrig/nav/inertial/pure_ins.hpp"
#include "ldvrig/nav/simulator/drive_simulator.hpp"
#include "ldvrig/nav/velocity_aided/dead_reckoning.hpp"
#include "test_util.hpp"

using namespace ldvrig::nav;

class SimulatorFloor : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ldvrig::test::TempDir();
    ScenarioConfig c = scenario_defaults("paper");
    make_error_free(c);
    DriveWriter w(dir_->path());
    simulate_drive(c, w);
    w.close();
  }
  static void TearDownTestSuite() { delete dir_; }
  static ldvrig::test::TempDir* dir_;
};
ldvrig::test::TempDir* SimulatorFloor::dir_ = nullptr;

TEST_F(SimulatorFloor, PureInsFollowsTruthWithinADecimetreOver2Hours) {
  const NavRunResult r = run_navigation(dir_->path(), NavRunOptions{}, pure_ins_navigator());
  ASSERT_TRUE(r.vs_truth.has_value());
  EXPECT_GT(r.duration_s, 6700.0);
  EXPECT_LT(r.vs_truth->max_horizontal_m, 0.1);
}

TEST_F(SimulatorFloor, DeadReckoningFollowsTruthWithinADecimetreAnd5cm) {
  DrCounters counters;
  const NavRunResult r = run_navigation(dir_->path(), NavRunOptions{}, dead_reckoning_navigator(dir_->path(), LdvInstallation{}, &counters));
  ASSERT_TRUE(r.vs_truth.has_value());
  EXPECT_LT(r.vs_truth->max_horizontal_m, 0.1);
  EXPECT_LT(r.vs_truth->max_altitude_m, 0.05);
  EXPECT_NEAR(r.distance_m, 55600.0, 100.0);
  EXPECT_EQ(counters.invalid, 0u);
  EXPECT_GT(counters.samples, 670000u);
}
