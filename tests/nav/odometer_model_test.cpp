// The odometer's model: a speed and the non-holonomic constraints give the IMU's velocity, the
// simulator's side inverts it, and the Jacobian is that of the velocity's error for each parameter.
#include "ldvrig/nav/velocity_sensors/odometer_model.hpp"

#include <gtest/gtest.h>

#include <numbers>

using namespace ldvrig::nav;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

OdometerInstallation installed(double scale, double pitch_deg, double heading_deg) {
  return {{scale, pitch_deg * kDeg, heading_deg * kDeg}, Vec3(0.1, -1.5, -0.3)};
}
}  // namespace

TEST(OdometerModel, TheSpeedAndTheConstraintsGiveTheImusVelocityAndBack) {
  const InstalledOdometer odo(installed(0.004, 0.5, -1.0));
  const Vec3 rate(0.01, -0.02, 0.3);  // turning at 17 deg/s
  const Vec3 v_b = odo.velocity_b(12.0, rate);
  EXPECT_NEAR(odo.speed_of(v_b, rate), 12.0, 1e-12);
  // Heading misaligned by -1 deg: the vehicle's forward axis points to b's +x by sin(1 deg).
  const Vec3 at_axle = v_b + rate.cross(Vec3(0.1, -1.5, -0.3));
  EXPECT_NEAR(at_axle.x() / at_axle.y(), std::tan(1.0 * kDeg), 1e-12);
  EXPECT_NEAR(at_axle.norm(), 12.0 / 1.004, 1e-12);
}

// Each column of the Jacobian against the difference it predicts: the speed made with the true
// parameters, read with parameters a little off.
TEST(OdometerModel, TheJacobianIsThatOfTheVelocitysError) {
  const OdometerInstallation truth = installed(0.004, 0.5, -1.0);
  const Mat3 C_b_n = dcm_from_euler({2.0 * kDeg, -1.0 * kDeg, 40.0 * kDeg});
  const Vec3 rate(0.01, -0.02, 0.3);
  const double speed = 12.0;
  const Vec3 true_v_n = C_b_n * InstalledOdometer(truth).velocity_b(speed, rate);
  const double step = 1e-6;
  for (int k = 0; k < 3; ++k) {
    OdometerInstallation assumed = truth;
    double* p[3] = {&assumed.errors.scale, &assumed.errors.pitch, &assumed.errors.heading};
    *p[k] -= step;  // the truth minus the assumed is +step
    const OdometerVelocity computed = InstalledOdometer(assumed).velocity_with_jacobian(speed, C_b_n, rate);
    const Vec3 column = k == 0 ? computed.jacobian.scale : k == 1 ? computed.jacobian.pitch : computed.jacobian.heading;
    EXPECT_LT(((computed.v_n - true_v_n) - column * step).norm(), 1e-10) << k;
    EXPECT_GT(column.norm() * step, 1e-6) << k;  // each parameter moves the velocity
  }
}
