#pragma once
// Strapdown mechanization in ENU from angle and velocity increments: multi-sample coning and
// sculling corrections (coning_sculling.hpp), the rotation of the navigation frame over each interval, normal
// gravity with height, Coriolis and transport rate. The order within one update is that of
// KF-GINS: velocity (with mid-interval terms extrapolated from the two previous epochs), then
// position (trapezoidal), then attitude (with mid-interval terms from the new position).
//
// The simulator's inverse mechanization (tests' exact increments) inverts exactly these steps,
// so the pieces are public: one algorithm, used forwards and backwards.
#include "ldvrig/nav/earth/nav_state.hpp"
#include "ldvrig/nav/inertial/coning_sculling.hpp"

namespace ldvrig::nav {

// What the n frame does at a position and velocity: Earth rate, transport rate, gravity, and
// the velocity itself (for the Coriolis term).
struct FrameRates {
  Vec3 omega_ie_n;
  Vec3 omega_en_n;
  Vec3 gravity_n;
  Vec3 v_n;
};
// lat: the terms of p.lat.
FrameRates frame_rates(const Geodetic& p, const LatitudeTerms& lat, const Vec3& v_n);
FrameRates frame_rates(const Geodetic& p, const Vec3& v_n);

// Mid-interval position and velocity extrapolated from the last two epochs (1.5 a - 0.5 b);
// last_lat: the terms of last's latitude, which an epoch computes once.
FrameRates extrapolated_mid_rates(const NavState& last, const NavState& before_last, const LatitudeTerms& last_lat);
FrameRates extrapolated_mid_rates(const NavState& last, const NavState& before_last);
// Mid-interval position and velocity interpolated between two epochs; a_lat as above, for a.
FrameRates interpolated_mid_rates(const NavState& a, const NavState& b, const LatitudeTerms& a_lat);
FrameRates interpolated_mid_rates(const NavState& a, const NavState& b);

// v_k from v_{k-1}: the specific-force increment rotated into n (with the half rotation of n
// over the interval), plus gravity and Coriolis over dt.
Vec3 velocity_update(const NavState& last, const FrameRates& mid, const Vec3& dv_b, double dt);
// Trapezoidal position update from the velocities at both ends of the interval.
// p_lat: the terms of p.lat.
Geodetic position_update(const Geodetic& p, const LatitudeTerms& p_lat, const Vec3& v_prev, const Vec3& v_cur, double dt);
Geodetic position_update(const Geodetic& p, const Vec3& v_prev, const Vec3& v_cur, double dt);
// q_k = q(n(k-1) -> n(k)) * q_{k-1} * q(b(k) -> b(k-1)).
Quat attitude_update(const Quat& q_b_n, const Vec3& body_rotation, const FrameRates& mid, double dt);

// The body's mean rate over a sample relative to n, in b: the gyros' less the Earth's and the
// transport rate. A point on the vehicle moves over the ground with it (omega_nb x lever arm);
// with the gyros' own rate the Earth's 5e-5 rad/s would move a point 1.5 m away by 7e-5 m/s.
Vec3 rate_over_ground_b(const ImuSample& s, double dt, const Quat& q_b_n, const FrameRates& f);

// The sample with the gyro and accelerometer biases (rad/s, m/s^2, in b) taken out.
ImuSample without_biases(const ImuSample& s, const Vec3& gyro_bias, const Vec3& accel_bias, double dt);

// The mechanization as a running integrator.
class Strapdown {
 public:
  // history: the IMU samples that ended at initial.t, if known (for coning and sculling).
  explicit Strapdown(const NavState& initial, const ConingSculling& history = ConingSculling());

  // Advances to sample.t; sample must be later than the current state.
  void update(const ImuSample& sample);

  const NavState& state() const { return cur_; }
  const ConingSculling& history() const { return history_; }
  // The terms of the latitude the last update started from: a caller's gravity or radii for that
  // epoch, without a track of its own (the latitude moves 3e-8 rad in an epoch at 20 m/s).
  const LatitudeTerms& latitude_terms() const { return lat_track_.terms(); }
  // Replaces the current state (closed-loop corrections, vertical channel aiding); the
  // extrapolation history keeps the previous epoch.
  void set_state(const NavState& s) { cur_ = s; }

 private:
  NavState cur_;
  NavState prev_;
  ConingSculling history_;
  LatitudeTrack lat_track_;
};

}  // namespace ldvrig::nav
