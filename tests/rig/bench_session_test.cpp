// The emergency path: whatever ends a session by an exception stops the belt and the stage.
#include "ldvrig/rig/bench_session.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "ldvrig/fixtures/sim_belt.hpp"
#include "ldvrig/fixtures/sim_stage.hpp"

using namespace ldvrig::rig;
using namespace std::chrono_literals;
namespace fx = ldvrig::fixtures;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
const std::filesystem::path kMaps = LDVRIG_FIXTURE_MAPS_DIR;

StationConfig station_for(fx::SimStage& stage, fx::SimBelt& belt) {
  StationConfig c;
  c.id = "test";
  c.stage.link.device_name = "sim-stage";
  c.stage.link.port = stage.server().port();
  c.stage.map = kMaps / "sim-stage.toml";
  c.belt.link.device_name = "sim-belt";
  c.belt.link.port = belt.server().port();
  c.belt.map = kMaps / "sim-belt.toml";
  c.tilt = c.rotation = {-20 * kDeg, 20 * kDeg, 30 * kDeg, 100 * kDeg, "test"};
  c.belt_limits = {3.0, "test"};
  return c;
}
}  // namespace

TEST(BenchSession, AnExceptionStopsTheBeltAndTheStage) {
  fx::SimStage stage(kMaps / "sim-stage.toml", fx::ModbusServer::tcp());
  fx::SimBelt belt(kMaps / "sim-belt.toml", fx::ModbusServer::tcp());
  const StationConfig c = station_for(stage, belt);
  try {
    BenchSession s(c);
    s.stage().enable(StageAxis::kTilt);
    s.stage().home(StageAxis::kTilt);
    s.stage().wait_settled(StageAxis::kTilt, 0.0, 0.001 * kDeg, 50ms, 5s);
    s.belt().run(1.0);
    s.belt().wait_at_speed(1.0, 0.01, 50ms, 5s);
    s.stage().move_to(StageAxis::kTilt, 15 * kDeg, 5 * kDeg, 10 * kDeg);  // three seconds of travel
    throw std::runtime_error("a fault mid-run");
  } catch (const std::runtime_error&) {
  }
  // A fresh session sees the belt stopped and the tilt axis braking to rest short of its target.
  BenchSession after(c);
  after.belt().wait_at_speed(0.0, 0.01, 50ms, 5s);
  EXPECT_FALSE(after.belt().status().running);
  // At rest: its velocity stays at zero.
  wait_until_steady([&] { return after.stage().status(StageAxis::kTilt).velocity_rad_s; }, 0.0, 1e-4, 200ms, 5s, "tilt velocity",
                    [](double v) { return std::to_string(v); });
  EXPECT_LT(after.stage().encoder(StageAxis::kTilt), 5 * kDeg);
}

TEST(BenchSession, ANormalEndSendsNoStop) {
  fx::SimStage stage(kMaps / "sim-stage.toml", fx::ModbusServer::tcp());
  fx::SimBelt belt(kMaps / "sim-belt.toml", fx::ModbusServer::tcp());
  const StationConfig c = station_for(stage, belt);
  {
    BenchSession s(c);
    s.belt().run(0.5);
  }
  BenchSession after(c);
  after.belt().wait_at_speed(0.5, 0.01, 50ms, 5s);  // still running: nobody stopped it
  EXPECT_TRUE(after.belt().status().running);
}
