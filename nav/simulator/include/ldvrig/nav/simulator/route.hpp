#pragma once
// A drive's route as a sequence of segments: standing, speed changes, cruising, turns and
// U-turns, grades up and down. Within a segment, speed, heading and grade move from their start
// to their end values along a raised cosine, so speed, yaw rate and grade rate are continuous.
#include <vector>

namespace ldvrig::nav {

struct RoutePoint {
  double speed = 0.0;     // m/s along the road
  double accel = 0.0;     // m/s^2 along the road
  double jerk = 0.0;      // m/s^3 along the road
  double yaw = 0.0;       // rad, counter-clockwise from North
  double yaw_rate = 0.0;  // rad/s
  double grade = 0.0;     // rad, road pitch (up positive)
  double grade_rate = 0.0;  // rad/s
};

struct Segment {
  double start_t = 0.0;
  double duration = 0.0;
  double speed0 = 0.0, speed1 = 0.0;
  double yaw0 = 0.0, yaw1 = 0.0;
  double grade0 = 0.0, grade1 = 0.0;
};

class Route {
 public:
  explicit Route(std::vector<Segment> segments);
  RoutePoint at(double t) const;  // holds the last point after the end
  double duration() const;
  double distance() const;  // m
  const std::vector<Segment>& segments() const { return segments_; }

 private:
  std::vector<Segment> segments_;
};

// Builds a route segment by segment, in degrees and seconds at the edges.
class RouteBuilder {
 public:
  explicit RouteBuilder(double initial_yaw_rad);
  RouteBuilder& stand(double seconds);
  RouteBuilder& speed_to(double speed_mps, double seconds);
  RouteBuilder& cruise(double seconds);
  // Positive is a left turn (counter-clockwise).
  RouteBuilder& turn(double angle_deg, double seconds);
  RouteBuilder& grade_to(double grade_deg, double seconds);
  RouteBuilder& turn_and_speed_to(double angle_deg, double speed_mps, double seconds);
  // Drives segments [first, first + count) backwards along the same road (turns and grades
  // mirrored); call it where the vehicle stands at grade zero after turning round.
  RouteBuilder& back_along(std::size_t first, std::size_t count);
  double time() const { return t_; }
  std::size_t size() const { return segments_.size(); }
  Route build() const { return Route(segments_); }

 private:
  RouteBuilder& add(double seconds, double d_yaw, double speed1, double grade1);
  std::vector<Segment> segments_;
  double t_ = 0.0, speed_ = 0.0, yaw_ = 0.0, grade_ = 0.0;
};

}  // namespace ldvrig::nav
