#include "ldvrig/nav/importers/static_period_finder.hpp"

#include <numbers>

namespace ldvrig::nav {

void StaticPeriodFinder::add(const ImuSample& s) {
  if (static_s_) return;
  if (!first_t_) {  // the first sample has no interval of its own: it starts the clock
    first_t_ = last_t_ = window_start_ = s.t;
    return;
  }
  window_dtheta_ += s.dtheta;
  window_dv_ += s.dv;
  window_s_ += s.t - last_t_;
  last_t_ = s.t;
  if (window_s_ >= kWindowS) close_window();
}

void StaticPeriodFinder::close_window() {
  const Vec3 rate = window_dtheta_ / window_s_, force = window_dv_ / window_s_;
  if (rest_windows_ > 0) {
    const double n = rest_windows_;
    const bool moved = (force - rest_force_sum_ / n).norm() > kForceStepMps2 ||
                       (rate - rest_rate_sum_ / n).norm() > kRateStepDegS * std::numbers::pi / 180.0;
    if (moved) {
      static_s_ = window_start_ - kMarginS - *first_t_;
      return;
    }
  }
  rest_rate_sum_ += rate;
  rest_force_sum_ += force;
  ++rest_windows_;
  window_start_ = last_t_;
  window_dtheta_.setZero();
  window_dv_.setZero();
  window_s_ = 0.0;
}

}  // namespace ldvrig::nav
