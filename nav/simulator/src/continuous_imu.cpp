#include "ldvrig/nav/simulator/continuous_imu.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ldvrig/nav/inertial/insmech.hpp"

namespace ldvrig::nav {

ContinuousImu::ContinuousImu(BodyTrajectory trajectory, const Geodetic& start, double t0, int substeps, std::vector<double> breakpoints)
    : trajectory_(std::move(trajectory)), substeps_(substeps), breakpoints_(std::move(breakpoints)) {
  if (substeps < 1) throw std::invalid_argument("continuous IMU: at least one sub-step per interval");
  if (!std::is_sorted(breakpoints_.begin(), breakpoints_.end())) throw std::invalid_argument("continuous IMU: breakpoints must be sorted");
  while (next_breakpoint_ < breakpoints_.size() && breakpoints_[next_breakpoint_] <= t0) ++next_breakpoint_;
  last_ = node(t0, latitude_terms(start.lat), start);
  state_ = {t0, Quat(last_.m.C_b_n), last_.m.v_n, start};
}

ContinuousImu::Node ContinuousImu::node(double t, const LatitudeTerms& lat, const Geodetic& pos) const {
  Node n{t, trajectory_(t), {}, {}, {}};
  // Earth's terms at the interval's start: within one interval they change by 1e-9 of themselves.
  const FrameRates f = frame_rates(pos, lat, n.m.v_n);
  const Mat3 C_n_b = n.m.C_b_n.transpose();
  n.v_b = C_n_b * n.m.v_n;
  n.rate_b = n.m.omega_nb_b + C_n_b * (f.omega_ie_n + f.omega_en_n);
  n.force_term_b = n.m.omega_nb_b.cross(n.v_b) + C_n_b * ((2.0 * f.omega_ie_n + f.omega_en_n).cross(n.m.v_n) - f.gravity_n);
  return n;
}

void ContinuousImu::integrate(double to, int n, bool to_breakpoint, const LatitudeTerms& lat, const Geodetic& pos, Vec3& dtheta,
                              Vec3& force, Vec3& moved) {
  const double from = last_.t, h = (to - from) / n;
  for (int i = 0; i < n; ++i) {
    const bool last = i + 1 == n;
    const double b_t = last ? to : from + (i + 1) * h;
    const Node mid = node(0.5 * (last_.t + b_t), lat, pos);
    // At a breakpoint the piece ends with the motion's limit from before it.
    Node b = node(last && to_breakpoint ? std::nextafter(to, -HUGE_VAL) : b_t, lat, pos);
    b.t = b_t;
    const double w = (b_t - last_.t) / 6.0;
    dtheta += w * (last_.rate_b + 4.0 * mid.rate_b + b.rate_b);
    force += w * (last_.force_term_b + 4.0 * mid.force_term_b + b.force_term_b);
    moved += w * (last_.m.v_n + 4.0 * mid.m.v_n + b.m.v_n);
    last_ = b;
  }
}

ImuSample ContinuousImu::next(double t) {
  if (!(t > last_.t)) throw std::invalid_argument("continuous IMU: time must advance");
  const double t0 = last_.t, h = (t - t0) / substeps_;
  const Geodetic start = state_.pos;
  const LatitudeTerms lat = latitude_terms(start.lat);
  const Vec3 v_b0 = last_.v_b;
  Vec3 dtheta = Vec3::Zero(), force = Vec3::Zero(), moved = Vec3::Zero();
  // Pieces between the breakpoints inside the interval, each in sub-steps of at most about h.
  for (; next_breakpoint_ < breakpoints_.size() && breakpoints_[next_breakpoint_] <= t; ++next_breakpoint_) {
    const double b = breakpoints_[next_breakpoint_];
    if (b <= last_.t) continue;
    integrate(b, std::max(1, static_cast<int>(std::ceil((b - last_.t) / h))), true, lat, start, dtheta, force, moved);
    last_ = node(b, lat, start);  // the next piece starts with the limit from after it
  }
  if (t > last_.t) integrate(t, std::max(1, static_cast<int>(std::ceil((t - last_.t) / h - 1e-9))), false, lat, start, dtheta, force, moved);
  // The position from the interval's displacement at once.
  const Vec3 mean_v = moved / (t - t0);
  state_ = {t, Quat(last_.m.C_b_n), last_.m.v_n, position_update(start, lat, mean_v, mean_v, t - t0)};
  return {t, dtheta, last_.v_b - v_b0 + force};
}

}  // namespace ldvrig::nav
