#include "ldvrig/nav/earth/earth.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

TEST(Earth, ShiftedLatitudeTermsAreTheDirectOnesToTheLastBits) {
  for (double lat_deg : {-89.0, -45.0, 0.0, 28.2, 60.0, 89.9}) {
    const double lat = lat_deg * kDeg;
    const LatitudeTerms t = latitude_terms(lat);
    for (double d : {0.0, 1e-12, -3e-9, 5e-7, -2e-5, 9.9e-5, 1e-4, -0.3}) {
      const LatitudeTerms s = shifted(t, lat, d), direct = latitude_terms(lat + d);
      EXPECT_NEAR(s.sin, direct.sin, 4e-16) << lat_deg << " " << d;
      EXPECT_NEAR(s.cos, direct.cos, 4e-16) << lat_deg << " " << d;
      EXPECT_NEAR(s.inv_w, direct.inv_w, 4e-16) << lat_deg << " " << d;
    }
  }
}

TEST(Earth, ALatitudeTrackStaysOnTheDirectTermsOverAWholeDrive) {
  // A million epochs at 30 m/s northwards (5e-8 rad an epoch), then a jump (a closed-loop correction).
  LatitudeTrack track;
  double lat = 28.2 * kDeg, worst = 0.0;
  for (int k = 0; k < 1'000'000; ++k, lat += 4.7e-8) {
    const LatitudeTerms& t = track.at(lat);
    const LatitudeTerms direct = latitude_terms(lat);
    worst = std::max({worst, std::abs(t.sin - direct.sin), std::abs(t.cos - direct.cos), std::abs(t.inv_w - direct.inv_w)});
  }
  EXPECT_LT(worst, 1e-14);
  const LatitudeTerms jumped = track.at(-0.5);
  EXPECT_NEAR(jumped.sin, std::sin(-0.5), 1e-16);
}

TEST(Earth, LongitudeWrapsAtTheAntimeridian) {
  constexpr double kPi = std::numbers::pi;
  EXPECT_DOUBLE_EQ(wrap_longitude(kPi + 0.1), -kPi + 0.1);
  EXPECT_DOUBLE_EQ(wrap_longitude(-kPi - 0.1), kPi - 0.1);
  EXPECT_DOUBLE_EQ(wrap_longitude(-kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_longitude(0.5), 0.5);
  EXPECT_NEAR(longitude_difference(-kPi + 1e-4, kPi - 1e-4), 2e-4, 1e-15);
  // 20 m apart across the meridian, as 20 m apart anywhere else.
  const Geodetic west{0.5, kPi - 1e-6, 10.0};
  const Geodetic east = displace(west, Vec3(20.0, 0.0, 0.0));
  EXPECT_LT(east.lon, 0.0);
  EXPECT_NEAR(enu_offset(west, east).x(), 20.0, 1e-9);
  EXPECT_NEAR(enu_offset(east, west).x(), -20.0, 1e-6);
}
