#include "ldvrig/rig/bench/bench_lock.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <set>

#include <fmt/format.h>

namespace ldvrig::rig {

namespace {

std::string safe_for_a_file_name(std::string s) {
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-')) c = '_';
  return s;
}

std::string read_holder(int fd) {
  char buf[512];
  const ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return "an unknown process";
  std::string s(buf, static_cast<std::size_t>(n));
  while (!s.empty() && (s.back() == '\n' || s.back() == '\0')) s.pop_back();
  return s;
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

BenchLock::BenchLock(const std::vector<LinkConfig>& devices, const std::filesystem::path& lock_dir, const std::string& holder) {
  const std::filesystem::path dir = lock_dir.empty() ? default_lock_dir() : lock_dir;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw BenchBusy(fmt::format("cannot make the lock folder {}: {}", dir.string(), ec.message()));
  std::set<std::string> names;  // two devices on one serial line share its lock
  for (const LinkConfig& d : devices) names.insert(lock_file_name(d));
  try {
    for (const std::string& name : names) {
      const std::filesystem::path file = dir / name;
      const int fd = open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
      if (fd < 0) throw BenchBusy(fmt::format("cannot open the bench lock {}: {}", file.string(), std::strerror(errno)));
      // Whatever the umask: the next operator, another user, must be able to take it after us.
      [[maybe_unused]] const int shared = fchmod(fd, 0666);
      if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
        const int err = errno;
        const std::string who = read_holder(fd);
        close(fd);
        if (err == EWOULDBLOCK)
          throw BenchBusy(fmt::format("the bench is controlled by another session ({}; lock {}); refused, nothing was sent", who,
                                      file.string()));
        throw BenchBusy(fmt::format("cannot lock {}: {}", file.string(), std::strerror(err)));
      }
      // The holder before may have removed the file between our open and our lock: then the lock is
      // on a file no one else will find, and the name is taken again.
      struct stat held{}, named{};
      if (fstat(fd, &held) != 0 || stat(file.c_str(), &named) != 0 || held.st_ino != named.st_ino || held.st_dev != named.st_dev) {
        close(fd);
        throw BenchBusy(fmt::format("the bench lock {} changed hands while it was taken; try again", file.string()));
      }
      fds_.push_back(fd);
      files_.push_back(file);
      const std::string line = fmt::format("pid {}: {}\n", getpid(), holder);
      if (ftruncate(fd, 0) != 0 || pwrite(fd, line.data(), line.size(), 0) != static_cast<ssize_t>(line.size()))
        throw BenchBusy(fmt::format("cannot write the bench lock {}: {}", file.string(), std::strerror(errno)));
    }
  } catch (...) {
    release();  // all or none
    throw;
  }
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
