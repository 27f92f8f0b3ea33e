#pragma once
// The WGS-84 Earth: radii of curvature, normal gravity with height, Earth rate and transport
// rate, all in the local level East-North-Up frame n.
#include <cmath>

#include "ldvrig/nav/rotation.hpp"

namespace ldvrig::nav {

namespace wgs84 {
inline constexpr double kSemiMajor = 6378137.0;                  // m
inline constexpr double kFlattening = 1.0 / 298.257223563;
inline constexpr double kEcc2 = kFlattening * (2.0 - kFlattening);
inline constexpr double kEarthRate = 7.2921151467e-5;             // rad/s
inline constexpr double kGM = 3.986004418e14;                     // m^3/s^2
}  // namespace wgs84

// Geodetic position: latitude and longitude in rad, height above the ellipsoid in m.
struct Geodetic {
  double lat = 0.0;
  double lon = 0.0;
  double h = 0.0;
};

struct Radii {
  double meridian = 0.0;  // R_M, north-south
  double normal = 0.0;    // R_N, east-west (prime vertical)
};

Radii radii_of_curvature(double lat);

// Somigliana's normal gravity on the ellipsoid with the second-order free-air correction.
double normal_gravity(double lat, double h);

// The same two from the sine of the latitude, for the mechanization's hot path, which has it
// already: one sine and cosine of the latitude serve every term of an epoch, and one square
// root and one division both radii and gravity.
struct EllipsoidAt {
  Radii radii;
  double gravity = 0.0;
};
EllipsoidAt ellipsoid_at(double sin_lat, double h);

// Both radii from 1 / sqrt(1 - e^2 sin^2 L), which gravity shares.
inline Radii radii_from_inverse_w(double inv_w) {
  return {wgs84::kSemiMajor * (1.0 - wgs84::kEcc2) * inv_w * inv_w * inv_w, wgs84::kSemiMajor * inv_w};
}
inline Radii radii_of_curvature_from_sin(double sin_lat) {
  return radii_from_inverse_w(1.0 / std::sqrt(1.0 - wgs84::kEcc2 * (sin_lat * sin_lat)));
}

// Earth rate in n: (0, w cos L, w sin L).
Vec3 earth_rate_n(double lat);

// Rotation of n relative to e caused by moving over the curved Earth at v_n (ENU).
Vec3 transport_rate_n(const Geodetic& p, const Vec3& v_n);

// East, north, up offset of b relative to a, in m, on the local tangent at a (small offsets).
Vec3 enu_offset(const Geodetic& a, const Geodetic& b);

// Displaces a position by a small ENU offset in m (inverse of enu_offset to first order).
Geodetic displace(const Geodetic& p, const Vec3& enu);

}  // namespace ldvrig::nav
