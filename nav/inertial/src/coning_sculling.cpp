#include "ldvrig/nav/inertial/coning_sculling.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ldvrig::nav {

namespace {

// Row N-1: the coefficients c_1..c_N of order N, from the Taylor conditions
// sum_j c_j 2 (1 - cos l) sin(j l) = (l - sin l) / 2 up to l^(2N+1); row 0 is the classic 1/12.
constexpr double kCoefficients[ConingSculling::kMaxOrder][ConingSculling::kMaxOrder] = {
    {1.0 / 12},
    {7.0 / 60, -1.0 / 60},
    {113.0 / 840, -13.0 / 420, 1.0 / 280},
    {367.0 / 2520, -53.0 / 1260, 1.0 / 120, -1.0 / 1260},
    {4247.0 / 27720, -703.0 / 13860, 61.0 / 4620, -31.0 / 13860, 1.0 / 5544},
};

constexpr double kIntervalTolerance = 0.1;  // relative: intervals this close count as equal

bool same_interval(double a, double b) { return std::abs(a - b) <= kIntervalTolerance * std::max(a, b); }

}  // namespace

ConingSculling::ConingSculling(std::size_t order) : order_(order) {
  if (order < 1 || order > kMaxOrder) throw std::invalid_argument("coning and sculling: order must be 1 to 5");
}

ConingSculling::Weighted ConingSculling::weighted(double t) const {
  Weighted w;
  if (held_count_ == 0) return w;
  // The previous samples the coefficients may use: those at the current sample's interval.
  std::size_t n = 1;
  const double interval = t - held_[0].t;
  if (held_count_ >= 2 && same_interval(interval, held_[0].t - held_[1].t)) n = std::min(held_count_, order_);
  const double* c = kCoefficients[n - 1];
  for (std::size_t j = 0; j < n; ++j) {
    w.dtheta += c[j] * held_[j].dtheta;
    w.dv += c[j] * held_[j].dv;
  }
  return w;
}

Vec3 ConingSculling::rotation(const ImuSample& cur) const {
  return cur.dtheta + weighted(cur.t).dtheta.cross(cur.dtheta);
}

Vec3 ConingSculling::sculled_velocity(const ImuSample& cur) const {
  const Weighted w = weighted(cur.t);
  return cur.dv + 0.5 * cur.dtheta.cross(cur.dv) + w.dtheta.cross(cur.dv) + w.dv.cross(cur.dtheta);
}

void ConingSculling::push(const ImuSample& cur) {
  // A new interval length: only the sample before it stays (order 1, as weighted() uses it).
  if (held_count_ >= 2 && !same_interval(cur.t - held_[0].t, held_[0].t - held_[1].t)) held_count_ = 1;
  for (std::size_t j = std::min(held_count_, kMaxOrder - 1); j > 0; --j) held_[j] = held_[j - 1];
  held_[0] = cur;
  held_count_ = std::min(held_count_ + 1, kMaxOrder);
}

}  // namespace ldvrig::nav
