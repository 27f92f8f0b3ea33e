#include "ldvrig/nav/simulator/vehicle_motion.hpp"

#include <cmath>

namespace ldvrig::nav {

VehicleMotion::VehicleMotion(const Route& route, const RoadRoughness& roughness, double phi_mz, const Vec3& no_slip_point_b)
    : route_(route), roughness_(roughness), C_b_m_(rot_z(phi_mz).transpose()), no_slip_point_b_(no_slip_point_b) {}

VehiclePose VehicleMotion::at(double t) const {
  const RoutePoint r = route_.at(t);
  const RoadRoughness::Pitch rough = roughness_.pitch(t, r.speed, r.accel, r.jerk);
  const double body_pitch = r.grade + rough.angle, pitch_rate = r.grade_rate + rough.rate;
  VehiclePose p;
  const double cy = std::cos(r.yaw), sy = std::sin(r.yaw), cp = std::cos(body_pitch), sp = std::sin(body_pitch);
  p.C_m_n << cy, -sy * cp, sy * sp,  //
      sy, cy * cp, -cy * sp,         //
      0.0, sp, cp;                   // Rz(yaw) Rx(pitch)
  p.C_b_n = p.C_m_n * C_b_m_;
  // C_m_n = Rz(yaw) Rx(pitch): omega_nm_m = pitch_rate x_m + yaw_rate Rx(pitch)^T z.
  const Vec3 omega_nm_m(pitch_rate, r.yaw_rate * sp, r.yaw_rate * cp);
  p.omega_nb_b = C_b_m_.transpose() * omega_nm_m;
  const double cg = std::cos(r.grade);
  const Vec3 no_slip_v_n = r.speed * Vec3(-sy * cg, cy * cg, std::sin(r.grade)) +
                           Vec3(0.0, 0.0, roughness_.jolt_velocity(t, r.speed));
  // The IMU's velocity: the no-slip point's less the rotation's about it.
  p.v_n = no_slip_v_n - p.C_b_n * p.omega_nb_b.cross(no_slip_point_b_);
  return p;
}

std::vector<double> VehicleMotion::breakpoints() const {
  std::vector<double> t;
  for (const Segment& s : route_.segments()) t.push_back(s.start_t);
  t.push_back(route_.duration());
  return t;
}

}  // namespace ldvrig::nav
