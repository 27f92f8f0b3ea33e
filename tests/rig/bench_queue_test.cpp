// The bench's queue across processes (BenchLock with --wait-for-bench's wait, bench_queue.hpp):
// waiters get the bench one at a time in the order they asked, a holder or a waiter that is
// SIGKILLed frees its place, a wait runs out naming the holder, and SIGTERM leaves the queue.
// Each process is bench_queue_helper; the order is established (each one seen in the queue before
// the next starts), never assumed from timing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "../nav/test_util.hpp"
#include "eventually.hpp"
#include "ldvrig/rig/bench/bench_lock.hpp"
#include "ldvrig/rig/bench/bench_queue.hpp"

using namespace ldvrig::rig;
using namespace std::chrono_literals;
using ::testing::HasSubstr;

namespace {

class BenchQueue : public ::testing::Test {
 protected:
  BenchQueue() { link_.port = 30000 + getpid() % 30000; }
  ~BenchQueue() override {
    for (pid_t p : started_) kill(p, SIGKILL);
    for (pid_t p : started_) waitpid(p, nullptr, 0);
  }

  // A helper that queues for the bench, holding it hold_ms once it has it.
  pid_t start(const std::string& name, int hold_ms, double wait_s) {
    const pid_t pid = fork();
    if (pid == 0) {
      const std::string err = (dir_.path() / (name + ".err")).string();
      if (freopen(err.c_str(), "w", stderr) == nullptr) _exit(6);
      execl(LDVRIG_BENCH_QUEUE_HELPER, "bench_queue_helper", dir_.path().c_str(), std::to_string(link_.port).c_str(), name.c_str(),
            log().c_str(), std::to_string(hold_ms).c_str(), std::to_string(wait_s).c_str(), static_cast<char*>(nullptr));
      _exit(7);
    }
    started_.push_back(pid);
    return pid;
  }
  // A helper that has the bench and holds it until killed.
  pid_t holding(const std::string& name) {
    const pid_t pid = start(name, -1, 60.0);
    EXPECT_TRUE(eventually([&] { return logged().find("got " + name) != std::string::npos; })) << name << " never had the bench";
    return pid;
  }
  int exit_code(pid_t pid) {
    int status = 0;
    waitpid(pid, &status, 0);
    std::erase(started_, pid);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::filesystem::path log() const { return dir_.path() / "log.txt"; }
  std::string logged() const {
    std::ifstream in(log());
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::string said(const std::string& name) const {
    std::ifstream in(dir_.path() / (name + ".err"));
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  BenchOccupancy occupancy() const { return bench_occupancy({lock_file_name(link_)}, dir_.path()); }
  std::size_t live_waiters() const {
    std::size_t n = 0;
    for (const auto& q : occupancy().queue) n += q.alive;
    return n;
  }
  // Waits up to 60 s (the machine may be loaded) until the condition holds.
  static bool eventually(const std::function<bool()>& condition) { return ldvrig::test::eventually(condition, 60s); }

  ldvrig::test::TempDir dir_;
  LinkConfig link_;
  std::vector<pid_t> started_;
};

}  // namespace

TEST_F(BenchQueue, FiveProcessesGetTheBenchOneByOneInTheOrderTheyAsked) {
  const pid_t first = start("p1", 300, 60.0);
  ASSERT_TRUE(eventually([&] { return logged().find("got p1") != std::string::npos; }));
  std::vector<pid_t> waiters;
  for (int i = 2; i <= 5; ++i) {
    waiters.push_back(start("p" + std::to_string(i), 300, 120.0));
    // In the queue before the next one asks, unless the bench already came to it.
    ASSERT_TRUE(eventually([&] {
      return live_waiters() == waiters.size() || logged().find("got p" + std::to_string(i)) != std::string::npos ||
             logged().find("done p1") != std::string::npos;
    }));
  }
  EXPECT_EQ(exit_code(first), 0);
  for (pid_t w : waiters) EXPECT_EQ(exit_code(w), 0);
  EXPECT_EQ(logged(), "got p1\ndone p1\ngot p2\ndone p2\ngot p3\ndone p3\ngot p4\ndone p4\ngot p5\ndone p5\n");
  EXPECT_EQ(live_waiters(), 0u);
  EXPECT_TRUE(occupancy().queue.empty());  // every ticket gone with its waiter
}

TEST_F(BenchQueue, ASigkilledHolderOrWaiterFreesItsPlace) {
  const pid_t holder = holding("holder");
  const pid_t doomed = start("doomed", 100, 120.0);
  ASSERT_TRUE(eventually([&] { return live_waiters() == 1; }));
  const pid_t next = start("next", 100, 120.0);
  ASSERT_TRUE(eventually([&] { return live_waiters() == 2; }));
  kill(doomed, SIGKILL);  // a waiter dies in the queue: its ticket stays, unlocked
  EXPECT_EQ(exit_code(doomed), -1);
  ASSERT_TRUE(eventually([&] { return live_waiters() == 1; }));
  EXPECT_EQ(occupancy().queue.size(), 2u);  // the dead ticket is still there, seen as dead
  kill(holder, SIGKILL);  // the holder dies with the bench: the kernel drops its lock
  EXPECT_EQ(exit_code(holder), -1);
  EXPECT_EQ(exit_code(next), 0);
  EXPECT_EQ(logged(), "got holder\ngot next\ndone next\n");
  EXPECT_TRUE(occupancy().queue.empty());  // the dead one's ticket removed by the next that looked
}

TEST_F(BenchQueue, AWaitThatRunsOutExits2NamingTheHolderAndLeavesTheQueue) {
  const pid_t holder = holding("holder");
  const pid_t late = start("late", 100, 0.3);
  EXPECT_EQ(exit_code(late), 2);
  EXPECT_THAT(said("late"), HasSubstr("waited 0.3 s for the bench (--wait-for-bench), and it is still controlled by another session (pid " +
                                      std::to_string(holder) + " ("));
  EXPECT_THAT(said("late"), HasSubstr("helper holder"));
  EXPECT_THAT(said("late"), HasSubstr("nothing was sent"));
  EXPECT_TRUE(occupancy().queue.empty());
  // Without a wait: refused at once, naming the holder, and never queued.
  const pid_t now = start("now", 100, 0.0);
  EXPECT_EQ(exit_code(now), 2);
  EXPECT_THAT(said("now"), HasSubstr("refused, nothing was sent (--wait-for-bench DURATION waits for it"));
  const BenchOccupancy o = occupancy();
  ASSERT_EQ(o.holders.size(), 1u);
  EXPECT_EQ(o.holders[0].pid, holder);
  EXPECT_TRUE(o.holders[0].alive);
  EXPECT_EQ(o.holders[0].command, "helper holder");
}

TEST_F(BenchQueue, OneWhoComesWithoutWaitingDoesNotJumpTheQueue) {
  const pid_t holder = holding("holder");
  const pid_t waiter = start("waiter", 100, 120.0);
  ASSERT_TRUE(eventually([&] { return live_waiters() == 1; }));
  const pid_t rude = start("rude", 100, 0.0);
  EXPECT_EQ(exit_code(rude), 2);
  EXPECT_THAT(said("rude"), HasSubstr("promised to 1 session queued first (first: pid " + std::to_string(waiter)));
  EXPECT_THAT(said("rude"), HasSubstr("held by pid " + std::to_string(holder)));
  kill(holder, SIGKILL);
  EXPECT_EQ(exit_code(holder), -1);
  EXPECT_EQ(exit_code(waiter), 0);
  EXPECT_EQ(logged(), "got holder\ngot waiter\ndone waiter\n");
}

TEST_F(BenchQueue, SigtermLeavesTheQueue) {
  const pid_t holder = holding("holder");
  const pid_t waiter = start("waiter", 100, 120.0);
  ASSERT_TRUE(eventually([&] { return live_waiters() == 1; }));
  kill(waiter, SIGTERM);
  EXPECT_EQ(exit_code(waiter), 3);
  EXPECT_THAT(said("waiter"), HasSubstr("aborted"));
  EXPECT_TRUE(occupancy().queue.empty());  // its ticket went with it, not left for another to clean
  kill(holder, SIGKILL);
}
