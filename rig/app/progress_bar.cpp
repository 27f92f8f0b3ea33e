#include "progress_bar.hpp"

#include "ldvrig/rig/bench/interrupt.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace ldvrig::rig {

ProgressBar::ProgressBar(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled), tty_(isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

ProgressBar::~ProgressBar() {
  if (enabled_ && tty_ && !finished_) std::fputc('\n', stderr);
}

void ProgressBar::update(double fraction, const std::string& detail) {
  if (!enabled_ || finished_) return;
  detail_ = detail;
  fraction = std::clamp(fraction, 0.0, 1.0);
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = fraction > 0.01 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  if (tty_) {
    if (fraction < 1.0 && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    std::fprintf(stderr, "\r%s [%s%s] %3.0f%%  %.1f s elapsed, %.0f s left  %s ", label_.c_str(),
                 std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(kWidth - filled), ' ').c_str(), 100.0 * fraction, elapsed, eta,
                 detail.c_str());
  } else {
    const int tenth = static_cast<int>(fraction * 10.0);
    if (tenth == last_tenth_) return;
    last_tenth_ = tenth;
    std::fprintf(stderr, "%s: %3d%%  %.1f s elapsed  %s\n", label_.c_str(), tenth * 10, elapsed, detail.c_str());
  }
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (!enabled_ || finished_) return;
  update(1.0, detail_);
  if (tty_) std::fputc('\n', stderr);
  finished_ = true;
}

std::function<void(double)> ProgressBar::reporter() {
  return [this](double fraction) {
    throw_if_interrupted();
    update(fraction);
  };
}

}  // namespace ldvrig::rig
