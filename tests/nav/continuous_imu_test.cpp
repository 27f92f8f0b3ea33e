// The drive simulator's IMU: increments integrated from the continuous motion are the physical
// ones, converge with their sub-steps, and the mechanization follows the truth they came from.
#include "ldvrig/nav/simulator/continuous_imu.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ldvrig/nav/inertial/insmech.hpp"
#include "ldvrig/nav/simulator/scenario.hpp"
#include "ldvrig/nav/simulator/vehicle_motion.hpp"
#include "trajectories.hpp"

using namespace ldvrig::nav;

namespace {
const Geodetic kStart = ldvrig::test::kChangsha;

// The wild trajectory of trajectories.hpp with its rate by central difference of its attitude.
BodyMotion wild(double t) {
  constexpr double h = 1e-4;
  const NavState s = ldvrig::test::wild_trajectory(t, nullptr);
  const Mat3 a = ldvrig::test::wild_trajectory(t - h, nullptr).q_b_n.toRotationMatrix();
  const Mat3 b = ldvrig::test::wild_trajectory(t + h, nullptr).q_b_n.toRotationMatrix();
  return {s.q_b_n.toRotationMatrix(), rotvec_from_quat(Quat(a.transpose() * b)) / (2.0 * h), s.v_n};
}
}  // namespace

TEST(ContinuousImu, IncrementsAtRestAreEarthRateAndGravity) {
  const Mat3 C = dcm_from_euler({0.02, -0.01, 0.7});
  ContinuousImu imu([&](double) { return BodyMotion{C, Vec3::Zero(), Vec3::Zero()}; }, kStart, 0.0, 10);
  const ImuSample s = imu.next(0.01);
  const Vec3 rate = C.transpose() * earth_rate_n(kStart.lat);
  const Vec3 force = C.transpose() * Vec3(0, 0, normal_gravity(kStart.lat, kStart.h));
  EXPECT_LT((s.dtheta / 0.01 - rate).norm(), 1e-15);
  EXPECT_LT((s.dv / 0.01 - force).norm(), 1e-12);
}

TEST(ContinuousImu, IncrementsOfASteadyTurnAreItsYawRateAndCentripetalForce) {
  // A level turn at 0.2 rad/s and 10 m/s: the z gyro reads the yaw rate plus Earth and transport
  // rate, the x accelerometer the centripetal acceleration towards the centre (-x).
  const double w = 0.2, v = 10.0, dt = 0.01;
  ContinuousImu imu(
      [&](double t) { return BodyMotion{rot_z(w * t), Vec3(0.0, 0.0, w), v * Vec3(-std::sin(w * t), std::cos(w * t), 0.0)}; },
      kStart, 0.0, 10);
  ImuSample s;
  for (int k = 1; k <= 100; ++k) s = imu.next(k * dt);
  const NavState& st = imu.state();
  const Vec3 w_in_b = st.q_b_n.conjugate() * (earth_rate_n(st.pos.lat) + transport_rate_n(st.pos, st.v_n));
  EXPECT_NEAR(s.dtheta.z() / dt, w + w_in_b.z(), 1e-9);
  EXPECT_NEAR(s.dv.x() / dt, -v * w, 2e-3);
  EXPECT_NEAR(s.dv.z() / dt, normal_gravity(st.pos.lat, st.pos.h), 2e-3);
  // The true position moved along the circle: radius v / w, a quarter of it in 7.85 s.
  EXPECT_NEAR(enu_offset(kStart, st.pos).head<2>().norm(), 2.0 * v / w * std::sin(0.5 * w * 1.0), 1e-6);
}

// On the paper drive's motion (turns, grades, bounce, bumps, pitch modes, squat), the increments
// at the simulator's 1 kHz sub-steps agree with those at 8 kHz to far below any sensor's
// resolution, each and summed over five minutes of segments starting and ending. Without the
// segment ends as breakpoints the body rate's jumps there (squat with the jerk) leave 5e-8 rad
// in the sum: a tilt that the INS's Schuler loop turns into metres.
TEST(ContinuousImu, IncrementsConvergeWithTheirSubSteps) {
  const ScenarioConfig c = scenario_defaults("paper");
  const ScenarioRoute r = build_route(c);
  const RoadRoughness rough(c.roughness, r.loads, r.route.duration(), 3);
  const VehicleMotion motion(r.route, rough, c.ldv.truth.phi_mz, Vec3(0.0, -1.5, 0.0));
  const auto body = [&](double t) {
    const VehiclePose p = motion.at(t);
    return BodyMotion{p.C_b_n, p.omega_nb_b, p.v_n};
  };
  struct Differences {
    double worst_dtheta = 0.0, worst_dv = 0.0, summed_dtheta = 0.0, position = 0.0;
  };
  const auto differences = [&](const std::vector<double>& breakpoints) {
    const double t0 = 780.0;  // from the start of the driving
    ContinuousImu coarse(body, kStart, t0, 10, breakpoints), fine(body, kStart, t0, 80, breakpoints);
    Differences d;
    Vec3 summed = Vec3::Zero();
    for (int k = 1; k <= 30000; ++k) {
      const ImuSample a = coarse.next(t0 + k * 0.01), b = fine.next(t0 + k * 0.01);
      d.worst_dtheta = std::max(d.worst_dtheta, (a.dtheta - b.dtheta).norm());
      d.worst_dv = std::max(d.worst_dv, (a.dv - b.dv).norm());
      summed += a.dtheta - b.dtheta;
    }
    d.summed_dtheta = summed.norm();
    d.position = enu_offset(coarse.state().pos, fine.state().pos).norm();
    return d;
  };
  const Differences d = differences(motion.breakpoints());
  EXPECT_LT(d.worst_dtheta, 1e-12);  // rad in 10 ms: 2e-8 deg/s
  EXPECT_LT(d.worst_dv, 1e-10);      // m/s in 10 ms: 1 ug
  EXPECT_LT(d.summed_dtheta, 1e-11);
  EXPECT_LT(d.position, 1e-6);
  EXPECT_GT(differences({}).summed_dtheta, 1e-8);
}

// The mechanization on increments that know nothing of it: ten minutes of the wild trajectory at
// 100 Hz (weaving at 8 m/s) leave its own errors, 8 cm, 0.3 mm/s and 2e-8 rad, where the inverse
// mechanization's increments leave rounding (Insmech.TheMechanizationRetracesTheInverseMechanizationsIncrementsExactly).
TEST(ContinuousImu, TheMechanizationFollowsTheContinuousTruth) {
  ContinuousImu imu(wild, kStart, 0.0, 10);
  Strapdown ins(imu.state());
  double worst_pos = 0.0, worst_att = 0.0, worst_vel = 0.0;
  for (int k = 1; k <= 60000; ++k) {
    ins.update(imu.next(k * 0.01));
    const NavState& truth = imu.state();
    worst_pos = std::max(worst_pos, enu_offset(truth.pos, ins.state().pos).norm());
    worst_vel = std::max(worst_vel, (truth.v_n - ins.state().v_n).norm());
    worst_att = std::max(worst_att, rotvec_from_quat(truth.q_b_n.conjugate() * ins.state().q_b_n).norm());
  }
  RecordProperty("worst_pos_m", std::to_string(worst_pos));
  RecordProperty("worst_vel_mps", std::to_string(worst_vel));
  RecordProperty("worst_att_rad", std::to_string(worst_att));
  EXPECT_LT(worst_pos, 0.25);
  EXPECT_LT(worst_vel, 1e-3);
  EXPECT_LT(worst_att, 1e-7);
}
