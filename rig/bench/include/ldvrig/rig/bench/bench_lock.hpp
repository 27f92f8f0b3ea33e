#pragma once
// One controlling session per bench. A session that may move the bench holds an advisory lock
// (flock) on a file per device address (a TCP host, port and unit; a serial line as a whole) in
// the station's lock folder; the kernel releases it whatever ends the process, SIGKILL included.
// The file holds the holder's pid and command line, so that a second mover is refused naming them.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "ldvrig/rig/bench/modbus_link.hpp"

namespace ldvrig::rig {

// Another session controls the bench; nothing was sent.
class BenchBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The lock folder when the station file names none: /run/lock (every user's), else the temporary
// folder. The files are named ldvrig-*.lock.
std::filesystem::path default_lock_dir();

// The file that stands for a device's address: "ldvrig-tcp_127.0.0.1_1502_unit1.lock", "ldvrig-rtu_dev_ttyUSB0.lock".
std::string lock_file_name(const LinkConfig& link);

class BenchLock {
 public:
  // Takes every device's lock at once or none (throws BenchBusy naming the holder's pid and command);
  // an empty lock_dir means default_lock_dir().
  BenchLock(const std::vector<LinkConfig>& devices, const std::filesystem::path& lock_dir, const std::string& holder);
  ~BenchLock();
  BenchLock(const BenchLock&) = delete;
  BenchLock& operator=(const BenchLock&) = delete;

 private:
  void release();

  std::vector<int> fds_;
  std::vector<std::filesystem::path> files_;
};

// This process's command line, for the lock file ("ldvrig belt run --station ...").
std::string this_command_line();

}  // namespace ldvrig::rig
