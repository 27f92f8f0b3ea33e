// The emergency path: whatever ends a session by an exception stops the belt and the stage; one
// session controls a bench, and a read-only one writes nothing.
#include "ldvrig/rig/bench/bench_session.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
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
  EXPECT_FALSE(bench.stage.watchdog_tripped());  // the stop came from the host, not the watchdog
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
  ModbusLink probe(c.stage.link);
  const RegisterMap map = RegisterMap::load(c.stage.map);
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
  EXPECT_EQ(holder, "pid " + std::to_string(child) + ": the child");
  EXPECT_THROW(BenchLock({link}, dir, "the parent"), BenchBusy);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  EXPECT_NO_THROW(BenchLock({link}, dir, "the parent"));
  std::filesystem::remove_all(dir);
}
