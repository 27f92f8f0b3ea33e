#pragma once
// Error-free IMU increments from a sampled trajectory, by running the mechanization of
// insmech.hpp backwards: each increment is the one that carries the mechanization from the true
// state at t_{k-1} exactly onto the true state at t_k. Such increments are consistent with the
// mechanization to rounding whatever the motion, so they hide its coning and sculling errors:
// tests use them where they need that exactness (the error model, the alignment at rest); the
// drive simulator integrates its continuous motion instead (continuous_imu.hpp).
//
// The true positions must come from position_update() over the true velocities, so that
// position, velocity and attitude are one consistent trajectory.
#include "ldvrig/nav/inertial/insmech.hpp"

namespace ldvrig::nav {

class InverseMechanization {
 public:
  explicit InverseMechanization(const NavState& initial);

  // The increments over (current t, truth.t]; then truth becomes the current state.
  ImuSample next(const NavState& truth);

 private:
  NavState cur_;
  NavState prev_;
  ConingSculling history_;
};

}  // namespace ldvrig::nav
