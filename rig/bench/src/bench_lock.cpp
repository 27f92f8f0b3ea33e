#include "ldvrig/rig/bench/bench_lock.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <set>
#include <thread>

#include <fmt/format.h>

#include "ldvrig/rig/bench/bench_queue.hpp"
#include "ldvrig/rig/bench/interrupt.hpp"

namespace ldvrig::rig {

namespace {

std::string safe_for_a_file_name(std::string s) {
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-')) c = '_';
  return s;
}

// Who holds the lock of fd, as its file says.
std::string read_holder(int fd) {
  char buf[4096];
  const ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return "an unknown process";
  return claimant_from(std::string(buf, static_cast<std::size_t>(n))).describe();
}

}  // namespace

std::filesystem::path default_lock_dir() {
  // The system's own lock folder, which every user may write (1777 on Debian), so that two
  // operators' sessions meet the same lock; the temporary folder where there is none.
  const std::filesystem::path run = "/run/lock";
  if (access(run.c_str(), W_OK) == 0) return run;
  return std::filesystem::temp_directory_path();
}

std::string lock_file_name(const LinkConfig& l) {
  if (l.transport == LinkConfig::Transport::kRtu) return "ldvrig-rtu" + safe_for_a_file_name(l.serial_port) + ".lock";
  return "ldvrig-" + safe_for_a_file_name(fmt::format("tcp_{}_{}_unit{}", l.host, l.port, l.unit_id)) + ".lock";
}

std::string this_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::replace(all.begin(), all.end(), '\0', ' ');
  while (!all.empty() && all.back() == ' ') all.pop_back();
  return all.empty() ? "ldvrig" : all;
}

std::vector<std::string> lock_file_names(const std::vector<LinkConfig>& devices) {
  std::set<std::string> names;  // two devices on one serial line share its lock
  for (const LinkConfig& d : devices) names.insert(lock_file_name(d));
  return {names.begin(), names.end()};
}

namespace {

std::string seconds_text(double s) { return s >= 120.0 ? fmt::format("{:.0f} min", s / 60.0) : fmt::format("{:.3g} s", s); }

// Whom a waiter waits for: the sessions queued before it (and the holder, if any, as its lock file
// says), else the holder.
std::string waiting_for(const std::vector<BenchClaimant>& ahead, const std::string& holder, const std::vector<std::string>& names,
                        const std::filesystem::path& dir) {
  if (ahead.empty()) return "controlled by another session (" + holder + ")";
  std::string held;
  for (const BenchClaimant& h : bench_occupancy(names, dir).holders)
    if (h.alive && held.find("pid " + std::to_string(h.pid) + " ") == std::string::npos) held += "; held by " + h.describe();
  return fmt::format("promised to {} session{} queued first (first: {}){}", ahead.size(), ahead.size() == 1 ? "" : "s", ahead.front().describe(),
                     held);
}

}  // namespace

BenchLock::BenchLock(const std::vector<LinkConfig>& devices, const std::filesystem::path& lock_dir, const std::string& holder,
                     const BenchWait& wait)
    : dir_(lock_dir.empty() ? default_lock_dir() : lock_dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw BenchBusy(fmt::format("cannot make the lock folder {}: {}", dir_.string(), ec.message()));
  const std::vector<std::string> names = lock_file_names(devices);
  std::string who;
  if (wait.queue == BenchWait::Queue::kBypass) {
    for (int attempt = 0; attempt < 3; ++attempt) {  // again only where the lock changed hands while it was taken
      if (try_take(names, claimant_json(this_claimant(holder)), who)) return;
      if (!who.empty()) break;
    }
    throw BenchBusy("the bench is controlled by another session (" + who + "); refused, nothing was sent");
  }
  BenchTicket ticket(dir_, names, this_claimant(holder));
  const auto began = std::chrono::steady_clock::now();
  const auto deadline = began + std::chrono::duration<double>(std::max(0.0, wait.seconds));
  std::string told;
  for (;;) {
    const std::vector<BenchClaimant> ahead = ticket.ahead();
    if (ahead.empty() && try_take(names, claimant_json(this_claimant(holder)), who)) {  // since: now, when it took the bench
      ticket.leave();
      if (!told.empty() && wait.taken) wait.taken(std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count());
      return;
    }
    if (ahead.empty() && who.empty()) continue;  // the lock changed hands while it was taken: look again
    const std::string state = waiting_for(ahead, who, names, dir_);
    if (wait.seconds <= 0.0)
      throw BenchBusy(fmt::format("the bench is {}; refused, nothing was sent (--wait-for-bench DURATION waits for it, in the queue)", state));
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline)
      throw BenchBusy(fmt::format("waited {} for the bench (--wait-for-bench), and it is still {}; nothing was sent", seconds_text(wait.seconds),
                                  state));
    if (wait.waiting && state != told) wait.waiting(state);
    told = state;
    throw_if_interrupted();  // Ctrl-C, SIGTERM: the ticket leaves the queue with this frame
    const std::chrono::duration<double> left = deadline - now;
    std::this_thread::sleep_for(std::chrono::duration<double>(std::min(left.count(), kBenchQueuePollS)));
  }
}

bool BenchLock::try_take(const std::vector<std::string>& names, const std::string& line, std::string& who) {
  who.clear();
  try {
    for (const std::string& name : names) {
      const std::filesystem::path file = dir_ / name;
      const int fd = open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
      if (fd < 0) throw BenchBusy(fmt::format("cannot open the bench lock {}: {}", file.string(), std::strerror(errno)));
      // Whatever the umask: the next operator, another user, must be able to take it after us.
      [[maybe_unused]] const int shared = fchmod(fd, 0666);
      if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
        const int err = errno;
        const std::string holder = read_holder(fd);
        close(fd);
        if (err != EWOULDBLOCK) throw BenchBusy(fmt::format("cannot lock {}: {}", file.string(), std::strerror(err)));
        who = holder + "; lock " + file.string();
        release();  // all or none
        return false;
      }
      // The holder before may have removed the file between our open and our lock: then the lock is
      // on a file no one else will find, and the name is taken again.
      struct stat held{}, named{};
      if (fstat(fd, &held) != 0 || stat(file.c_str(), &named) != 0 || held.st_ino != named.st_ino || held.st_dev != named.st_dev) {
        close(fd);
        release();
        return false;
      }
      fds_.push_back(fd);
      files_.push_back(file);
      if (ftruncate(fd, 0) != 0 || pwrite(fd, line.data(), line.size(), 0) != static_cast<ssize_t>(line.size()))
        throw BenchBusy(fmt::format("cannot write the bench lock {}: {}", file.string(), std::strerror(errno)));
    }
  } catch (...) {
    release();  // all or none
    throw;
  }
  return true;
}

BenchLock::~BenchLock() { release(); }

void BenchLock::release() {
  // Removed while still locked, so that a lock folder does not fill with the files of past benches
  // (a simulated bench takes new ports every run); a taker that opened it just before checks that
  // the name still leads to the file it locked.
  for (std::size_t i = 0; i < fds_.size(); ++i) {
    std::error_code ec;
    std::filesystem::remove(files_[i], ec);
    close(fds_[i]);
  }
  fds_.clear();
  files_.clear();
}

}  // namespace ldvrig::rig
