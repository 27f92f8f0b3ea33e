#include "ldvrig/nav/inertial/ins_error_model.hpp"

#include <gtest/gtest.h>

#include "ldvrig/nav/simulator/inverse_mechanization.hpp"
#include "trajectories.hpp"

using namespace ldvrig::nav;
using namespace ldvrig::nav::ins_state;

namespace {
using Vec12 = Eigen::Matrix<double, 12, 1>;

// The 7 navigation error states of a computed against a true state.
Eigen::Matrix<double, 7, 1> nav_errors(const NavState& computed, const NavState& truth) {
  Eigen::Matrix<double, 7, 1> e;
  e.segment<3>(kAttitude) = -rotvec_from_quat(computed.q_b_n * truth.q_b_n.conjugate());
  e.segment<2>(kVelocity) = (computed.v_n - truth.v_n).head<2>();
  e.segment<2>(kPosition) = enu_offset(truth.pos, computed.pos).head<2>();
  return e;
}
}  // namespace

// F is proven against the mechanization itself: an INS started with small errors and fed
// biased increments drifts from the truth as the transition matrix built from F predicts.
TEST(InsErrorModel, TransitionMatrixPredictsTheMechanizationsErrors) {
  const double dt = 0.01;
  Vec12 x0 = Vec12::Zero();
  x0.segment<3>(kAttitude) = Vec3(1e-4, -2e-4, 3e-4);
  x0.segment<2>(kVelocity) = Eigen::Vector2d(0.05, -0.03);
  x0.segment<2>(kPosition) = Eigen::Vector2d(1.0, -2.0);
  x0.segment<3>(kGyroBias) = Vec3(1e-5, -2e-5, 1.5e-5);
  x0.segment<2>(kAccelBias) = Eigen::Vector2d(2e-3, -1e-3);

  NavState truth = ldvrig::test::wild_trajectory(0.0, nullptr);
  InverseMechanization synth(truth);
  NavState start = truth;
  start.q_b_n = quat_from_rotvec(-x0.segment<3>(kAttitude)) * truth.q_b_n;
  start.v_n.head<2>() += x0.segment<2>(kVelocity);
  start.pos = displace(truth.pos, Vec3(x0(kPosition), x0(kPosition + 1), 0.0));
  Strapdown ins(start);
  Mat12 Phi = Mat12::Identity();
  for (int k = 1; k <= 2000; ++k) {  // 20 s
    const NavState next = ldvrig::test::wild_trajectory(k * dt, &truth);
    ImuSample s = synth.next(next);
    const Vec3 f_n = truth.q_b_n * s.dv / dt;
    s.dtheta += x0.segment<3>(kGyroBias) * dt;
    s.dv.head<2>() += x0.segment<2>(kAccelBias) * dt;
    ins.update(s);
    NavState st = ins.state();  // the vertical channel is slaved, as in the filter
    st.pos.h = next.pos.h;
    st.v_n.z() = next.v_n.z();
    ins.set_state(st);
    const Mat12 Fdt = ins_error_dynamics(truth, f_n) * dt;
    Phi = (Mat12::Identity() + Fdt + 0.5 * Fdt * Fdt) * Phi;
    truth = next;
  }
  const Vec12 predicted = Phi * x0;
  const Eigen::Matrix<double, 7, 1> actual = nav_errors(ins.state(), truth);
  EXPECT_LT((predicted.segment<3>(kAttitude) - actual.segment<3>(kAttitude)).norm(),
            0.01 * actual.segment<3>(kAttitude).norm());
  EXPECT_LT((predicted.segment<2>(kVelocity) - actual.segment<2>(kVelocity)).norm(),
            0.01 * actual.segment<2>(kVelocity).norm());
  EXPECT_LT((predicted.segment<2>(kPosition) - actual.segment<2>(kPosition)).norm(),
            0.01 * actual.segment<2>(kPosition).norm());
  // The errors did move: the test would catch a wrong F.
  EXPECT_GT((actual.segment<2>(kPosition) - x0.segment<2>(kPosition)).norm(), 1.0);
}
