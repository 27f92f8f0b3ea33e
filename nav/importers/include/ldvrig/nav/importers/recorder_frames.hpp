#pragma once
// The frames recorders write in, turned into ldvrig's (docs/conventions.md: b is x right, y
// forward, z up; n is East-North-Up; C_b_n = Rz(yaw) Rx(pitch) Ry(roll), yaw counter-clockwise
// from North).
#include "ldvrig/nav/earth/rotation.hpp"

namespace ldvrig::nav {

// KF-GINS and the i2Nav datasets: the IMU frame forward-right-down, the navigation frame
// North-East-Down.
inline Vec3 b_from_forward_right_down(const Vec3& frd) { return {frd.y(), frd.x(), -frd.z()}; }
inline Vec3 enu_from_ned(const Vec3& ned) { return {ned.y(), ned.x(), -ned.z()}; }
// Roll, pitch and yaw of the forward-right-down frame in North-East-Down (C = Rz(yaw) Ry(pitch)
// Rx(roll), yaw clockwise from North), rad.
Euler euler_from_frd_ned(double roll, double pitch, double yaw);

// NovAtel SPAN: the IMU frame is ldvrig's b (x right, y forward, z up) and the attitude is
// ldvrig's convention with the azimuth clockwise from North, rad; the yaw in (-pi, pi].
Euler euler_from_span(double roll, double pitch, double azimuth);

}  // namespace ldvrig::nav
