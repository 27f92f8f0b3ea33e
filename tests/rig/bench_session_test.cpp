// The emergency path: whatever ends a session by an exception stops the belt and the stage.
#include "ldvrig/rig/bench/bench_session.hpp"

#include <gtest/gtest.h>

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
