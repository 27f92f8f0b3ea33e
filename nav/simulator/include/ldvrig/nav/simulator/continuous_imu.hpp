#pragma once
// What ideal integrating gyros and accelerometers put out over a continuous true motion: the
// angle increment is the integral of omega_ib_b, the velocity increment that of the specific
// force f_b, both by Simpson's rule on sub-steps well above the IMU's rate, and the true position
// moves by the velocity's integral on the same sub-steps. Unlike the inverse mechanization, these
// increments know nothing of the mechanization's algorithm, so its coning, sculling and
// integration errors show against the truth.
//
// With Earth rate omega_ie, transport rate omega_en and gravity g in n:
//   omega_ib_b = omega_nb_b + C_n_b (omega_ie + omega_en)
//   f_b = C_n_b (dv_n/dt + (2 omega_ie + omega_en) x v_n - g)
// and, by parts (dC_n_b/dt = -omega_nb_b x C_n_b), without differentiating the velocity:
//   int f_b dt = [C_n_b v_n] + int (omega_nb_b x C_n_b v_n + C_n_b ((2 omega_ie + omega_en) x v_n - g)) dt.
#include <functional>
#include <vector>

#include "ldvrig/nav/earth/nav_state.hpp"

namespace ldvrig::nav {

// The body's true motion at one time.
struct BodyMotion {
  Mat3 C_b_n;
  Vec3 omega_nb_b;  // rad/s, the rate of b relative to n, in b
  Vec3 v_n;         // m/s, ENU
};
using BodyTrajectory = std::function<BodyMotion(double t)>;

class ContinuousImu {
 public:
  // substeps: Simpson sub-intervals per IMU interval (at least 1). breakpoints: sorted times where
  // the motion's rate or acceleration may jump (a route's segment ends); sub-steps end there, as
  // Simpson's rule across a jump errs by the jump times the sub-step, and such errors add up.
  ContinuousImu(BodyTrajectory trajectory, const Geodetic& start, double t0, int substeps, std::vector<double> breakpoints = {});

  // The increments over (current t, t]; state() is then the truth at t.
  ImuSample next(double t);
  const NavState& state() const { return state_; }

 private:
  // The integrands at one time, with Earth's terms at lat and pos.
  struct Node {
    double t;
    BodyMotion m;
    Vec3 v_b;           // C_n_b v_n
    Vec3 rate_b;        // omega_ib_b
    Vec3 force_term_b;  // the integrand of the specific force's integral by parts
  };
  Node node(double t, const LatitudeTerms& lat, const Geodetic& pos) const;
  // Simpson's rule over (last_.t, to] in n sub-steps, added to the sums; last_ ends at to.
  void integrate(double to, int n, bool to_breakpoint, const LatitudeTerms& lat, const Geodetic& pos, Vec3& dtheta, Vec3& force,
                 Vec3& moved);

  BodyTrajectory trajectory_;
  int substeps_;
  std::vector<double> breakpoints_;
  std::size_t next_breakpoint_ = 0;
  Node last_;
  NavState state_;
};

}  // namespace ldvrig::nav
