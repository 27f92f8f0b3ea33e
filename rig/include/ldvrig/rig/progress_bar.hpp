#pragma once
// A progress bar on stderr for long work. On a terminal it redraws one line in place; in a log
// (CI, a pipe) it prints a line at every tenth, so logs stay short.
#include <chrono>
#include <string>

namespace ldvrig::rig {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label, bool enabled = true);
  ~ProgressBar();
  void update(double fraction);
  void finish();

 private:
  std::string label_;
  bool enabled_;
  bool tty_;
  bool finished_ = false;
  int last_tenth_ = -1;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace ldvrig::rig
