#include "ldvrig/firmware_iface/clock_sync.hpp"

#include <algorithm>

namespace ldvrig::firmware_iface {

namespace {
constexpr double kWindowS = 1.0;
constexpr std::size_t kWindows = 60;
constexpr double kMinimumFitSpanS = 10.0;
}  // namespace

double ClockSync::device_seconds(std::uint32_t device_us) const {
  // The signed distance from the latest stamp, modulo 2^32: right across a wrap, either way.
  const auto delta = static_cast<std::int32_t>(device_us - static_cast<std::uint32_t>(latest_us_));
  return (static_cast<double>(latest_us_) + delta) * 1e-6;
}

void ClockSync::observe(std::uint32_t device_us, double host_s) {
  if (!observed_) {
    observed_ = true;
    latest_us_ = device_us;
    device0_s_ = device_us * 1e-6;
    host0_s_ = host_s;
    window_start_s_ = 0.0;
    window_min_ = {0.0, 0.0};
    refit();
    return;
  }
  const auto delta = static_cast<std::int32_t>(device_us - static_cast<std::uint32_t>(latest_us_));
  if (delta > 0) latest_us_ += static_cast<std::uint64_t>(delta);
  const double d = device_seconds(device_us) - device0_s_;
  const Minimum m{d, (host_s - host0_s_) - d};
  if (d - window_start_s_ >= kWindowS) {
    minima_.push_back(window_min_);
    if (minima_.size() > kWindows) minima_.pop_front();
    window_start_s_ = d;
    window_min_ = m;
  } else if (m.lag_s < window_min_.lag_s) {
    window_min_ = m;
  }
  refit();
}

void ClockSync::refit() {
  // Least squares through the minima of the closed windows (an open window's minimum is not one yet).
  const double span = minima_.empty() ? 0.0 : minima_.back().device_s - minima_.front().device_s;
  if (span < kMinimumFitSpanS) {
    fitted_ = false;
    slope_ = 0.0;
    offset_ = window_min_.lag_s;
    for (const Minimum& m : minima_) offset_ = std::min(offset_, m.lag_s);
    return;
  }
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const Minimum& m : minima_) {
    n += 1;
    sx += m.device_s;
    sy += m.lag_s;
    sxx += m.device_s * m.device_s;
    sxy += m.device_s * m.lag_s;
  }
  fitted_ = true;
  slope_ = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  offset_ = (sy - slope_ * sx) / n;
}

double ClockSync::to_host(std::uint32_t device_us) const {
  const double d = device_seconds(device_us) - device0_s_;
  return host0_s_ + d + offset_ + slope_ * d;
}

}  // namespace ldvrig::firmware_iface
