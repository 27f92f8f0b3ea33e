#include "ldvrig/rig/bench/bench_queue.hpp"

#include <fcntl.h>
#include <pwd.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ldvrig/base/utc_now.hpp"
#include "ldvrig/rig/bench/bench_lock.hpp"

namespace ldvrig::rig {

namespace {

constexpr const char* kQueueFolder = "ldvrig-queue";
constexpr const char* kQueueLock = "ldvrig-queue.lock";
constexpr auto kQueueLockBound = std::chrono::seconds(2);  // the queue's lock is held for a folder's scan, never longer

std::string user_name() {
  if (const passwd* pw = getpwuid(geteuid()); pw != nullptr && pw->pw_name != nullptr) return pw->pw_name;
  return "uid " + std::to_string(geteuid());
}

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The ticket's number from its name ("0000000042-4242.ticket"); 0 for a file that is no ticket.
unsigned long long ticket_number(const std::filesystem::path& file) {
  const std::string name = file.filename().string();
  if (!name.ends_with(".ticket") || name.size() < 12) return 0;
  unsigned long long n = 0;
  for (std::size_t i = 0; i < 10; ++i) {
    if (name[i] < '0' || name[i] > '9') return 0;
    n = n * 10 + static_cast<unsigned long long>(name[i] - '0');
  }
  return n;
}

// The tickets of the folder, by number.
std::vector<std::pair<unsigned long long, std::filesystem::path>> tickets_in(const std::filesystem::path& dir) {
  std::vector<std::pair<unsigned long long, std::filesystem::path>> out;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (const unsigned long long n = ticket_number(entry.path()); n != 0) out.emplace_back(n, entry.path());
  std::sort(out.begin(), out.end());
  return out;
}

bool shares_a_lock(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  return std::any_of(a.begin(), a.end(), [&](const std::string& x) { return std::find(b.begin(), b.end(), x) != b.end(); });
}

// Whether a ticket's owner still holds it: a lock on it that this process can take means it does
// not (its owner never unlocks while it lives). Only under the queue's lock.
bool ticket_is_live(const std::filesystem::path& file) {
  const int fd = open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool taken = flock(fd, LOCK_SH | LOCK_NB) == 0;
  close(fd);
  return !taken;
}

// The queue's lock, held for one look at the queue (bounded: a holder is never slower than a
// folder's scan, so one held past the bound is a stopped process).
class QueueLock {
 public:
  explicit QueueLock(const std::filesystem::path& lock_dir) {
    const std::filesystem::path file = lock_dir / kQueueLock;
    fd_ = open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd_ < 0) throw BenchBusy(fmt::format("cannot open the bench queue's lock {}: {}", file.string(), std::strerror(errno)));
    [[maybe_unused]] const int shared = fchmod(fd_, 0666);  // the next user must take it too
    const auto deadline = std::chrono::steady_clock::now() + kQueueLockBound;
    while (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      if (errno != EWOULDBLOCK || std::chrono::steady_clock::now() > deadline) {
        close(fd_);
        throw BenchBusy(fmt::format("the bench queue's lock {} is held by a process that does not let it go (past {} s)", file.string(),
                                    std::chrono::duration<double>(kQueueLockBound).count()));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  ~QueueLock() { close(fd_); }
  QueueLock(const QueueLock&) = delete;
  QueueLock& operator=(const QueueLock&) = delete;

 private:
  int fd_ = -1;
};

// The flock locks held now, by (device, inode), from /proc/locks: "1: FLOCK  ADVISORY  WRITE 4781 fe:00:10952875 0 EOF".
std::set<std::pair<std::string, unsigned long>> held_flocks() {
  std::set<std::pair<std::string, unsigned long>> held;
  std::ifstream in("/proc/locks");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string number, kind, advisory, mode, pid, where;
    if (!(fields >> number >> kind >> advisory >> mode >> pid >> where) || kind != "FLOCK") continue;
    const std::size_t colon = where.rfind(':');
    if (colon == std::string::npos) continue;
    try {
      held.emplace(where.substr(0, colon), std::stoul(where.substr(colon + 1)));
    } catch (const std::exception&) {
    }
  }
  return held;
}

bool is_held(const std::filesystem::path& file, const std::set<std::pair<std::string, unsigned long>>& held) {
  struct stat st{};
  if (stat(file.c_str(), &st) != 0) return false;
  return held.contains({fmt::format("{:02x}:{:02x}", major(st.st_dev), minor(st.st_dev)), static_cast<unsigned long>(st.st_ino)});
}

}  // namespace

std::string BenchClaimant::describe() const {
  return fmt::format("pid {} ({}) since {}: {}", pid, user.empty() ? "?" : user, since.empty() ? "?" : since, command.empty() ? "?" : command);
}

std::string claimant_json(const BenchClaimant& c) {
  nlohmann::json j{{"pid", c.pid}, {"user", c.user}, {"command", c.command}, {"since", c.since}};
  if (!c.locks.empty()) j["locks"] = c.locks;
  return j.dump() + "\n";
}

BenchClaimant this_claimant(const std::string& command) {
  BenchClaimant c;
  c.pid = getpid();
  c.user = user_name();
  c.command = command;
  c.since = base::utc_now_text();
  return c;
}

BenchClaimant claimant_from(const std::string& text) {
  BenchClaimant c;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    c.pid = j.value("pid", 0);
    c.user = j.value("user", "");
    c.command = j.value("command", "");
    c.since = j.value("since", "");
    c.locks = j.value("locks", std::vector<std::string>{});
    return c;
  } catch (const std::exception&) {  // an older holder's "pid N: command", or a half-written line
  }
  std::string line = text.substr(0, text.find('\n'));
  if (line.starts_with("pid ")) {
    const std::size_t colon = line.find(": ");
    try {
      c.pid = static_cast<pid_t>(std::stol(line.substr(4, colon - 4)));
    } catch (const std::exception&) {
    }
    c.command = colon == std::string::npos ? "" : line.substr(colon + 2);
  } else {
    c.command = line.empty() ? "an unknown process" : line;
  }
  return c;
}

BenchTicket::BenchTicket(const std::filesystem::path& lock_dir, const std::vector<std::string>& locks, const BenchClaimant& me)
    : dir_(lock_dir / kQueueFolder), locks_(locks) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw BenchBusy(fmt::format("cannot make the bench queue's folder {}: {}", dir_.string(), ec.message()));
  [[maybe_unused]] const int shared = chmod(dir_.c_str(), 0777);  // every operator queues here, and removes a dead one's ticket
  const QueueLock lock(lock_dir);
  unsigned long long last = 0;
  for (const auto& [n, file] : tickets_in(dir_)) last = std::max(last, n);
  number_ = last + 1;
  file_ = dir_ / fmt::format("{:010}-{}.ticket", number_, me.pid);
  fd_ = open(file_.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd_ < 0) throw BenchBusy(fmt::format("cannot make a ticket in the bench queue {}: {}", dir_.string(), std::strerror(errno)));
  [[maybe_unused]] const int readable = fchmod(fd_, 0666);
  BenchClaimant mine = me;
  mine.locks = locks;
  const std::string line = claimant_json(mine);
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0 || write(fd_, line.data(), line.size()) != static_cast<ssize_t>(line.size())) {
    const std::string why = std::strerror(errno);
    std::filesystem::remove(file_, ec);  // the queue's lock is ours already
    close(fd_);
    fd_ = -1;
    throw BenchBusy(fmt::format("cannot write the ticket {}: {}", file_.string(), why));
  }
}

BenchTicket::~BenchTicket() {
  try {
    leave();
  } catch (const std::exception&) {  // the queue's lock past its bound: the ticket is removed without it
    std::error_code ec;
    std::filesystem::remove(file_, ec);
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
  }
}

std::vector<BenchClaimant> BenchTicket::ahead() {
  const QueueLock lock(dir_.parent_path());
  std::vector<BenchClaimant> out;
  for (const auto& [n, file] : tickets_in(dir_)) {
    if (n >= number_) break;
    if (!ticket_is_live(file)) {  // its owner died: its place goes
      std::error_code ec;
      std::filesystem::remove(file, ec);
      continue;
    }
    BenchClaimant c = claimant_from(slurp(file));
    if (shares_a_lock(c.locks, locks_)) out.push_back(std::move(c));
  }
  return out;
}

void BenchTicket::leave() {
  if (fd_ < 0) return;
  const QueueLock lock(dir_.parent_path());
  std::error_code ec;
  std::filesystem::remove(file_, ec);  // removed while still locked: no one takes it for a dead one's
  close(fd_);
  fd_ = -1;
}

BenchOccupancy bench_occupancy(const std::vector<std::string>& locks, const std::filesystem::path& lock_dir) {
  BenchOccupancy o;
  const auto held = held_flocks();
  for (const std::string& name : locks) {
    const std::filesystem::path file = lock_dir / name;
    if (!std::filesystem::exists(file)) continue;
    BenchClaimant c = claimant_from(slurp(file));
    c.locks = {name};
    c.alive = is_held(file, held);
    o.holders.push_back(std::move(c));
  }
  for (const auto& [n, file] : tickets_in(lock_dir / kQueueFolder)) {
    BenchClaimant c = claimant_from(slurp(file));
    if (!shares_a_lock(c.locks, locks)) continue;
    c.alive = is_held(file, held);
    o.queue.push_back(std::move(c));
  }
  return o;
}

}  // namespace ldvrig::rig
