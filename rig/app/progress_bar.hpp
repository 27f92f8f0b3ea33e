#pragma once
// A progress bar on stderr for long work. On a terminal it redraws one line in place; in a log
// (CI, a pipe) it prints a line at every tenth, so logs stay short. A detail string rides along.
#include <chrono>
#include <functional>
#include <string>

namespace ldvrig::rig {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label, bool enabled = true);
  ~ProgressBar();
  // detail follows the bar ("9,998 Hz  frames 32,001  CRC errors 0  gaps 0").
  void update(double fraction, const std::string& detail = "");
  void finish();
  // The progress callback of long work: updates the bar and, where SIGINT or SIGTERM asked to stop,
  // throws Aborted out of the work (which then writes nothing).
  std::function<void(double)> reporter();

 private:
  std::string label_, detail_;
  bool enabled_;
  bool tty_;
  bool finished_ = false;
  int last_tenth_ = -1;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace ldvrig::rig
