#include "ldvrig/nav/inertial/alignment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ldvrig/nav/simulator/inverse_mechanization.hpp"
#include "ldvrig/nav/simulator/sensor_models.hpp"

using namespace ldvrig::nav;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

struct StaticRun {
  Quat truth;
  AlignmentResult result;
  Vec3 gyro_bias, accel_bias;
};

// 13 minutes at rest at a given heading, through the IMU error model.
StaticRun align_at_rest(const ImuSpec& spec, double yaw, std::uint64_t seed) {
  NavState s;
  s.pos = {28.2 * kDeg, 112.9 * kDeg, 50.0};
  s.q_b_n = Quat(dcm_from_euler({0.01, -0.02, yaw}));
  InverseMechanization synth(s);
  ImuErrorModel errors(spec, seed);
  std::vector<ImuSample> samples;
  for (int k = 1; k <= 78000; ++k) {
    NavState n = s;
    n.t = k * 0.01;
    samples.push_back(errors.apply(synth.next(n), 0.01));
  }
  AlignmentOptions o;
  o.imu = spec;
  return {s.q_b_n, align_static(samples, s.pos, o), errors.errors().gyro_bias, errors.errors().accel_bias};
}

// Attitude error phi with C_computed = (I - phi x) C_true, in n.
Vec3 attitude_error(const Quat& computed, const Quat& truth) { return -rotvec_from_quat(computed * truth.conjugate()); }
}  // namespace

TEST(Alignment, ErrorFreeSensorsAlignExactly) {
  const StaticRun run = align_at_rest({0.0, 0.0, 0.0, 0.0}, 0.7, 1);
  EXPECT_LT(attitude_error(run.result.state.q_b_n, run.truth).norm(), 1e-9);
}

TEST(Alignment, ErrorsMatchTheTheoryOfGyrocompassing) {
  // The limits of static alignment, from the steady state of the error equations: tilt errors
  // balance the horizontal accelerometer biases (phi_E = -dA_N / g, phi_N = dA_E / g) and the
  // heading error is the east gyro bias over the horizontal Earth rate
  // (phi_U = -eps_E / (w cos L) + tan L phi_N), up to the angle random walk over 13 minutes,
  // which the filter's own sigma must cover. The tilt tolerance is the horizontal gyro biases'
  // share over the filter's time constant (1.5e-5 rad); a wrong sign would be off by 1e-4.
  for (std::uint64_t seed : {1, 2, 3}) {
    const StaticRun run = align_at_rest(ImuSpec{}, 0.4 + static_cast<double>(seed), seed);
    const Mat3 C = run.truth.toRotationMatrix();
    const Vec3 eps_n = C * run.gyro_bias, acc_n = C * run.accel_bias;
    const double g = normal_gravity(28.2 * kDeg, 50.0);
    const Vec3 phi = attitude_error(run.result.state.q_b_n, run.truth);
    EXPECT_NEAR(phi.x(), -acc_n.y() / g, 2.5e-5) << seed;
    EXPECT_NEAR(phi.y(), acc_n.x() / g, 2.5e-5) << seed;
    const double lat = 28.2 * kDeg;
    const double expected_heading = -eps_n.x() / (wgs84::kEarthRate * std::cos(lat)) + std::tan(lat) * phi.y();
    // Angle random walk leaves ARW / (w cos L sqrt(T)) = 8e-5 rad of heading noise after 13 min.
    EXPECT_NEAR(phi.z(), expected_heading, 3e-4) << seed;
    EXPECT_LT(std::abs(phi.z()), 3.0 * run.result.attitude_sigma.z()) << seed;
  }
}
