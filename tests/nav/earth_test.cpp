#include "ldvrig/nav/earth.hpp"

#include <gtest/gtest.h>

#include <numbers>

using namespace ldvrig::nav;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

TEST(Earth, RadiiAtEquatorAndPole) {
  const Radii eq = radii_of_curvature(0.0);
  EXPECT_NEAR(eq.normal, 6378137.0, 1e-6);
  EXPECT_NEAR(eq.meridian, 6335439.327, 1e-3);
  const Radii pole = radii_of_curvature(90.0 * kDeg);
  EXPECT_NEAR(pole.normal, pole.meridian, 1e-6);
  EXPECT_NEAR(pole.normal, 6399593.626, 1e-3);
}

TEST(Earth, NormalGravityMatchesWgs84Values) {
  EXPECT_NEAR(normal_gravity(0.0, 0.0), 9.7803253359, 1e-9);
  EXPECT_NEAR(normal_gravity(90.0 * kDeg, 0.0), 9.8321849378, 1e-8);
  // Free-air gradient near the surface: about -3.086e-6 m/s^2 per m.
  const double gradient = (normal_gravity(45.0 * kDeg, 100.0) - normal_gravity(45.0 * kDeg, 0.0)) / 100.0;
  EXPECT_NEAR(gradient, -3.086e-6, 0.01e-6);
}

TEST(Earth, TransportRateOfEastwardMotionTiltsAboutNorth) {
  const Geodetic p{30.0 * kDeg, 0.0, 0.0};
  const Vec3 w = transport_rate_n(p, Vec3(10.0, 0.0, 0.0));
  const Radii r = radii_of_curvature(p.lat);
  EXPECT_NEAR(w.x(), 0.0, 1e-18);
  EXPECT_NEAR(w.y(), 10.0 / r.normal, 1e-15);
  EXPECT_NEAR(w.z(), 10.0 * std::tan(p.lat) / r.normal, 1e-15);
  const Vec3 wn = transport_rate_n(p, Vec3(0.0, 10.0, 0.0));
  EXPECT_NEAR(wn.x(), -10.0 / r.meridian, 1e-15);
}

TEST(Earth, EnuOffsetInvertsDisplace) {
  const Geodetic p{28.2 * kDeg, 112.9 * kDeg, 50.0};
  const Vec3 d(123.4, -56.7, 8.9);
  EXPECT_LT((enu_offset(p, displace(p, d)) - d).norm(), 1e-9);
}
