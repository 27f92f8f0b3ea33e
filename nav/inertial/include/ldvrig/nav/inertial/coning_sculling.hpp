#pragma once
// Coning and sculling corrections from the current IMU sample and up to five before it (the
// "one plus N previous samples" algorithms of Ignagni and Savage): the body's rotation vector
// and its specific-force velocity increment over the current interval.
//
// The corrections are sums of cross products, c_j (dtheta_{k-j} x dtheta_k) for coning and
// c_j (dtheta_{k-j} x dv_k + dv_{k-j} x dtheta_k) for sculling (Savage's equivalence: one set of
// coefficients for both). Order N's coefficients match the exact correction under classic coning
// up to lambda^(2N+1), lambda the coning angle per interval: at a 10 Hz IMU under 1.5 Hz coning
// (lambda 0.94) order 1 (the two-sample 1/12) leaves 17 % of the coning drift, order 5 0.02 %.
// The coefficients assume equal intervals: a sample whose interval differs from the ones held
// by more than 10 % starts the history again from the sample before it (order 1).
#include <array>
#include <cstddef>

#include "ldvrig/nav/earth/nav_state.hpp"

namespace ldvrig::nav {

class ConingSculling {
 public:
  static constexpr std::size_t kMaxOrder = 5;
  // order: how many previous samples the corrections use at most (1 to kMaxOrder).
  explicit ConingSculling(std::size_t order = kMaxOrder);

  // The body's rotation vector over cur's interval, cur following the samples held.
  Vec3 rotation(const ImuSample& cur) const;
  // The specific-force velocity increment in b over cur's interval: cur.dv with the rotation
  // (dtheta x dv / 2) and sculling corrections.
  Vec3 sculled_velocity(const ImuSample& cur) const;
  // The weighted sums of the samples held that the corrections of a sample ending at t use:
  // rotation = dtheta + w.dtheta x dtheta. For the inverse mechanization.
  struct Weighted {
    Vec3 dtheta = Vec3::Zero();
    Vec3 dv = Vec3::Zero();
  };
  Weighted weighted(double t) const;

  // cur becomes the newest sample held.
  void push(const ImuSample& cur);
  void clear() { held_count_ = 0; }
  std::size_t held() const { return held_count_; }

 private:
  std::size_t order_;
  std::array<ImuSample, kMaxOrder> held_{};  // newest first
  std::size_t held_count_ = 0;
};

}  // namespace ldvrig::nav
