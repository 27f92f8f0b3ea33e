// The mechanization's coning and sculling corrections against the truth that the continuous
// IMU integrates: classic coning and sculling motions at a 10 Hz and a 100 Hz IMU, and the
// coefficients' own order conditions.
#include "ldvrig/nav/inertial/coning_sculling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ldvrig/nav/inertial/insmech.hpp"
#include "ldvrig/nav/simulator/continuous_imu.hpp"
#include "trajectories.hpp"

using namespace ldvrig::nav;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kCone = 0.1 * kDeg;                // half-angle of the cone
constexpr double kOmega = 2.0 * std::numbers::pi * 1.5;  // 1.5 Hz
const Mat3 kMount = dcm_from_euler({0.01, -0.02, 0.7});

// The small-angle increments of classic coning, rate a omega (cos omega t, sin omega t, 0).
ImuSample coning_increment(double t0, double t1, double omega = kOmega) {
  return {t1, kCone * Vec3(std::sin(omega * t1) - std::sin(omega * t0), std::cos(omega * t0) - std::cos(omega * t1), 0.0), Vec3::Zero()};
}

// Classic coning at rest: C_b_n = C0 Exp(r(t)), r = a (cos Omega t, sin Omega t, 0), whose rate is
// the right Jacobian of r times r'.
BodyMotion coning(double t) {
  const Vec3 r = kCone * Vec3(std::cos(kOmega * t), std::sin(kOmega * t), 0.0);
  const Vec3 r_dot = kCone * kOmega * Vec3(-std::sin(kOmega * t), std::cos(kOmega * t), 0.0);
  const double a = r.norm();
  const Mat3 R = skew(r);
  const Mat3 J = Mat3::Identity() - (1.0 - std::cos(a)) / (a * a) * R + (a - std::sin(a)) / (a * a * a) * R * R;
  return {kMount * quat_from_rotvec(r).toRotationMatrix(), J * r_dot, Vec3::Zero()};
}

// Sculling: a rotation a sin(Omega t) about the mount's x in phase with an acceleration
// A sin(Omega t) along its y (the velocity -A / Omega cos(Omega t)): rectified, 0.5 a A along z.
constexpr double kSculling = 1.0;  // m/s^2
BodyMotion sculling(double t) {
  const double angle = kCone * std::sin(kOmega * t);
  return {kMount * rot_x(angle), Vec3(kCone * kOmega * std::cos(kOmega * t), 0.0, 0.0),
          kMount * Vec3(0.0, -kSculling / kOmega * std::cos(kOmega * t), 0.0)};
}

struct Drift {
  double attitude_deg_h;  // attitude error over the run per hour
  double velocity_ug;     // velocity error over the run per second, in ug
};

// Ten minutes of a motion through an IMU at imu_hz, mechanized with coning and sculling of the
// given order, against the truth.
Drift drift(const BodyTrajectory& motion, double imu_hz, std::size_t order) {
  constexpr double kSeconds = 600.0;
  ContinuousImu imu(motion, ldvrig::test::kChangsha, 0.0, static_cast<int>(std::ceil(2000.0 / imu_hz)));
  Strapdown ins(imu.state(), ConingSculling(order));
  const long n = std::lround(kSeconds * imu_hz);
  for (long k = 1; k <= n; ++k) {
    const ImuSample s = imu.next(static_cast<double>(k) / imu_hz);
    ins.update(s);
    NavState st = ins.state();
    st.pos = imu.state().pos;  // the position is held (the vertical channel would diverge)
    ins.set_state(st);
  }
  const double att = rotvec_from_quat(imu.state().q_b_n.conjugate() * ins.state().q_b_n).norm();
  const double vel = (ins.state().v_n - imu.state().v_n).norm();
  return {att / kDeg / (kSeconds / 3600.0), vel / kSeconds / 9.80665e-6};
}
}  // namespace

// Each order's error under classic coning (small-angle increments) falls with the order, and as
// the next power of lambda^2: at lambda 0.3 (a 10 Hz IMU under 0.5 Hz coning), order N's
// relative error is below 0.03^N.
TEST(ConingSculling, EachOrderMatchesClassicConingToItsPower) {
  const double dt = 0.1;
  for (const double hz : {0.5, 1.5}) {
    double previous_error = 1.0;
    for (std::size_t order = 1; order <= ConingSculling::kMaxOrder; ++order) {
      const double omega = 2.0 * std::numbers::pi * hz, lambda = omega * dt;
      ConingSculling h(order);
      for (int k = 1; k <= 10; ++k) h.push(coning_increment((k - 1) * dt, k * dt, omega));
      const ImuSample cur = coning_increment(10 * dt, 11 * dt, omega);
      const double correction = (h.rotation(cur) - cur.dtheta).z();
      const double exact = 0.5 * kCone * kCone * (lambda - std::sin(lambda));
      const double error = std::abs(correction / exact - 1.0);
      EXPECT_LT(error, previous_error) << "order " << order << " at " << hz << " Hz";
      if (hz == 0.5) {
        EXPECT_LT(error, std::pow(0.03, static_cast<double>(order))) << "order " << order;
      }
      previous_error = error;
    }
  }
}

// The case: 0.1 deg of coning at 1.5 Hz on a 10 Hz IMU. The classic two-sample
// correction leaves 0.070 deg/h (23 times the gyro bias of 0.003 deg/h); five previous samples
// leave 0.00017 deg/h, and at 100 Hz 7e-8 deg/h.
TEST(ConingSculling, ConingAtTenHertzDriftsLessThanTheGyroBias) {
  const Drift order1 = drift(coning, 10.0, 1), order5 = drift(coning, 10.0, ConingSculling::kMaxOrder);
  EXPECT_GT(order1.attitude_deg_h, 0.05);
  EXPECT_LT(order5.attitude_deg_h, 0.0005);
  EXPECT_LT(drift(coning, 100.0, ConingSculling::kMaxOrder).attitude_deg_h, 1e-6);
  RecordProperty("drift_10hz_order1_deg_h", std::to_string(order1.attitude_deg_h));
  RecordProperty("drift_10hz_order5_deg_h", std::to_string(order5.attitude_deg_h));
}

// Sculling of 0.1 deg with 1 m/s^2 at 1.5 Hz rectifies to 89 ug; at 10 Hz the classic
// correction leaves 1.9 ug of it, five previous samples 0.2 ug (the rest is the velocity
// update's own second-order error: 0.002 ug at 100 Hz), against an accelerometer bias of 50 ug.
TEST(ConingSculling, ScullingAtTenHertzLeavesLessThanOneMicroG) {
  const Drift order1 = drift(sculling, 10.0, 1), order5 = drift(sculling, 10.0, ConingSculling::kMaxOrder);
  EXPECT_GT(order1.velocity_ug, 1.5);
  EXPECT_LT(order5.velocity_ug, 0.5);
  EXPECT_LT(drift(sculling, 100.0, ConingSculling::kMaxOrder).velocity_ug, 0.01);
  RecordProperty("sculling_10hz_order1_ug", std::to_string(order1.velocity_ug));
  RecordProperty("sculling_10hz_order5_ug", std::to_string(order5.velocity_ug));
}

// An interval of another length (a gap bridged, a jittery logger) falls back to the classic
// two-sample correction instead of weighting samples of other intervals.
TEST(ConingSculling, AnotherIntervalFallsBackToTheClassicCorrection) {
  ConingSculling full, classic(1);
  for (int k = 1; k <= 6; ++k) {
    full.push(coning_increment((k - 1) * 0.1, k * 0.1));
    classic.push(coning_increment((k - 1) * 0.1, k * 0.1));
  }
  const ImuSample longer = coning_increment(0.6, 0.75);
  EXPECT_LT((full.rotation(longer) - classic.rotation(longer)).norm(), 1e-18);
  const ImuSample regular = coning_increment(0.6, 0.7);
  EXPECT_GT((full.rotation(regular) - classic.rotation(regular)).norm(), 1e-9);
  full.push(longer);
  EXPECT_EQ(full.held(), 2u);
}
