// The belt driver against the simulated belt, over Modbus TCP on loopback (low word first).
#include "ldvrig/rig/belt.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ldvrig/fixtures/sim_belt.hpp"

using namespace ldvrig::rig;
using namespace std::chrono_literals;
using ldvrig::fixtures::ModbusServer;
using ldvrig::fixtures::SimBelt;
using ::testing::HasSubstr;

namespace {
const std::filesystem::path kMap = std::filesystem::path(LDVRIG_FIXTURE_MAPS_DIR) / "sim-belt.toml";

struct BeltBench {
  SimBelt sim{kMap, ModbusServer::tcp()};
  RegisterMap map = RegisterMap::load(kMap);
  ModbusLink link{[this] {
    LinkConfig c;
    c.device_name = "sim-belt";
    c.port = sim.server().port();
    return c;
  }()};
  Belt belt{link, map, BeltLimits{3.0, "station.toml: limits.belt_max_speed_mps"}};
};
}  // namespace

TEST(Belt, RunsInBothDirectionsAndSettlesOnTheEncoder) {
  BeltBench b;
  for (double v : {1.5, -2.0}) {
    b.belt.run(v);
    b.belt.wait_at_speed(v, 0.01, 100ms, 5s);
    const BeltStatus s = b.belt.status();
    EXPECT_NEAR(s.speed_mps, v, 0.01);
    EXPECT_TRUE(s.running);
    EXPECT_NEAR(b.sim.surface_speed(), v, 0.01);
  }
  b.belt.stop();
  b.belt.wait_at_speed(0.0, 0.01, 100ms, 5s);
  EXPECT_FALSE(b.belt.status().running);
}

TEST(Belt, SoftLimitRefusesWithoutSendingAnything) {
  BeltBench b;
  const std::uint64_t before = b.sim.server().requests();
  try {
    b.belt.run(-3.5);
    FAIL() << "no LimitError";
  } catch (const LimitError& e) {
    EXPECT_THAT(e.what(), HasSubstr("belt speed -3.500 m/s is outside the soft limit of +-3.000 m/s (station.toml"));
  }
  EXPECT_EQ(b.sim.server().requests(), before);
}

TEST(Belt, ATripShowsAsAFaultAndTheBeltCoastsToRest) {
  BeltBench b;
  b.belt.run(1.0);
  b.belt.wait_at_speed(1.0, 0.01, 50ms, 5s);
  b.sim.trip(1);
  b.belt.wait_at_speed(0.0, 0.01, 50ms, 5s);
  const BeltStatus s = b.belt.status();
  EXPECT_TRUE(s.fault);
  EXPECT_EQ(s.fault_code, 1);
  EXPECT_FALSE(s.running);
}
