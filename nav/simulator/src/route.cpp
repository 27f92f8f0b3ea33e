#include "ldvrig/nav/simulator/route.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ldvrig::nav {

Route::Route(std::vector<Segment> segments) : segments_(std::move(segments)) {
  if (segments_.empty()) throw std::invalid_argument("a route needs at least one segment");
}

double Route::duration() const { return segments_.back().start_t + segments_.back().duration; }

double Route::distance() const {
  double d = 0.0;
  for (const Segment& s : segments_) d += 0.5 * (s.speed0 + s.speed1) * s.duration;  // raised cosine is symmetric
  return d;
}

RoutePoint Route::at(double t) const {
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                             [](double x, const Segment& s) { return x < s.start_t; });
  const Segment& s = it == segments_.begin() ? segments_.front() : *std::prev(it);
  const double tau = std::clamp((t - s.start_t) / s.duration, 0.0, 1.0);
  const double shape = 0.5 * (1.0 - std::cos(std::numbers::pi * tau));
  const bool inside = tau >= 0.0 && tau < 1.0;  // at a segment's start: its own rates (the limit from after)
  const double w = std::numbers::pi / s.duration;
  const double shape_rate = inside ? 0.5 * w * std::sin(std::numbers::pi * tau) : 0.0;
  const double shape_accel = inside ? 0.5 * w * w * std::cos(std::numbers::pi * tau) : 0.0;
  RoutePoint p;
  p.speed = s.speed0 + (s.speed1 - s.speed0) * shape;
  p.accel = (s.speed1 - s.speed0) * shape_rate;
  p.jerk = (s.speed1 - s.speed0) * shape_accel;
  p.yaw = s.yaw0 + (s.yaw1 - s.yaw0) * shape;
  p.yaw_rate = (s.yaw1 - s.yaw0) * shape_rate;
  p.grade = s.grade0 + (s.grade1 - s.grade0) * shape;
  p.grade_rate = (s.grade1 - s.grade0) * shape_rate;
  return p;
}

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

RouteBuilder::RouteBuilder(double initial_yaw_rad) : yaw_(initial_yaw_rad) {}

RouteBuilder& RouteBuilder::add(double seconds, double d_yaw, double speed1, double grade1) {
  if (!(seconds > 0.0)) throw std::invalid_argument("a route segment needs a positive duration");
  segments_.push_back({t_, seconds, speed_, speed1, yaw_, yaw_ + d_yaw, grade_, grade1});
  t_ += seconds;
  speed_ = speed1;
  yaw_ += d_yaw;
  grade_ = grade1;
  return *this;
}

RouteBuilder& RouteBuilder::stand(double seconds) {
  if (speed_ != 0.0) throw std::invalid_argument("stand() needs the vehicle at rest");
  return add(seconds, 0.0, 0.0, grade_);
}
RouteBuilder& RouteBuilder::speed_to(double v, double seconds) { return add(seconds, 0.0, v, grade_); }
RouteBuilder& RouteBuilder::cruise(double seconds) { return add(seconds, 0.0, speed_, grade_); }
RouteBuilder& RouteBuilder::turn(double deg, double seconds) { return add(seconds, deg * kDeg, speed_, grade_); }
RouteBuilder& RouteBuilder::grade_to(double deg, double seconds) { return add(seconds, 0.0, speed_, deg * kDeg); }
RouteBuilder& RouteBuilder::turn_and_speed_to(double deg, double v, double seconds) {
  return add(seconds, deg * kDeg, v, grade_);
}

RouteBuilder& RouteBuilder::back_along(std::size_t first, std::size_t count) {
  if (first + count > segments_.size()) throw std::invalid_argument("back_along: more segments than the route has");
  const auto begin = segments_.begin() + static_cast<std::ptrdiff_t>(first);
  const std::vector<Segment> outbound(begin, begin + static_cast<std::ptrdiff_t>(count));
  for (auto it = outbound.rbegin(); it != outbound.rend(); ++it) {
    // Reversed in time: end values become the segment's start values; the road now climbs
    // where it fell, and a left turn on the way out is a right turn on the way back.
    add(it->duration, -(it->yaw1 - it->yaw0), it->speed0, -it->grade0);
  }
  return *this;
}

}  // namespace ldvrig::nav
