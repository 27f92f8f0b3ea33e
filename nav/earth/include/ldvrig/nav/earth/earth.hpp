#pragma once
// The WGS-84 Earth: radii of curvature, normal gravity with height, Earth rate and transport
// rate, all in the local level East-North-Up frame n.
#include <cmath>

#include "ldvrig/nav/earth/rotation.hpp"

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

// What the mechanization needs of a latitude: its sine and cosine, and 1/w = 1/sqrt(1 - e^2
// sin^2), which gives both radii and gravity. An epoch needs them at its start, at mid-interval
// and at its end, which lie microradians apart: one sincos, one square root and one division
// give all three, the others by series (shifted).
struct LatitudeTerms {
  double sin = 0.0;
  double cos = 1.0;
  double inv_w = 1.0;
};
inline LatitudeTerms latitude_terms(double lat) {
  const double s = std::sin(lat);
  return {s, std::cos(lat), 1.0 / std::sqrt(1.0 - wgs84::kEcc2 * (s * s))};
}
// The terms of lat + d from t, those of lat. Below 1e-4 rad cos d = 1 - d^2/2 and sin d = d - d^3/6
// are exact in double (the next terms are below 5e-18), and so is 1/w from the series of
// (1 + x)^(-1/2) to x^2, x being w^2's relative change (at most 1.4e-6 here); beyond, directly.
inline LatitudeTerms shifted(const LatitudeTerms& t, double lat, double d) {
  if (std::abs(d) >= 1e-4) return latitude_terms(lat + d);
  // cos d - 1 kept apart from the 1: rounded against 1 it would lose the same bits every epoch.
  const double cos_d_minus_1 = -0.5 * d * d, sin_d = d - d * d * d * (1.0 / 6);
  const double s = t.sin + (t.sin * cos_d_minus_1 + t.cos * sin_d);
  const double x = -wgs84::kEcc2 * (s - t.sin) * (s + t.sin) * t.inv_w * t.inv_w;
  return {s, t.cos + (t.cos * cos_d_minus_1 - t.sin * sin_d), t.inv_w + t.inv_w * (-0.5 * x + 0.375 * x * x)};
}

// The terms of a vehicle's latitude, epoch after epoch: each from the last by shifted() (no
// sine, no square root on the path from one epoch's position to the next's), and afresh every
// kFresh epochs, so that the series' roundings (1e-16 each) never add up to more than 1e-14.
class LatitudeTrack {
 public:
  static constexpr unsigned kFresh = 128;
  const LatitudeTerms& at(double lat) {
    terms_ = (++since_fresh_ < kFresh) ? shifted(terms_, lat_, lat - lat_) : latitude_terms(lat);
    if (since_fresh_ >= kFresh) since_fresh_ = 0;
    lat_ = lat;
    return terms_;
  }
  // Those of the last call's latitude.
  const LatitudeTerms& terms() const { return terms_; }

 private:
  double lat_ = 0.0;
  LatitudeTerms terms_ = latitude_terms(0.0);
  unsigned since_fresh_ = kFresh - 1;  // the first call computes afresh
};

// Both radii and gravity at a latitude and height, for the mechanization's hot path.
struct EllipsoidAt {
  Radii radii;
  double gravity = 0.0;
};
EllipsoidAt ellipsoid_at(const LatitudeTerms& lat, double h);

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

// Longitude in (-pi, pi]: a drive across the 180th meridian goes from +pi to -pi.
double wrap_longitude(double lon);
// b - a the short way round, in (-pi, pi].
double longitude_difference(double b, double a);

// East, north, up offset of b relative to a, in m, on the local tangent at a (small offsets).
Vec3 enu_offset(const Geodetic& a, const Geodetic& b);

// Displaces a position by a small ENU offset in m (inverse of enu_offset to first order).
Geodetic displace(const Geodetic& p, const Vec3& enu);

}  // namespace ldvrig::nav
