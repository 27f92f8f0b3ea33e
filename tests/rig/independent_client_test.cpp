// The simulated devices seen by an independent Modbus client, Debian's mbpoll: each quantity sits
// where its map documents it, in the map's word order and addressing, so that a device built
// from docs/register-maps.md alone would be driven the same way. mbpoll numbers references from
// 1 unless told -0, and sends 32-bit values low word first unless told -B.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "../nav/test_util.hpp"
#include "command_output.hpp"
#include "ldvrig/rig/bench/belt.hpp"
#include "sim_bench_fixture.hpp"

using namespace ldvrig::rig;
using namespace std::chrono_literals;
using ldvrig::fixtures::ModbusServer;
using ldvrig::test::kDeg;
using ldvrig::test::kMaps;
using ldvrig::test::output_of;
using ::testing::HasSubstr;

namespace {

std::string mbpoll(int port, const std::string& args) {
  return output_of("mbpoll -m tcp -a 1 -1 -p " + std::to_string(port) + " " + args);
}

// The value mbpoll printed for reference `ref` ("[102]: \t100000").
long value_at(const std::string& out, int ref) {
  const std::string tag = "[" + std::to_string(ref) + "]:";
  const auto at = out.find(tag);
  if (at == std::string::npos) {
    ADD_FAILURE() << "mbpoll printed no " << tag << ":\n" << out;
    return 0;
  }
  return std::stol(out.substr(at + tag.size()));
}

LinkConfig link_to(const ModbusServer& s) {
  LinkConfig c;
  c.port = s.port();
  c.response_timeout_s = 1.0;
  return c;
}

void home_and_move_tilt(Stage& stage, double deg) {
  stage.enable(StageAxis::kTilt);
  stage.home(StageAxis::kTilt);
  stage.wait_settled(StageAxis::kTilt, 0.0, 0.001 * kDeg, 50ms, 5s);
  stage.move_to(StageAxis::kTilt, deg * kDeg, 20 * kDeg, 50 * kDeg);
  stage.wait_settled(StageAxis::kTilt, deg * kDeg, 0.001 * kDeg, 100ms, 5s);
}

// sim-stage.toml with every address written as a 4xxxx reference (1-based).
std::filesystem::path reference_addressed_stage_map(const std::filesystem::path& dir) {
  std::ifstream in(kMaps / "sim-stage.toml");
  std::ofstream out(dir / "sim-stage-reference.toml");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("addressing = ", 0) == 0) line = "addressing = \"reference\"";
    if (line.rfind("address = ", 0) == 0) line = "address = " + std::to_string(40001 + std::stoi(line.substr(10)));
    out << line << "\n";
  }
  return dir / "sim-stage-reference.toml";
}

}  // namespace

TEST(IndependentClient, ReadsTheStageEncoderHighWordFirstAtItsPduAddress) {
  ldvrig::fixtures::SimStage sim(kMaps / "sim-stage.toml", ModbusServer::tcp());
  const RegisterMap map = RegisterMap::load(kMaps / "sim-stage.toml");
  ModbusLink link(link_to(sim.server()));
  Stage stage(link, map, {}, {});
  home_and_move_tilt(stage, -12.5);
  // tilt_position: PDU 102, i32, ABCD, 0.0001 deg per count.
  const long counts = value_at(mbpoll(sim.server().port(), "-0 -t 4:int -B -r 102 127.0.0.1"), 102);
  EXPECT_NEAR(static_cast<double>(counts), -125000.0, 5.0);
  // Read as two 16-bit registers, the high word comes first: -125000 = 0xFFFE 0x17B8.
  const std::string words = mbpoll(sim.server().port(), "-0 -t 4 -r 102 -c 2 127.0.0.1");
  EXPECT_EQ(value_at(words, 102), 0xFFFE);
}

TEST(IndependentClient, RunsTheBeltLowWordFirstAndTheDriverSeesIt) {
  ldvrig::fixtures::SimBelt sim(kMaps / "sim-belt.toml", ModbusServer::tcp());
  const int port = sim.server().port();
  // speed_command: PDU 0, i32, CDAB, 1e-5 m/s per count; control: PDU 4, run is bit 0.
  mbpoll(port, "-0 -t 4:int -r 0 127.0.0.1 -- -120000");
  mbpoll(port, "-0 -t 4 -r 4 127.0.0.1 1");
  mbpoll(port, "-0 -t 4 -r 4 127.0.0.1 0");
  const RegisterMap map = RegisterMap::load(kMaps / "sim-belt.toml");
  ModbusLink link(link_to(sim.server()));
  Belt belt(link, map, {});
  belt.wait_at_speed(-1.2, 0.01, 100ms, 5s);
  EXPECT_NEAR(sim.surface_speed(), -1.2, 0.01);
  // speed_encoder: PDU 2, same order.
  EXPECT_NEAR(static_cast<double>(value_at(mbpoll(port, "-0 -t 4:int -r 2 127.0.0.1"), 2)), -120000.0, 1000.0);  // within the settling band of 0.01 m/s
  // status: PDU 5, running is bit 0.
  EXPECT_EQ(value_at(mbpoll(port, "-0 -t 4 -r 5 127.0.0.1"), 5) & 1, 1);
}

TEST(IndependentClient, AOneBasedMapPutsEachQuantityAtItsReference) {
  ldvrig::test::TempDir dir;
  const auto map_file = reference_addressed_stage_map(dir.path());
  ldvrig::fixtures::SimStage sim(map_file, ModbusServer::tcp());
  const RegisterMap map = RegisterMap::load(map_file);
  EXPECT_EQ(map.quantity("tilt_position").address, 102);  // reference 40103
  ModbusLink link(link_to(sim.server()));
  Stage stage(link, map, {}, {});
  home_and_move_tilt(stage, 7.0);
  // mbpoll's default, 1-based references: 103 is holding register 40103. Within the band the move
  // settled into (0.001 deg, 10 counts): the stage's settling wobble may still be in it.
  EXPECT_NEAR(static_cast<double>(value_at(mbpoll(sim.server().port(), "-t 4:int -B -r 103 127.0.0.1"), 103)), 70000.0, 10.0);
}

TEST(IndependentClient, TheFaultRegisterArmsAnAlarmForTheNextMove) {
  ldvrig::fixtures::SimStage sim(kMaps / "sim-stage.toml", ModbusServer::tcp());
  const RegisterMap map = RegisterMap::load(kMaps / "sim-stage.toml");
  ModbusLink link(link_to(sim.server()));
  Stage stage(link, map, {}, {});
  home_and_move_tilt(stage, 1.0);
  // sim_fault_after (PDU 901) in ms, then sim_fault (PDU 900) = 2: tilt alarm.
  mbpoll(sim.server().port(), "-0 -t 4 -r 901 127.0.0.1 200");
  mbpoll(sim.server().port(), "-0 -t 4 -r 900 127.0.0.1 2");
  stage.move_to(StageAxis::kTilt, 15 * kDeg, 5 * kDeg, 10 * kDeg);
  EXPECT_THAT([&] { stage.wait_settled(StageAxis::kTilt, 15 * kDeg, 0.001 * kDeg, 50ms, 10s); },
              ::testing::ThrowsMessage<DeviceFault>(HasSubstr("code 2, drive alarm")));
  EXPECT_EQ(value_at(mbpoll(sim.server().port(), "-0 -t 4 -r 108 127.0.0.1"), 108), 2);  // tilt_fault_code
}

// An Oriental Motor AZ drive, as its manual lays out direct data operation (docs/register-maps.md):
// after ldvrig's move an independent client finds the operation type, position, speed, rates and
// current in 005Ah..0065h (32-bit, upper word first), the trigger cleared, the input command bits
// cleared, and the feedback position in 00CCh; and a move started by that client alone, from the
// manual's registers, is one the driver sees.
TEST(IndependentClient, AnOrientalAzDriveTakesDirectDataOperationAsItsManualLaysItOut) {
  const auto map_file = kMaps / "oriental-az-axis.toml";
  ldvrig::fixtures::SimStage tilt(map_file, ModbusServer::tcp(), {}, 1, {16, 48, 133});
  ldvrig::fixtures::SimStage rotation(map_file, ModbusServer::tcp(), {}, 2, {16, 48, 133});
  const RegisterMap map = RegisterMap::load(map_file);
  ModbusLink tilt_link(link_to(tilt.server())), rotation_link(link_to(rotation.server()));
  Stage stage(AxisDrive{tilt_link, map, ""}, AxisDrive{rotation_link, map, ""}, {}, {});
  home_and_move_tilt(stage, 12.5);  // at 20 deg/s and 50 deg/s^2
  const int port = tilt.server().port();
  const auto i32 = [&](int address) { return value_at(mbpoll(port, "-0 -t 4:int -B -r " + std::to_string(address) + " 127.0.0.1"), address); };
  EXPECT_EQ(i32(0x5A), 1);        // absolute positioning
  EXPECT_EQ(i32(0x5C), 12500);    // steps of 0.001 deg
  EXPECT_EQ(i32(0x5E), 20000);    // Hz
  EXPECT_EQ(i32(0x60), 50000);    // 0.001 kHz/s
  EXPECT_EQ(i32(0x62), 50000);
  EXPECT_EQ(i32(0x64), 1000);     // 100.0 %
  EXPECT_EQ(i32(0x66), 0);        // the trigger, cleared
  EXPECT_EQ(i32(0xCC), 12500);    // feedback position
  EXPECT_EQ(value_at(mbpoll(port, "-0 -t 4 -r 125 127.0.0.1"), 125), 0);  // 007Dh: no command bit left on
  const long status = value_at(mbpoll(port, "-0 -t 4 -r 127 127.0.0.1"), 127);  // 007Fh
  EXPECT_EQ(status & (1 << 4), 1 << 4);    // HOME-END
  EXPECT_EQ(status & (1 << 14), 1 << 14);  // IN-POS
  EXPECT_EQ(status & (1 << 7), 0);         // no ALM-A
  // The manual's own sequence from the other client: data, then trigger 1.
  mbpoll(port, "-0 -t 4:int -B -r 92 127.0.0.1 -- -3000");  // 005Ch: -3 deg
  mbpoll(port, "-0 -t 4:int -B -r 102 127.0.0.1 1");       // 0066h: go
  stage.wait_settled(StageAxis::kTilt, -3 * kDeg, 0.001 * kDeg, 100ms, 10s);
  EXPECT_NEAR(tilt.true_position("tilt"), -3 * kDeg, 0.001 * kDeg);
  EXPECT_EQ(i32(0x66), 0);  // the drive took the trigger and cleared it: the next 1 is a new start
  mbpoll(port, "-0 -t 4:int -B -r 92 127.0.0.1 2000");
  mbpoll(port, "-0 -t 4:int -B -r 102 127.0.0.1 1");
  stage.wait_settled(StageAxis::kTilt, 2 * kDeg, 0.001 * kDeg, 100ms, 10s);
  EXPECT_NEAR(rotation.true_position("rotation"), 0.0, 1e-9);  // the other drive did not move
}
