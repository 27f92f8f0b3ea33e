#pragma once
// The true motion of the vehicle at any time: the route with its roughness gives the attitude
// of the LDV frame m (the vehicle travels along Y_m, with no side slip and no roll) and the
// velocity in n; the IMU frame b sits on the vehicle turned by -phi_mz about z, so that
// C_m_b = Rz(phi_mz) (see ldv_model.hpp). The route is driven by the no-slip point (the rear
// axle's middle), given from the IMU in b: an IMU ahead of it slips sideways in turns by the yaw
// rate times the distance.
#include "ldvrig/nav/earth/rotation.hpp"
#include "ldvrig/nav/simulator/road_roughness.hpp"
#include "ldvrig/nav/simulator/route.hpp"

namespace ldvrig::nav {

struct VehiclePose {
  Mat3 C_m_n;
  Mat3 C_b_n;
  Vec3 omega_nb_b;  // rad/s, the rate of b relative to n, in b (exact, from the route's rates)
  Vec3 v_n;         // velocity of the IMU over ground, ENU
};

class VehicleMotion {
 public:
  VehicleMotion(const Route& route, const RoadRoughness& roughness, double phi_mz, const Vec3& no_slip_point_b);
  VehiclePose at(double t) const;
  // The times where the motion's rate or acceleration may jump: the route's segment ends.
  std::vector<double> breakpoints() const;
  // The velocity in n of a point fixed on the vehicle at lever_b from the IMU.
  static Vec3 velocity_of(const VehiclePose& p, const Vec3& lever_b) {
    return p.v_n + p.C_b_n * p.omega_nb_b.cross(lever_b);
  }

 private:
  const Route& route_;
  const RoadRoughness& roughness_;
  Mat3 C_b_m_;
  Vec3 no_slip_point_b_;
};

}  // namespace ldvrig::nav
