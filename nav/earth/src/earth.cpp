#include "ldvrig/nav/earth/earth.hpp"

#include <cmath>
#include <numbers>

namespace ldvrig::nav {

Radii radii_of_curvature(double lat) { return radii_of_curvature_from_sin(std::sin(lat)); }

double normal_gravity(double lat, double h) { return ellipsoid_at(latitude_terms(lat), h).gravity; }

EllipsoidAt ellipsoid_at(const LatitudeTerms& lat, double h) {
  constexpr double kGammaEquator = 9.7803253359;
  constexpr double kSomiglianaK = 0.00193185265241;
  constexpr double a = wgs84::kSemiMajor;
  constexpr double f = wgs84::kFlattening;
  constexpr double b = a * (1.0 - f);
  constexpr double m = wgs84::kEarthRate * wgs84::kEarthRate * a * a * b / wgs84::kGM;
  const double s2 = lat.sin * lat.sin, inv_w = lat.inv_w;
  const double g0 = kGammaEquator * (1.0 + kSomiglianaK * s2) * inv_w;
  return {radii_from_inverse_w(inv_w), g0 * (1.0 - 2.0 / a * (1.0 + f + m - 2.0 * f * s2) * h + h * h * (3.0 / (a * a)))};
}

Vec3 earth_rate_n(double lat) {
  return {0.0, wgs84::kEarthRate * std::cos(lat), wgs84::kEarthRate * std::sin(lat)};
}

Vec3 transport_rate_n(const Geodetic& p, const Vec3& v_n) {
  const Radii r = radii_of_curvature(p.lat);
  const double rn = r.normal + p.h;
  return {-v_n.y() / (r.meridian + p.h), v_n.x() / rn, v_n.x() * std::tan(p.lat) / rn};
}

double wrap_longitude(double lon) {
  constexpr double kPi = std::numbers::pi;
  // Every position update calls this: the common case is a single comparison.
  if (lon > kPi || lon <= -kPi) lon = std::remainder(lon, 2.0 * kPi);
  return lon == -kPi ? kPi : lon;
}

double longitude_difference(double b, double a) { return wrap_longitude(b - a); }

Vec3 enu_offset(const Geodetic& a, const Geodetic& b) {
  const Radii r = radii_of_curvature(a.lat);
  return {longitude_difference(b.lon, a.lon) * (r.normal + a.h) * std::cos(a.lat), (b.lat - a.lat) * (r.meridian + a.h), b.h - a.h};
}

Geodetic displace(const Geodetic& p, const Vec3& enu) {
  const Radii r = radii_of_curvature(p.lat);
  return {p.lat + enu.y() / (r.meridian + p.h), wrap_longitude(p.lon + enu.x() / ((r.normal + p.h) * std::cos(p.lat))),
          p.h + enu.z()};
}

}  // namespace ldvrig::nav
