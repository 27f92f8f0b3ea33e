// The emergency path: whatever ends a session by an exception stops the belt and the stage; one
// session controls a bench, and a read-only one writes nothing.
#include "ldvrig/rig/bench/bench_queue.hpp"
#include "ldvrig/rig/bench/bench_session.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <iterator>
#include <thread>

#include "sim_bench_fixture.hpp"

using namespace ldvrig::rig;
using namespace std::chrono_literals;
using ldvrig::test::kDeg;

TEST(BenchSession, AnExceptionStopsTheBeltAndTheStage) {
  ldvrig::test::SimBench bench;
  const StationConfig c = bench.station();
  try {
    BenchSession s(c);
    ldvrig::test::home_tilt_and_run_belt(s);
    s.stage().move_to(StageAxis::kTilt, 15 * kDeg, 5 * kDeg, 10 * kDeg);  // three seconds of travel
    throw std::runtime_error("a fault mid-run");
  } catch (const std::runtime_error&) {
  }
  // The belt stopped and the tilt axis braked to rest short of its target.
  bench.expect_at_rest();
  EXPECT_LT(bench.stage.true_position("tilt"), 5 * kDeg);
  BenchSession after(c);
  EXPECT_FALSE(after.belt().status().running);
  EXPECT_EQ(bench.stage.watchdog_trips(), 0);  // the stop came from the host, not the watchdog
  EXPECT_EQ(bench.belt.watchdog_trips(), 0);
}

TEST(BenchSession, ANormalEndSendsNoStop) {
  ldvrig::test::SimBench bench;
  const StationConfig c = bench.station();
  {
    BenchSession s(c);
    s.belt().run(0.5);
  }
  BenchSession after(c);
  after.belt().wait_at_speed(0.5, 0.01, 50ms, 5s);  // still running: nobody stopped it
  EXPECT_TRUE(after.belt().status().running);
}

// A status command beside the session that controls: it takes no lock, writes nothing (its links
// refuse), and leaves the controller's watchdogs armed when it ends.
TEST(BenchSession, AReadOnlySessionWritesNothingAndLeavesTheControllersWatchdogsArmed) {
  ldvrig::test::SimBench bench;
  const StationConfig c = bench.station();
  BenchSession controller(c);
  {
    BenchSession reader(c, SessionMode::kReadOnly);
    EXPECT_FALSE(reader.stage().status(StageAxis::kTilt).fault);
    EXPECT_FALSE(reader.belt().status().running);
    EXPECT_THROW(reader.belt().run(1.0), ReadOnlyLink);
    EXPECT_THROW(reader.stage().enable(StageAxis::kTilt), ReadOnlyLink);
    EXPECT_TRUE(reader.safe_stop().empty());  // stops nothing: the bench is not its own
  }
  ModbusLink probe(c.stage[0].link);
  const RegisterMap map = RegisterMap::load(c.stage[0].map);
  MappedDevice stage(probe, map);
  EXPECT_GT(stage.read("watchdog_timeout"), 0.0);  // still armed by the controller
}

TEST(BenchSession, ASecondControllerIsRefusedNamingTheFirstAndTheLockGoesWithItsHolder) {
  ldvrig::test::SimBench bench;
  const StationConfig c = bench.station();
  {
    BenchSession first(c);
    EXPECT_THAT([&] { BenchSession second(c); },
                ::testing::ThrowsMessage<BenchBusy>(::testing::HasSubstr("controlled by another session (pid " + std::to_string(getpid()))));
    EXPECT_NO_THROW(BenchSession(c, SessionMode::kReadOnly));
  }
  EXPECT_NO_THROW(BenchSession again(c));  // released with the first
}

// The kernel drops the lock of a process that dies, SIGKILL included: no stale lock blocks a bench.
TEST(BenchLock, DiesWithItsHolder) {
  LinkConfig link;
  link.port = 40000 + getpid() % 20000;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("bench-lock-" + std::to_string(getpid()));
  const pid_t child = fork();
  if (child == 0) {
    const BenchLock held({link}, dir, "the child");
    pause();
    _exit(0);
  }
  const std::filesystem::path file = dir / lock_file_name(link);
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  std::string holder;
  while (holder.find("the child") == std::string::npos && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(10ms);
    std::ifstream in(file);
    std::getline(in, holder);
  }
  const BenchClaimant who = claimant_from(holder);  // the holder's line: pid, user, command, since
  EXPECT_EQ(who.pid, child);
  EXPECT_EQ(who.command, "the child");
  EXPECT_FALSE(who.user.empty());
  EXPECT_EQ(who.since.size(), std::string("2026-12-23T19:39:18Z").size());
  EXPECT_THROW(BenchLock({link}, dir, "the parent"), BenchBusy);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  EXPECT_NO_THROW(BenchLock({link}, dir, "the parent"));
  std::filesystem::remove_all(dir);
}

// Two operators are two users: the second meets the first one's lock (in the system's lock folder,
// which both may write), takes it after the first ends, and takes it too after the first was killed
// and left its file behind.
namespace {
// Whether the file comes to hold `text` within 10 s.
bool eventually_holds(const std::filesystem::path& file, const std::string& text) {
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  for (;;) {
    std::ifstream in(file);
    const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (all.find(text) != std::string::npos) return true;
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);  // polling a file, with a bound
  }
}
}  // namespace

TEST(BenchLock, AnotherUserMeetsTheSameLock) {
  if (getuid() != 0) GTEST_SKIP() << "acting as a second user needs root";
  LinkConfig link;
  link.port = 20000 + getpid() % 20000;
  const auto as_nobody = [&](const char* expect) {
    const pid_t child = fork();
    if (child == 0) {
      if (setgid(65534) != 0 || setuid(65534) != 0) _exit(3);
      try {
        const BenchLock mine({link}, "", "nobody's session");
        _exit(std::string(expect) == "takes" ? 0 : 1);
      } catch (const BenchBusy&) {
        _exit(std::string(expect) == "busy" ? 0 : 2);
      }
    }
    int status = 0;
    waitpid(child, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  {
    const BenchLock held({link}, "", "root's session");
    EXPECT_EQ(as_nobody("busy"), 0);
  }
  EXPECT_EQ(as_nobody("takes"), 0);
  const pid_t killed = fork();
  if (killed == 0) {
    const BenchLock held({link}, "", "a session that will be killed");
    pause();
    _exit(0);
  }
  const std::filesystem::path file = default_lock_dir() / lock_file_name(link);
  ASSERT_TRUE(eventually_holds(file, "a session that will be killed"));
  kill(killed, SIGKILL);
  waitpid(killed, nullptr, 0);
  EXPECT_EQ(as_nobody("takes"), 0);  // the file it left is open to every user
  std::filesystem::remove(file);
}

// A heartbeat that fails is logged; two in a row make the session's check end the work, naming the
// device, while its watchdog (4 s here, beats every 1 s) has still a second or two to go.
TEST(BenchSession, TwoFailedHeartbeatsInARowEndTheWorkBeforeTheWatchdogTrips) {
  ldvrig::test::SimBench bench;
  StationConfig c = bench.station();
  c.stage[0].watchdog_s = 4.0;
  BenchSession s(c);
  EXPECT_NO_THROW(s.check_heartbeats());
  ASSERT_NE(s.device("stage").map().heartbeat(), nullptr);
  const int heartbeat = s.device("stage").map().heartbeat()->address;
  bench.stage.server().reply_exception(heartbeat, heartbeat, 4);  // its writes refused, nothing else
  std::string lost;
  for (const auto deadline = std::chrono::steady_clock::now() + 20s; lost.empty() && std::chrono::steady_clock::now() < deadline;) {
    try {
      s.check_heartbeats();
      std::this_thread::sleep_for(20ms);
    } catch (const HeartbeatLost& e) {
      lost = e.what();
    }
  }
  EXPECT_THAT(lost, ::testing::HasSubstr("sim-stage"));
  EXPECT_THAT(lost, ::testing::HasSubstr("2 heartbeats in a row failed"));
  EXPECT_THAT(lost, ::testing::HasSubstr("the device's watchdog would stop it within 4 s"));
  EXPECT_EQ(bench.stage.watchdog_trips(), 0);
  bench.stage.server().reply_exception(heartbeat, heartbeat, 0);
}
