#include "ldvrig/nav/inertial/insmech.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ldvrig/nav/simulator/inverse_mechanization.hpp"
#include "trajectories.hpp"

using namespace ldvrig::nav;

namespace {
const Geodetic kStart = ldvrig::test::kChangsha;
using ldvrig::test::wild_trajectory;
}  // namespace

TEST(Insmech, TheMechanizationRetracesTheInverseMechanizationsIncrementsExactly) {
  const double dt = 0.01;
  NavState truth = wild_trajectory(0.0, nullptr);
  InverseMechanization synth(truth);
  Strapdown ins(truth);
  double worst_pos = 0.0, worst_att = 0.0, worst_vel = 0.0;
  for (int k = 1; k <= 60000; ++k) {  // ten minutes
    const NavState next = wild_trajectory(k * dt, &truth);
    ins.update(synth.next(next));
    truth = next;
    worst_pos = std::max(worst_pos, enu_offset(truth.pos, ins.state().pos).norm());
    worst_vel = std::max(worst_vel, (truth.v_n - ins.state().v_n).norm());
    worst_att = std::max(worst_att, rotvec_from_quat(truth.q_b_n.conjugate() * ins.state().q_b_n).norm());
  }
  EXPECT_LT(worst_pos, 1e-6);
  EXPECT_LT(worst_vel, 1e-9);
  EXPECT_LT(worst_att, 1e-10);
}

// A filter's gravity comes from the strapdown's latitude terms: after each update they are those
// of the latitude the update started from, as direct sines and square roots give them.
TEST(Insmech, TheStrapdownsLatitudeTermsAreThoseOfTheEpochItStartedFrom) {
  const double dt = 0.01;
  NavState truth = wild_trajectory(0.0, nullptr);
  InverseMechanization synth(truth);
  Strapdown ins(truth);
  double worst = 0.0;
  for (int k = 1; k <= 30000; ++k) {
    const double start_lat = ins.state().pos.lat;
    const NavState next = wild_trajectory(k * dt, &truth);
    ins.update(synth.next(next));
    truth = next;
    const LatitudeTerms direct = latitude_terms(start_lat), held = ins.latitude_terms();
    worst = std::max({worst, std::abs(held.sin - direct.sin), std::abs(held.cos - direct.cos),
                      std::abs(held.inv_w - direct.inv_w)});
  }
  EXPECT_LT(worst, 1e-14);
}
