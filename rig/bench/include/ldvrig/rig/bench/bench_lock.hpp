#pragma once
// One controlling session per bench. A session that may move the bench holds an advisory lock
// (flock) on a file per device address (a TCP host, port and unit; a serial line as a whole) in
// the station's lock folder; the kernel releases it whatever ends the process, SIGKILL included.
// The file holds the holder's pid, user, command line and since when (JSON, one line), so that a
// second mover is refused, or told whom it waits for, by name. A controller that may wait
// (--wait-for-bench) queues for the bench (bench_queue.hpp): waiters get it in the order they
// asked, and one that comes without waiting is refused while others wait, so that it does not
// jump the queue.
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ldvrig/rig/bench/modbus_link.hpp"

namespace ldvrig::rig {

// Another session controls the bench (or others wait for it before us); nothing was sent.
class BenchBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The lock folder when the station file names none: /run/lock (every user's), else the temporary
// folder. The files are named ldvrig-*.lock.
std::filesystem::path default_lock_dir();

// The file that stands for a device's address: "ldvrig-tcp_127.0.0.1_1502_unit1.lock", "ldvrig-rtu_dev_ttyUSB0.lock".
std::string lock_file_name(const LinkConfig& link);
// Every device's, once each (devices on one serial line share its file), sorted.
std::vector<std::string> lock_file_names(const std::vector<LinkConfig>& devices);

// How long a controller waits for the bench, and what it is told while it waits.
struct BenchWait {
  double seconds = 0.0;  // 0: take the bench now or be refused
  // Called when the wait begins and whenever whom it waits for changes ("held by pid ...; 2 ahead").
  std::function<void(const std::string& waiting_for)> waiting;
  // Called when the bench was taken after a wait (not when it was free at once), with how long it took.
  std::function<void(double waited_s)> taken;
  // kBypass: take the locks if free, without the queue (a stop, which must never wait behind
  // waiters; a reader of a serial line, which does not queue).
  enum class Queue { kJoin, kBypass } queue = Queue::kJoin;
};

// How often a waiter looks whether its turn has come.
inline constexpr double kBenchQueuePollS = 0.05;

class BenchLock {
 public:
  // Takes every device's lock at once or none; an empty lock_dir means default_lock_dir(). Throws
  // BenchBusy naming the holder (or those queued first) when the bench is not free within
  // wait.seconds, and Aborted (interrupt.hpp) when Ctrl-C, SIGTERM or SIGHUP ends the wait; either
  // way it leaves the queue.
  BenchLock(const std::vector<LinkConfig>& devices, const std::filesystem::path& lock_dir, const std::string& holder,
            const BenchWait& wait = {});
  ~BenchLock();
  BenchLock(const BenchLock&) = delete;
  BenchLock& operator=(const BenchLock&) = delete;

 private:
  // Takes them all (true), or none and says who holds one (false, `who`).
  bool try_take(const std::vector<std::string>& names, const std::string& line, std::string& who);
  void release();

  std::filesystem::path dir_;
  std::vector<int> fds_;
  std::vector<std::filesystem::path> files_;
};

// This process's command line, for the lock file ("ldvrig belt run --station ...").
std::string this_command_line();

}  // namespace ldvrig::rig
