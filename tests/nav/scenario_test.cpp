#include "ldvrig/nav/simulator/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ldvrig/nav/simulator/drive_simulator.hpp"
#include "ldvrig/nav/simulator/vehicle_motion.hpp"

using namespace ldvrig::nav;

TEST(Scenario, PaperDriveHasThePapersLengthAndDuration) {
  const ScenarioConfig c = scenario_defaults("paper");
  const ScenarioRoute r = build_route(c);
  EXPECT_NEAR(r.route.duration(), 2.1 * 3600.0, 1.0);
  EXPECT_NEAR(r.route.distance(), 55600.0, 1.0);
  EXPECT_DOUBLE_EQ(r.route.segments().front().duration, 780.0);
  ASSERT_EQ(r.loads.size(), 1u);
}

TEST(Scenario, UnknownScenarioIsRefusedWithTheKnownNames) {
  try {
    scenario_defaults("loop");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown scenario 'loop' (known: paper, long, short, straight)");
  }
}

namespace {
// Collects what the simulator produces.
struct Collect final : DriveSink {
  std::vector<ImuSample> imu_samples;
  std::vector<LdvSample> ldv_samples;
  std::vector<GnssFix> fixes;
  std::vector<TruthSample> truths;
  void imu(const ImuSample& s) override { imu_samples.push_back(s); }
  void ldv(const LdvSample& s) override { ldv_samples.push_back(s); }
  void gnss(const GnssFix& f) override { fixes.push_back(f); }
  void truth(const TruthSample& s) override { truths.push_back(s); }
  void odometer(const OdometerSample&) override {}
};
}  // namespace

TEST(Scenario, OutAndBackEndsWhereItStartedAtTheSameHeight) {
  ScenarioConfig c = scenario_defaults("short");
  make_error_free(c);
  Collect out;
  const SimulationSummary s = simulate_drive(c, out);
  EXPECT_EQ(out.imu_samples.size(), static_cast<std::size_t>(std::lround(s.duration_s * 100.0)));
  EXPECT_EQ(out.fixes.size(), out.truths.size());
  const Vec3 end = enu_offset(out.truths.front().pos, out.truths.back().pos);
  // The U-turn's diameter apart (about 57 m) and back at the same height within the jolts.
  EXPECT_LT(end.head<2>().norm(), 80.0);
  EXPECT_LT(std::abs(end.z()), 0.1);
  double max_height = 0.0;
  for (const TruthSample& t : out.truths) max_height = std::max(max_height, t.pos.h - c.start.h);
  EXPECT_GT(max_height, 1.0);  // the route climbs a grade
}

TEST(Scenario, VehicleNeverSlidesSidewaysUnderTheLdv) {
  const ScenarioConfig c = scenario_defaults("paper");
  const ScenarioRoute r = build_route(c);
  const RoadRoughness rough(c.roughness, r.loads, r.route.duration(), 7);
  const VehicleMotion motion(r.route, rough, c.ldv.truth.phi_mz, Vec3::Zero());
  double max_lateral = 0.0, max_vertical = 0.0;
  for (double t = 780.0; t < r.route.duration(); t += 0.37) {
    const VehiclePose p = motion.at(t);
    const Vec3 v_m = p.C_m_n.transpose() * p.v_n;
    max_lateral = std::max(max_lateral, std::abs(v_m.x()));
    max_vertical = std::max(max_vertical, std::abs(v_m.z()));
  }
  EXPECT_LT(max_lateral, 1e-12);
  EXPECT_GT(max_vertical, 0.02);  // roughness moves the beams against the road
}

// The body rate that the IMU integrates is the attitude's own derivative (central differences
// over 0.2 ms), and with the IMU ahead of the no-slip point it is the no-slip point, not the IMU,
// that never slides sideways.
TEST(Scenario, TheBodyRateIsTheAttitudesDerivative) {
  const ScenarioConfig c = scenario_defaults("paper");
  const ScenarioRoute r = build_route(c);
  const RoadRoughness rough(c.roughness, r.loads, r.route.duration(), 7);
  const Vec3 no_slip_b(0.2, -1.5, -0.3);
  const VehicleMotion motion(r.route, rough, c.ldv.truth.phi_mz, no_slip_b);
  double worst_rate = 0.0, worst_lateral = 0.0, max_imu_lateral = 0.0;
  for (double t = 780.1; t < r.route.duration(); t += 0.37) {  // from just after the start
    constexpr double h = 1e-4;
    const VehiclePose p = motion.at(t);
    const Mat3 a = motion.at(t - h).C_b_n, b = motion.at(t + h).C_b_n;
    const Vec3 numeric = rotvec_from_quat(Quat(a.transpose() * b)) / (2.0 * h);
    worst_rate = std::max(worst_rate, (numeric - p.omega_nb_b).norm());
    worst_lateral = std::max(worst_lateral, std::abs((p.C_m_n.transpose() * VehicleMotion::velocity_of(p, no_slip_b)).x()));
    max_imu_lateral = std::max(max_imu_lateral, std::abs((p.C_m_n.transpose() * p.v_n).x()));
  }
  EXPECT_LT(worst_rate, 1e-7);
  EXPECT_LT(worst_lateral, 1e-12);
  EXPECT_GT(max_imu_lateral, 0.05);  // the IMU 1.5 m ahead slips in the turns
}
