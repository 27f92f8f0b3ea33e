#include "ldvrig/nav/inertial/imu_gaps.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ldvrig::nav {

ImuGapBridge::ImuGapBridge(double nominal_interval_s, double max_bridged_s) {
  if (!(nominal_interval_s > 0.0) || !std::isfinite(nominal_interval_s))
    throw std::invalid_argument("the IMU's nominal interval must be a positive number of seconds");
  summary_.nominal_interval_s = nominal_interval_s;
  summary_.max_bridged_s = max_bridged_s;
}

std::optional<ImuGap> ImuGapBridge::feed(const ImuSample& s, std::vector<ImuSample>& out) {
  out.clear();
  const double nominal = summary_.nominal_interval_s;
  if (!prev_ || s.t - prev_->t <= ImuGapBridge::kGapFactor * nominal) {
    out.push_back(s);
    prev_ = s;
    return std::nullopt;
  }
  const ImuSample p = *prev_;
  const double interval = s.t - p.t;
  const int steps = std::max(2, static_cast<int>(std::lround(interval / nominal)));
  const double h = interval / steps;
  ImuGap gap;
  gap.start_t = p.t;
  gap.length_s = interval - h;
  gap.long_gap = gap.length_s > summary_.max_bridged_s + 1e-9;
  // About one interval's worth of specific force, or the whole gap's: the midpoint between them.
  const double p_norm = p.dv.norm();
  gap.accumulated = p_norm > 0.0 && s.dv.norm() > 0.5 * (1.0 + steps) * p_norm;
  for (int k = 1; k <= steps; ++k) {
    ImuSample b;
    b.t = k == steps ? s.t : p.t + k * h;
    if (gap.accumulated) {
      b.dtheta = s.dtheta / steps;
      b.dv = s.dv / steps;
    } else if (k == steps) {
      b = s;
    } else {
      // Rates interpolated from the row before (its own interval) to the row after (its own).
      const double w = static_cast<double>(k) / steps;
      b.dtheta = ((1.0 - w) * p.dtheta + w * s.dtheta) * (h / nominal);
      b.dv = ((1.0 - w) * p.dv + w * s.dv) * (h / nominal);
    }
    out.push_back(b);
  }
  ++summary_.gaps;
  if (gap.long_gap) ++summary_.long_gaps;
  if (gap.accumulated) ++summary_.accumulated;
  summary_.longest_s = std::max(summary_.longest_s, gap.length_s);
  summary_.total_s += gap.length_s;
  prev_ = s;
  return gap;
}

double median_interval_s(const std::vector<ImuSample>& samples) {
  std::vector<double> d;
  d.reserve(samples.size());
  for (std::size_t i = 1; i < samples.size(); ++i) d.push_back(samples[i].t - samples[i - 1].t);
  if (d.empty()) throw std::invalid_argument("the IMU's nominal interval needs two samples");
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

}  // namespace ldvrig::nav
