#include "ldvrig/nav/simulator/sensor_models.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

using namespace ldvrig::nav;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

TEST(SensorModels, ImuBiasesHaveTheSpecifiedMagnitudeAndNoiseItsDensity) {
  ImuSpec spec;
  ImuErrorModel m(spec, 42);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::abs(m.errors().gyro_bias[i]), 0.003 * kDeg / 3600.0, 1e-20);
    EXPECT_NEAR(std::abs(m.errors().accel_bias[i]), 50e-6 * 9.80665, 1e-15);
  }
  // The mean of many increments is the bias; their spread is ARW * sqrt(dt).
  const double dt = 0.01;
  const int n = 200000;
  double sum = 0.0, sum2 = 0.0;
  for (int k = 0; k < n; ++k) {
    const double x = m.apply({}, dt).dtheta.x() - m.errors().gyro_bias.x() * dt;
    sum += x;
    sum2 += x * x;
  }
  const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  EXPECT_NEAR(sd, m.errors().arw * std::sqrt(dt), 0.01 * m.errors().arw * std::sqrt(dt));
}

TEST(SensorModels, LdvDropoutsComeInBurstsAtTheRequestedShare) {
  LdvSimSpec spec;
  spec.dropout_fraction = 0.05;
  spec.dropout_mean_samples = 20.0;
  LdvSimulator ldv(spec, 3);
  int invalid = 0, bursts = 0;
  bool was_invalid = false;
  const int n = 400000;
  for (int k = 0; k < n; ++k) {
    const LdvSample s = ldv.sample(k * 0.01, Vec3(0, 10, 0));
    if (!s.valid) {
      ++invalid;
      if (!was_invalid) ++bursts;
    }
    was_invalid = !s.valid;
  }
  EXPECT_NEAR(static_cast<double>(invalid) / n, 0.05, 0.006);
  EXPECT_NEAR(static_cast<double>(invalid) / bursts, 20.0, 2.0);
}

TEST(SensorModels, GnssOutagesAndOutliers) {
  GnssSpec spec;
  spec.outages = {{100.0, 300.0}};
  spec.outlier_fraction = 0.01;
  GnssSimulator g(spec, 5);
  EXPECT_FALSE(g.in_outage(99.9));
  EXPECT_TRUE(g.in_outage(100.0));
  EXPECT_TRUE(g.in_outage(399.9));
  EXPECT_FALSE(g.in_outage(400.0));
  const Geodetic truth{0.5, 2.0, 10.0};
  int outliers = 0;
  double sum2_up = 0.0;
  const int n = 50000;
  for (int k = 0; k < n; ++k) {
    const Vec3 e = enu_offset(truth, g.fix(k * 0.1, truth).pos);
    if (e.head<2>().norm() > 10.0) ++outliers;
    sum2_up += e.z() * e.z();
  }
  EXPECT_NEAR(outliers / static_cast<double>(n), 0.01, 0.002);
  EXPECT_NEAR(std::sqrt(sum2_up / n), 0.02, 0.001);
}

TEST(SensorModels, TheOdometerScalesSlipsQuantizesAndNeverGoesBackwards) {
  OdometerSimSpec spec;
  spec.noise_mps = 0.0;
  spec.quantum_mps = 0.0;
  OdometerSimulator exact(spec, 7);
  // Cruising: (1 + scale) times the road speed; accelerating at 2 m/s^2: 0.4 % more (slip).
  EXPECT_NEAR(exact.sample(1.0, 10.0, 0.0).speed_mps, 10.2, 1e-12);
  EXPECT_NEAR(exact.sample(1.1, 10.0, 2.0).speed_mps, 10.2 * 1.004, 1e-12);
  EXPECT_NEAR(exact.sample(1.2, 10.0, -2.0).speed_mps, 10.2 * 0.996, 1e-12);
  spec.quantum_mps = 0.25;
  OdometerSimulator coarse(spec, 7);
  const OdometerSample q = coarse.sample(2.0, 10.0, 0.0);
  EXPECT_DOUBLE_EQ(q.speed_mps, 10.25);  // 10.2 to the nearest 0.25
  EXPECT_DOUBLE_EQ(q.t, 2.0);
  EXPECT_TRUE(q.valid);
  // Standing, its noise would dip below zero: a wheel-speed sensor reports no negative speed.
  spec.noise_mps = 0.05;
  spec.quantum_mps = 0.0;
  OdometerSimulator noisy(spec, 7);
  double sum = 0.0, sum2 = 0.0, lowest = 1.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    lowest = std::min(lowest, noisy.sample(k, 0.0, 0.0).speed_mps);
    const double x = noisy.sample(k, 20.0, 0.0).speed_mps - 20.4;
    sum += x;
    sum2 += x * x;
  }
  EXPECT_EQ(lowest, 0.0);
  EXPECT_NEAR(sum / n, 0.0, 0.002);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.05, 0.002);
}
