#pragma once
// The queue of sessions that wait for a bench (--wait-for-bench), fair across processes and
// users: a waiter takes a ticket, a file in the lock folder's ldvrig-queue/ numbered one past the
// highest there, made under a short lock of ldvrig-queue.lock; and holds a lock on its own ticket
// for as long as it waits. A ticket whose lock anyone can take belongs to a process that died,
// SIGKILL included, and is removed by the next that looks. Waiters take the bench in the order of
// their tickets: a waiter tries the bench's locks only when no live ticket before its own wants a
// lock it wants (so waiters of benches that share no device do not wait for each other).
#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ldvrig::rig {

// Who holds a bench's lock or waits for it, as its lock file or ticket says.
struct BenchClaimant {
  pid_t pid = 0;
  std::string user, command, since;  // since: UTC, when it took the lock or joined the queue
  std::vector<std::string> locks;    // the lock files it wants (a ticket) or holds (a holder: the one read)
  bool alive = true;                 // its lock is still held by a live process
  std::string describe() const;      // "pid 4242 (anna) since 2026-12-23T10:00:00Z: ldvrig fat --station ..."
};

// The line a holder writes into its lock files, and a ticket holds (with its locks).
std::string claimant_json(const BenchClaimant& c);
// This process, as a claimant: its pid, its user, `command`, now.
BenchClaimant this_claimant(const std::string& command);
// A lock file's or a ticket's content; a holder of an older ldvrig ("pid N: command") too.
BenchClaimant claimant_from(const std::string& text);

// A place in the queue, kept until leave() or the destructor.
class BenchTicket {
 public:
  // Throws BenchBusy when the queue's folder cannot be used, or its lock is held past 2 s.
  BenchTicket(const std::filesystem::path& lock_dir, const std::vector<std::string>& locks, const BenchClaimant& me);
  ~BenchTicket();
  BenchTicket(const BenchTicket&) = delete;
  BenchTicket& operator=(const BenchTicket&) = delete;

  // The live waiters before this one that want a lock it wants, first first (dead tickets removed).
  std::vector<BenchClaimant> ahead();
  void leave();

 private:
  std::filesystem::path dir_, file_;
  std::vector<std::string> locks_;
  unsigned long long number_ = 0;
  int fd_ = -1;
};

struct BenchOccupancy {
  std::vector<BenchClaimant> holders;  // one per lock file held (a bench of two links: the same claimant twice, or two)
  std::vector<BenchClaimant> queue;    // every ticket that wants one of the locks, first first (dead ones marked)
};

// Reads the lock files and the queue without taking any lock and without writing (a live lock is
// told from a stale file by /proc/locks), so that looking never delays a session that takes the bench.
BenchOccupancy bench_occupancy(const std::vector<std::string>& locks, const std::filesystem::path& lock_dir);

}  // namespace ldvrig::rig
