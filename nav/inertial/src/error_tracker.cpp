#include "ldvrig/nav/inertial/error_tracker.hpp"

#include <algorithm>
#include <cmath>

namespace ldvrig::nav {

namespace {
Geodetic lerp(const Geodetic& a, const Geodetic& b, double w) {
  return {a.lat + w * (b.lat - a.lat), wrap_longitude(a.lon + w * longitude_difference(b.lon, a.lon)), a.h + w * (b.h - a.h)};
}
}  // namespace

std::vector<TimedPosition> positions_of(const std::vector<GnssFix>& fixes) {
  std::vector<TimedPosition> out;
  out.reserve(fixes.size());
  for (const GnssFix& f : fixes) out.push_back({f.t, f.pos});
  return out;
}

std::vector<TimedPosition> positions_of(const std::vector<TruthSample>& truth) {
  std::vector<TimedPosition> out;
  out.reserve(truth.size());
  for (const TruthSample& s : truth) out.push_back({s.t, s.pos});
  return out;
}

std::optional<Geodetic> interpolate(const std::vector<TimedPosition>& s, double t, double max_gap_s, std::size_t& cursor) {
  if (s.empty() || t < s.front().t || t > s.back().t) return std::nullopt;
  if (cursor >= s.size() || s[cursor].t > t) cursor = 0;
  while (cursor + 1 < s.size() && s[cursor + 1].t <= t) ++cursor;
  if (cursor + 1 == s.size()) return s[cursor].pos;
  const TimedPosition& a = s[cursor];
  const TimedPosition& b = s[cursor + 1];
  if (b.t - a.t > max_gap_s) return std::nullopt;
  return lerp(a.pos, b.pos, (t - a.t) / (b.t - a.t));
}

ErrorTracker::ErrorTracker(std::vector<TimedPosition> reference, double start_t) : reference_(std::move(reference)) {
  next_ = static_cast<std::size_t>(std::upper_bound(reference_.begin(), reference_.end(), start_t,
                                                    [](double t, const TimedPosition& p) { return t < p.t; }) -
                                   reference_.begin());
}

void ErrorTracker::advance(const NavState& a, const NavState& b) {
  while (next_ < reference_.size() && reference_[next_].t <= b.t) {
    const TimedPosition& ref = reference_[next_++];
    if (ref.t <= a.t) continue;
    const Geodetic nav = lerp(a.pos, b.pos, (ref.t - a.t) / (b.t - a.t));
    PositionError e{ref.t, enu_offset(ref.pos, nav)};
    max_horizontal_ = std::max(max_horizontal_, e.horizontal());
    max_up_ = std::max(max_up_, std::abs(e.enu.z()));
    ++count_;
    latest_ = e;
  }
}

std::optional<PositionError> ErrorTracker::latest(double t, double max_age_s) const {
  if (latest_ && t - latest_->t <= max_age_s) return latest_;
  return std::nullopt;
}

}  // namespace ldvrig::nav
