#pragma once
// Pure inertial navigation (the paper's Fig. 5). The vertical channel of an INS diverges, so
// height and vertical velocity are taken from a reference: the truth where the drive has it,
// else the DGPS height (vertical velocity from its slope over one second).
#include "ldvrig/nav/inertial/navigation_run.hpp"

namespace ldvrig::nav {

class VerticalReference {
 public:
  explicit VerticalReference(const DriveReferences& refs);
  // Height and vertical velocity at t (held at the ends of the reference).
  std::pair<double, double> at(double t);

 private:
  std::vector<TimedPosition> heights_;
  std::vector<double> vu_;  // empty: from the slope of heights_
  std::size_t cursor_ = 0, cursor_a_ = 0, cursor_b_ = 0;
};

// Sets the INS's height and vertical velocity to the reference's at its current time; for a
// reference of the GNSS antenna's, antenna_b (m, from the IMU in b) is taken off its height.
void follow_vertical_reference(Strapdown& ins, VerticalReference& reference, const Vec3& antenna_b = Vec3::Zero());

NavigatorFactory pure_ins_navigator();

}  // namespace ldvrig::nav
