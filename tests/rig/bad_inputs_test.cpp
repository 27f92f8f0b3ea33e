// Bad inputs, table by table: one table per kind of file that ldvrig reads (station, register map,
// limits, plan, sim-bench configuration, calib.json, drive.json, a drive's CSV files). Each case
// spoils a good file in one way, runs the ldvrig command that reads it, and checks the exit code
// and that the message names the file and the key (or line) at fault. Issue 12 lists most of
// them: each was accepted once, or refused naming the wrong thing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "../nav/test_util.hpp"
#include "cli_helpers.hpp"

using ldvrig::test::Result;
using ldvrig::test::run_ldvrig;
using ldvrig::test::slurp;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

const fs::path kFixtures = fs::path(LDVRIG_FIXTURE_MAPS_DIR).parent_path();
const fs::path kJsonSeeds = fs::path(LDVRIG_TEST_SOURCE_DIR) / "fuzz" / "json_corpus";

// One way to spoil a good file: each edit replaces the first `from` with `to` (an empty `from`
// appends `to`); the error must say `says` right after "FILE: " (or after "FILE" where it starts
// with ':', as the TOML parser's "FILE:LINE: ..." does).
struct Case {
  std::string what;
  std::vector<std::pair<std::string, std::string>> edits;
  std::string says;
  bool every = false;  // each edit replaces every occurrence, not the first
};

std::string edited(std::string text, const Case& c) {
  for (const auto& [from, to] : c.edits) {
    if (from.empty()) {
      text += to;
      continue;
    }
    std::size_t at = text.find(from);
    if (at == std::string::npos) ADD_FAILURE() << c.what << ": the good file has no '" << from << "'";
    for (; at != std::string::npos; at = c.every ? text.find(from, at + to.size()) : std::string::npos) text.replace(at, from.size(), to);
  }
  return text;
}

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
}

// Runs every case: writes the spoilt file, runs the command, checks the outcome. Returns how many
// cases ran, for the count per file kind.
std::size_t run_table(const std::string& good, const fs::path& file, const std::vector<Case>& cases,
                      const std::function<std::string()>& command, const fs::path& scratch) {
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string spoilt = edited(good, c);
    if (spoilt == good) {  // the good file would run (a sim-bench would serve until stopped)
      ADD_FAILURE() << c.what << ": the case leaves the good file as it is";
      continue;
    }
    write(file, spoilt);
    const Result r = run_ldvrig(command(), scratch);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    // "FILE: key: ..." from ldvrig, "FILE:LINE: ..." from the TOML parser.
    EXPECT_THAT(r.err, HasSubstr(file.string() + (c.says.starts_with(":") ? c.says : ": " + c.says)));
  }
  std::printf("[ bad inputs ] %zu cases for %s\n", cases.size(), file.filename().c_str());
  return cases.size();
}

// Files in a folder laid out as the repository's: stations/ beside maps/, so that a station's
// "../maps/sim-stage.toml" resolves.
class BadInputs : public ::testing::Test {
 protected:
  BadInputs() {
    fs::create_directories(dir_.path() / "maps");
    for (const auto& e : fs::directory_iterator(kFixtures / "maps")) fs::copy_file(e.path(), dir_.path() / "maps" / e.path().filename());
  }
  fs::path at(const std::string& relative) const { return dir_.path() / relative; }
  const fs::path& scratch() const { return dir_.path(); }
  ldvrig::test::TempDir dir_;
};

const std::string kU32 = "4294967296";  // 2^32: each value below would wrap to a valid one in 32 bits

TEST_F(BadInputs, StationFiles) {
  const std::string good = slurp(kFixtures / "stations" / "example-station.toml");
  const fs::path file = at("stations/station.toml");
  const std::vector<Case> cases{
      {"a port beyond 65535", {{"port = 1502", "port = 99999"}}, "stage.port: must be 1..65535"},
      {"a port that wraps to 1502", {{"port = 1502", "port = 4294968798"}}, "stage.port: must be 1..65535"},
      {"a port that is not an integer", {{"port = 1502", "port = 1502.0"}}, "stage.port: must be an integer"},
      {"a port as text", {{"port = 1502", "port = \"1502\""}}, "stage.port: must be an integer"},
      {"a unit id that wraps to 1", {{"unit_id = 1", "unit_id = 4294967297"}}, "stage.unit_id: must be 1..247"},
      {"unit id 0 (broadcast)", {{"unit_id = 1", "unit_id = 0"}}, "stage.unit_id: must be 1..247"},
      {"retries that wrap to 2", {{"retries = 2", "retries = 4294967298"}}, "stage.retries: must be 0..10"},
      {"a baud rate that wraps", {{"baud = 115200", "baud = " + kU32 + "00"}}, "belt.baud: must be 50..4000000"},
      {"an infinite belt limit", {{"belt_max_speed_mps = 3.0", "belt_max_speed_mps = inf"}},
       "limits.belt_max_speed_mps: must be a finite number, not inf"},
      {"a NaN belt limit", {{"belt_max_speed_mps = 3.0", "belt_max_speed_mps = nan"}},
       "limits.belt_max_speed_mps: must be a finite number, not nan"},
      {"a negative belt limit", {{"belt_max_speed_mps = 3.0", "belt_max_speed_mps = -1"}}, "limits.belt_max_speed_mps: must be positive"},
      {"an infinite tilt range", {{"tilt_deg = [-20.0, 20.0]", "tilt_deg = [-inf, inf]"}},
       "limits.tilt_deg: must be [min, max] of finite numbers"},
      {"a tilt range backwards", {{"tilt_deg = [-20.0, 20.0]", "tilt_deg = [20.0, -20.0]"}}, "limits.tilt_deg: min must be below max"},
      {"a tilt range of one number", {{"tilt_deg = [-20.0, 20.0]", "tilt_deg = [20.0]"}}, "limits.tilt_deg: must be [min, max]"},
      {"an infinite axis speed", {{"axis_max_speed_deg_s = 30.0", "axis_max_speed_deg_s = +inf"}},
       "limits.axis_max_speed_deg_s: must be a finite number"},
      {"a NaN response timeout", {{"response_timeout_s = 0.2", "response_timeout_s = nan"}},
       "stage.response_timeout_s: must be a finite number"},
      {"an infinite watchdog", {{"watchdog_s = 2.0", "watchdog_s = inf"}}, "stage.watchdog_s: must be a finite number"},
      {"a watchdog the line can hold back", {{"watchdog_s = 2.0", "watchdog_s = 1.5"}},
       "stage.watchdog_s: 1.5 s does not outlast the longest its heartbeat can be held back, 1.000 s by the stage"},
      {"a NaN poll period", {{"poll_period_s = 0.02", "poll_period_s = nan"}}, "waits.poll_period_s: must be a finite number"},
      {"a poll period of 0", {{"poll_period_s = 0.02", "poll_period_s = 0"}}, "waits.poll_period_s: must be 0.001 .. 1"},
      {"a misspelt key", {{"byte_timeout_s = 0.05", "byte_timeuot_s = 0.05"}},
       "stage.byte_timeuot_s: unknown key; did you mean byte_timeout_s?"},
      {"a misspelt limit", {{"belt_max_speed_mps = 3.0", "belt_max_speed_mps = 3.0\nbelt_max_sped_mps = 9"}},
       "limits.belt_max_sped_mps: unknown key; did you mean belt_max_speed_mps?"},
      {"a misspelt required key", {{"host = \"127.0.0.1\"", "hots = \"127.0.0.1\""}},
       "stage.host: missing; the file has stage.hots: is that it, misspelt?"},
      {"an unknown section", {{"", "\n[stagee]\nport = 3\n"}}, "stagee: unknown key; did you mean stage?"},
      {"an unknown key with no near one", {{"[station]\n", "[station]\nfrobnicate = 1\n"}}, "station.frobnicate: unknown key (known here:"},
      {"an unknown transport", {{"transport = \"tcp\"", "transport = \"udp\""}}, "stage.transport: must be \"tcp\" or \"rtu\""},
      {"an unknown parity", {{"parity = \"N\"", "parity = \"X\""}}, "belt.parity: must be"},
      {"a map that is not there", {{"sim-belt.toml", "nope.toml"}}, "belt.map: no such file"},
      {"a map name too long for the file system", {{"sim-belt.toml", std::string(300, 'x') + ".toml"}}, "belt.map: no such file: "},
      {"a map that is a folder", {{"../maps/sim-belt.toml", "../maps"}}, "belt.map: not a file: "},
      {"an id that is a number", {{"id = \"example-bench-01\"", "id = 3"}}, "station.id: must be a string"},
      {"no [limits]", {{"[limits]", "[limitz]"}}, "limits.axis_max_speed_deg_s: missing; the file has limitz: is that it, misspelt?"},
      {"stage and belt at one unit of one line",
       {{"transport = \"tcp\"                # \"tcp\" (host, port) or \"rtu\" (serial_port, baud, parity)\nhost = \"127.0.0.1\"\nport = 1502\nunit_id = 1",
         "transport = \"rtu\"\nserial_port = \"/dev/ttyUSB0\"\nunit_id = 2"}},
       "belt.unit_id: stage and belt are both unit 2 on one line"},
      {"a syntax error", {{"[station]", "[station"}}, ":5:"},
      {"a table given twice", {{"", "\n[waits]\npoll_period_s = 0.05\n"}}, ":"},
  };
  run_table(good, file, cases, [&] { return "stage status --station " + file.string(); }, scratch());
}

TEST_F(BadInputs, RegisterMaps) {
  const std::string good = slurp(kFixtures / "maps" / "sim-stage.toml");
  const fs::path map = at("maps/map.toml");
  write(at("stations/station.toml"), slurp(kFixtures / "stations" / "example-station.toml"));
  {
    std::string s = slurp(at("stations/station.toml"));
    s.replace(s.find("../maps/sim-stage.toml"), std::string("../maps/sim-stage.toml").size(), "../maps/map.toml");
    write(at("stations/station.toml"), s);
  }
  const std::string tilt_target = "[quantities.tilt_target]        # commanded position\naddress = 100\ntype = \"i32\"\n";
  const std::vector<Case> cases{
      {"an infinite scale", {{"scale = 1.7453292519943295e-06   # rad per count: 0.0001 deg", "scale = inf"}},
       "quantities.tilt_target.scale: must be a finite number, not inf"},
      {"a NaN offset", {{tilt_target, tilt_target + "offset = nan\n"}}, "quantities.tilt_target.offset: must be a finite number"},
      {"a zero scale", {{"scale = 1.7453292519943295e-06   # rad per count: 0.0001 deg", "scale = 0"}},
       "quantities.tilt_target.scale: must not be zero"},
      {"a misspelt scale", {{"scale = 1.7453292519943295e-06   # rad per count: 0.0001 deg", "scael = 1.7e-06"}},
       "quantities.tilt_target.scael: unknown key; did you mean scale?"},
      {"two quantities on one register", {{"address = 102\ntype = \"i32\"", "address = 101\ntype = \"i32\""}},
       "quantities.tilt_target.address: holding register 100..101 overlaps quantities.tilt_position (holding register 101..102)"},
      {"a u16 on a 32-bit value", {{"[quantities.tilt_speed]         # profile speed\naddress = 104", "[quantities.tilt_speed]\naddress = 103"}},
       "quantities.tilt_speed.address: holding register 103 overlaps quantities.tilt_position (holding register 102..103)"},
      {"an i32 at the last register", {{"address = 100\ntype = \"i32\"", "address = 65535\ntype = \"i32\""}},
       "quantities.tilt_target.address: a 32-bit value needs two registers: it cannot start at the last one"},
      {"an address beyond 65535", {{"address = 100\n", "address = 70000\n"}}, "quantities.tilt_target.address: must be 0..65535"},
      {"an address that wraps to 100", {{"address = 100\n", "address = 4294967396\n"}}, "quantities.tilt_target.address: must be 0..65535"},
      {"an unknown type", {{"address = 100\ntype = \"i32\"", "address = 100\ntype = \"u64\""}},
       "quantities.tilt_target.type: unknown type 'u64'"},
      {"an unknown access", {{"access = \"rw\"", "access = \"w\""}}, "quantities.tilt_target.access: must be \"r\" or \"rw\""},
      {"a fault code key that is not a number", {{"1 = \"following error", "one = \"following error"}},
       "fault_codes.tilt_fault_code.one: the key must be a code 0..65535, written in decimal"},
      {"a fault code beyond 65535", {{"1 = \"following error", "65536 = \"following error"}},
       "fault_codes.tilt_fault_code.65536: the key must be a code 0..65535"},
      {"a fault code text that is a number", {{"1 = \"following error: the axis braked to rest\"", "1 = 7"}},
       "fault_codes.tilt_fault_code.1: must be a string"},
      {"fault codes of no quantity", {{"\n[fault_codes.tilt_fault_code]", "\n[fault_codes.tilt_fault]"}},
       "fault_codes.tilt_fault: names no quantity of this map"},
      {"a write function of 3", {{"word_order = \"high_first\"", "word_order = \"high_first\"\nwrite_function = 3"}},
       "device.write_function: must be 16 (write multiple registers) or 6"},
      {"a write function of 6.0", {{"word_order = \"high_first\"", "word_order = \"high_first\"\nwrite_function = 6.0"}},
       "device.write_function: must be an integer"},
      {"no device name", {{"name = \"sim-stage\"\n", ""}}, "device.name: missing"},
      {"an unknown addressing", {{"addressing = \"pdu\"", "addressing = \"modicon\""}}, "device.addressing: must be"},
      {"a mask on an i32", {{tilt_target, tilt_target + "mask = 255\n"}}, "quantities.tilt_target.mask: a mask is for a u16 quantity"},
      {"an unknown key in [device]", {{"[device]\n", "[device]\nvendor = \"x\"\n"}}, "device.vendor: unknown key"},
      {"an unknown section", {{"", "\n[registers.x]\naddress = 1\n"}}, "registers: unknown key"},
  };
  run_table(good, map, cases, [&] { return "stage status --station " + at("stations/station.toml").string(); }, scratch());
}

// A station of a drive per axis (fixtures/stations/per-axis-station.toml) and its axis map: the
// sections it takes, and the map's keys for a catalogue drive ([move_values], [watchdog], commands).
TEST_F(BadInputs, StationsOfADrivePerAxis) {
  const std::string good = slurp(kFixtures / "stations" / "per-axis-station.toml");
  const fs::path file = at("stations/station.toml");
  const std::string rotation_unit = "unit_id = 2\nmap = \"../maps/oriental-az-axis.toml\"";
  const std::vector<Case> cases{
      {"[stage] beside [tilt] and [rotation]", {{"", "\n[stage]\ntransport = \"tcp\"\nhost = \"x\"\nport = 1\nmap = \"../maps/sim-stage.toml\"\n"}},
       "tilt: give [stage] (one device for both axes) or [tilt] and [rotation], not both"},
      {"[tilt] without [rotation]", {{"[rotation]", "[rotation_]"}}, "rotation: missing section: a stage of a drive per axis needs [tilt] and [rotation]"},
      {"two drives at one unit of one line", {{rotation_unit, "unit_id = 1\nmap = \"../maps/oriental-az-axis.toml\""}},
       "rotation.unit_id: tilt and rotation are both unit 1 on one line (rtu /dev/ttyUSB0 115200 E)"},
      {"a drive at another baud rate on the line", {{"baud = 115200\nparity = \"E\"\nunit_id = 3", "baud = 9600\nparity = \"E\"\nunit_id = 3"}},
       "belt.baud: tilt and belt share the serial port /dev/ttyUSB0 but not its settings"},
      {"a belt link whose recovery outlasts the drives' time-out", {{"response_timeout_s = 0.2\nline_quiet_s = 0.1\nretries = 2\nwatchdog_s = 0",
                                                                     "response_timeout_s = 0.5\nline_quiet_s = 0.1\nretries = 2\nwatchdog_s = 0"}},
       "tilt.watchdog_s: 2.5 s does not outlast the longest its heartbeat can be held back, 2.247 s by the belt"},
      {"a stage map for a drive of its own", {{"map = \"../maps/oriental-az-axis.toml\"", "map = \"../maps/sim-stage.toml\""}},
       "tilt.map: ", },
  };
  run_table(good, file, cases, [&] { return "stage status --station " + file.string(); }, scratch());

  const std::string map_good = slurp(kFixtures / "maps" / "oriental-az-axis.toml");
  const fs::path map = at("maps/az.toml");
  std::string station = good;
  for (std::size_t at = station.find("oriental-az-axis.toml"); at != std::string::npos; at = station.find("oriental-az-axis.toml", at))
    station.replace(at, std::string("oriental-az-axis.toml").size(), "az.toml");
  write(file, station);
  const std::vector<Case> map_cases{
      {"a move value of no quantity", {{"operation_type = 1 ", "operation_tipe = 1 "}}, "move_values.operation_tipe: names no quantity of this map"},
      {"a move value of a read-only quantity", {{"operation_type = 1 ", "position = 1 "}},
       "move_values.position: quantities.position is read-only: a move value is written"},
      {"a NaN move value", {{"operating_current = 1.0", "operating_current = nan"}}, "move_values.operating_current: must be a finite number"},
      {"a heartbeat of no quantity", {{"heartbeat = \"status\"", "heartbeat = \"statuss\""}}, "watchdog.heartbeat: names no quantity of this map"},
      {"a time-out that is read-only", {{"heartbeat = \"status\"", "heartbeat = \"status\"\ntimeout = \"temperature\""}},
       "watchdog.timeout: the watchdog's time-out is written to arm it"},
      {"a time-out fault code with no heartbeat", {{"heartbeat = \"status\"\n", ""}},
       "watchdog.fault_code: is the code of a time-out that a heartbeat keeps fed"},
      {"a misspelt watchdog key", {{"fault_code = 133", "fault_cod = 133"}}, "watchdog.fault_cod: unknown key; did you mean fault_code?"},
      {"a command of two registers", {{"reset_fault = 7 ", "reset_fault = 7\nstart_move = 3 "}},
       "the tilt axis: the command start_move is a flag of both control and trigger"},
      {"no start command", {{"[bits.trigger]                   # the drive acts on the value 1 and clears the register itself\nstart_move = 0\n", ""}},
       "the tilt axis needs the command start_move (a flag of a writable register such as control)"},
      {"a trigger that clears itself written as 1", {{"clears_itself = true ", "clears_itself = 1 "}}, "quantities.trigger.clears_itself: must be true or false"},
      {"a read-only register that clears itself", {{"address = 0x007F\ntype = \"u16\"\naccess = \"r\"", "address = 0x007F\ntype = \"u16\"\naccess = \"r\"\nclears_itself = true"}},
       "quantities.status.clears_itself: is for a register the host writes"},
      {"no in-position flag", {{"in_position = 14 ", "in_positon = 14 "}}, "the tilt axis needs the flag in_position of status"},
  };
  run_table(map_good, map, map_cases, [&] { return "stage status --station " + file.string(); }, scratch());
}

// Limits and plans are checked before the simulated bench moves: each run ends at once.
TEST_F(BadInputs, LimitsFiles) {
  const std::string good = slurp(kFixtures / "limits" / "fat-limits.toml");
  const fs::path file = at("limits/limits.toml");
  const std::string scale = "[measurements.scale]\nunit = \"-\"\nlow = -0.01\nhigh = 0.01\n";
  const std::string whole_scale = scale + "description = \"common scale error against the belt encoder\"\n";
  const std::vector<Case> cases{
      {"a NaN high", {{scale, "[measurements.scale]\nunit = \"-\"\nlow = -0.01\nhigh = nan\n"}},
       "measurements.scale.high: must be a finite number, not nan"},
      {"an infinite low", {{scale, "[measurements.scale]\nunit = \"-\"\nlow = -inf\nhigh = 0.01\n"}},
       "measurements.scale.low: must be a finite number"},
      {"a misspelt high", {{scale, "[measurements.scale]\nunit = \"-\"\nlow = -0.01\nhihg = 0.01\n"}},
       "measurements.scale.hihg: unknown key; did you mean high?"},
      {"no limit at all", {{scale, "[measurements.scale]\nunit = \"-\"\n"}}, "measurements.scale: needs low, high or both"},
      {"low above high", {{scale, "[measurements.scale]\nunit = \"-\"\nlow = 0.02\nhigh = 0.01\n"}},
       "measurements.scale: low must not exceed high"},
      {"a measurement the FAT takes is missing", {{whole_scale, ""}}, "measurements.scale: missing: fat measures it"},
      {"a measurement no procedure takes", {{"[measurements.scale]", "[measurements.sclae]"}},
       "measurements.sclae: no procedure measures it; did you mean scale?"},
      {"a limit as text", {{scale, "[measurements.scale]\nunit = \"-\"\nlow = \"-0.01\"\nhigh = 0.01\n"}},
       "measurements.scale.low: must be a number"},
      {"no unit", {{scale, "[measurements.scale]\nlow = -0.01\nhigh = 0.01\n"}}, "measurements.scale.unit: missing"},
      {"no version", {{"version = ", "versoin = "}}, "limits.version: missing; the file has limits.versoin"},
      {"a marginal band outside the limits", {{"marginal = [0.0, 0.05]", "marginal = [0.0, 0.5]"}},
       "measurements.linearity_error_pct.marginal: must lie inside [low, high]"},
  };
  run_table(good, file, cases,
            [&] { return "fat --sim -q --limits " + file.string() + " --out " + at("out").string() + " --db " + at("r.db").string(); },
            scratch());
  EXPECT_FALSE(fs::exists(at("out/record.json")));  // nothing ran
}

TEST_F(BadInputs, PlanFiles) {
  const std::string good = slurp(kFixtures / "plans" / "fat.toml");
  const fs::path file = at("plans/plan.toml");
  const std::string first_tilt = "phase = \"tilt_sweep\"";
  const std::vector<Case> cases{
      {"a misspelt phase", {{first_tilt, "phase = \"tilt_swep\""}}, "poses[6].phase: 'tilt_swep' is not a phase of fat"},
      {"a misspelt key", {{first_tilt, first_tilt + "\ntlit_deg = 5"}}, "poses[6].tlit_deg: unknown key; did you mean tilt_deg?"},
      {"a tilt beyond the station's limits", {{"tilt_deg = -15.0", "tilt_deg = 25"}},
       "poses[6].tilt_deg: 25 deg is outside the station's tilt_deg [-20, 20]"},
      {"a rotation beyond the station's limits", {{first_tilt, first_tilt + "\nrot_deg = -60"}},
       "poses[6].rot_deg: -60 deg is outside the station's rotation_deg [-45, 45]"},
      {"a belt speed beyond the station's", {{"speed_mps = -2.0", "speed_mps = -30.0"}},
       "poses[0].speed_mps: -30 m/s is outside the station's limits.belt_max_speed_mps [-3, 3]"},
      {"a NaN speed", {{"speed_mps = -2.0", "speed_mps = nan"}}, "poses[0].speed_mps: must be a finite number, not nan"},
      {"an infinite dwell", {{"dwell_s = 1.0", "dwell_s = inf"}}, "plan.dwell_s: must be a finite number"},
      {"a rate that wraps to 1000", {{"rate_hz = 1000", "rate_hz = 4294968296"}}, "plan.rate_hz: must be 1..50000"},
      {"no pose of a phase the FAT runs", {{"phase = \"rotation_sweep\"", "phase = \"tilt_sweep\""}},
       "poses: no pose of phase 'rotation_sweep', which fat runs", true},
      {"a dynamic amplitude beyond the tilt limits", {{"amplitude_deg = 5.0", "amplitude_deg = 30.0"}},
       "dynamic.amplitude_deg: -30 deg is outside the station's tilt_deg"},
      {"zero dynamic cycles", {{"cycles = 3", "cycles = 0"}}, "dynamic.cycles: must be 1..100"},
      {"no dynamic check while the limits judge its latency", {{"[dynamic]\namplitude_deg = 5.0\ncycles = 3\nspeed_mps = 1.0\n", ""}},
       "missing [dynamic]: the limits judge dynamic_probe_swing_pct ("},
      {"a misspelt section", {{"[dynamic]", "[dynamc]"}}, "dynamc: unknown key; did you mean dynamic?"},
      {"a misspelt array of poses", {{"[[poses]]", "[[posez]]"}}, "posez: unknown key; did you mean poses?"},
      {"no poses", {{"[[poses]]", "[[posez]]"}}, "poses: missing: a plan needs [[poses]]", true},
  };
  run_table(good, file, cases,
            [&] { return "fat --sim -q --plan " + file.string() + " --out " + at("out").string() + " --db " + at("r.db").string(); },
            scratch());
  EXPECT_FALSE(fs::exists(at("out/record.json")));
}

TEST_F(BadInputs, SimBenchConfigurations) {
  const std::string good = slurp(kFixtures / "sim-bench" / "example.toml");
  const fs::path file = at("sim-bench/sim.toml");
  const std::vector<Case> cases{
      {"a port that wraps", {{"port = 0\nunit_id = 1\nmap = \"../maps/sim-stage.toml\"", "port = 4294967296\nunit_id = 1\nmap = \"../maps/sim-stage.toml\""}},
       "stage.port: must be 0..65535"},
      {"infinite physics", {{"settle_hz = 8.0", "settle_hz = inf"}}, "stage.physics.settle_hz: must be a finite number"},
      {"negative physics", {{"ripple_hz = 3.0", "ripple_hz = -3.0"}}, "belt.physics.ripple_hz: must not be negative"},
      {"a belt that slips more than it moves", {{"slip_fraction = 0.0", "slip_fraction = 2"}},
       "belt.physics.slip_fraction: must be 0 .. 0.5 (the surface's slip, a fraction of the encoder's speed), not 2"},
      {"a wobble with no decay", {{"settle_time_constant_s = 0.15", "settle_time_constant_s = 0"}},
       "stage.physics.settle_time_constant_s: must be above 0 .. 10 (the wobble's decay, s), not 0"},
      {"an encoder noisier than a degree", {{"encoder_noise_rad = 1e-6", "encoder_noise_rad = 0.1"}},
       "stage.physics.encoder_noise_rad: must be 0 .. 0.01 (the encoder's noise, rad), not 0.1"},
      {"a misspelt physics key", {{"settle_hz = 8.0", "setle_hz = 8.0"}}, "stage.physics.setle_hz: unknown key; did you mean settle_hz?"},
      {"an unknown fault", {{"kind = \"following_error\"", "kind = \"meltdown\""}}, "stage.faults[0].kind: unknown fault 'meltdown'"},
      {"a fault's misspelt key", {{"after_s = 0.5", "aftr_s = 0.5"}}, "stage.faults[0].aftr_s: unknown key; did you mean after_s?"},
      {"a NaN fault time", {{"after_s = 0.5", "after_s = nan"}}, "stage.faults[0].after_s: must be a finite number"},
      {"an exception code that wraps", {{"after_s = 0.5", "after_s = 0.5\ncode = 4294967300"}}, "stage.faults[0].code: must be 1..11"},
      {"a seed that is text", {{"seed = 1", "seed = \"one\""}}, "stage.seed: must be an integer"},
      {"a map name too long for the file system (found by fuzzing: it threw filesystem_error)",
       {{"map = \"../maps/sim-stage.toml\"", "map = \"../maps/" + std::string(300, 'x') + ".toml\""}},
       "stage.map: no such file: "},
      {"an unknown section", {{"", "\n[beltt]\nport = 1\n"}}, "beltt: unknown key; did you mean belt?"},
      {"a stage fault on the I/O module", {{"# [[io.openings]]", "[[io.faults]]\nkind = \"axis_alarm\"\n#"}},
       "io.faults[0].kind: the I/O module has only network faults"},
      {"an opening of an interlock the bench has not", {{"# [[io.openings]]\n# interlock = \"guard_closed\"", "[[io.openings]]\ninterlock = \"guard_open\"\n#"}},
       "io.openings[0].interlock: must be guard_closed, estop_healthy or laser_key, not 'guard_open'"},
      {"an I/O module's map without the wired channels", {{"map = \"../maps/moxa-iologik-e1212.toml\"", "map = \"../maps/sim-belt.toml\""}},
       "io.map: has no quantity di0: the simulated bench wires its guard_closed to it"},
  };
  run_table(good, file, cases, [&] { return "sim-bench --config " + file.string(); }, scratch());
  const std::string per_axis = slurp(kFixtures / "sim-bench" / "per-axis.toml");
  const std::vector<Case> per_axis_cases{
      {"[stage] beside [tilt]", {{"", "\n[stage]\nport = 0\n"}}, "stage: give [stage] (one device for both axes) or [tilt] and [rotation], not both"},
      {"[tilt] alone", {{"[rotation]", "[rotatoin]"}}, "rotation: missing section"},
      {"a drive with no map", {{"map = \"../maps/oriental-az-axis.toml\"\nfault_codes", "fault_codes"}},
       "tilt.map: missing: a drive per axis needs an axis map"},
      {"a fault code the map does not list", {{"following_error = 16", "following_error = 17"}}, "tilt.fault_codes.following_error: code 17 is not in [fault_codes.fault_code]"},
      {"a map of both axes for one drive", {{"map = \"../maps/oriental-az-axis.toml\"\nfault_codes = { following_error = 16, alarm = 48, watchdog = 133 }  #",
                                             "map = \"../maps/sim-stage.toml\"\nfault_codes = { following_error = 1, alarm = 2, watchdog = 3 }  #"}},
       "tilt.map: is not the map of one axis's drive"},
      {"a drive time-out beyond 60 s", {{"drive_watchdog_s = 5.0", "drive_watchdog_s = 61"}}, "tilt.drive_watchdog_s: must be 0 (off) .. 60 s"},
      {"a drive time-out its link can hold back", {{"drive_watchdog_s = 5.0", "drive_watchdog_s = 1.0"}},
       "tilt.drive_watchdog_s: 1 s is shorter than its line can hold the heartbeat back with the margin"},
      {"an axis key on a drive's fault", {{"# [[tilt.faults]]", "[[tilt.faults]]\nkind = \"axis_alarm\"\naxis = \"tilt\"\n#"}},
       "tilt.faults[0].axis: unknown key"},
  };
  const fs::path per_axis_file = at("sim-bench/per-axis.toml");
  run_table(per_axis, per_axis_file, per_axis_cases, [&] { return "sim-bench --config " + per_axis_file.string(); }, scratch());
}

// calib.json: read by dr before it reads the drive, so a folder with its drive.json is enough.
TEST_F(BadInputs, CalibrationFiles) {
  write(at("drive/drive.json"), slurp(kJsonSeeds / "drive.json"));
  const std::string good = slurp(kJsonSeeds / "calib.json");
  const fs::path file = at("calib.json");
  const std::vector<Case> cases{
      {"a scale of -1", {{"\"scale\": 0.0002", "\"scale\": -1"}}, "key 'scale' is -1: it must be -0.1 .. 0.1"},
      {"a delay of 1e308 s", {{"\"delay_s\": 0.004", "\"delay_s\": 1e308"}}, "key 'delay_s' is 1e+308 s: it must be -1 .. 1 s"},
      {"a delay of 1e6 s", {{"\"delay_s\": 0.004", "\"delay_s\": 1e6"}}, "key 'delay_s' is 1e+06 s"},
      {"a number beyond a double", {{"\"dtheta1_deg\": -1.2159", "\"dtheta1_deg\": 1e400"}}, "not valid JSON"},
      {"an angle of 45 deg", {{"\"dtheta2_deg\": 0.0101", "\"dtheta2_deg\": 45"}}, "key 'dtheta2_deg' is 45 deg: it must be -10 .. 10 deg"},
      {"a key twice", {{"\"scale\": 0.0002", "\"scale\": 0.0002, \"scale\": 0.5"}}, "key 'scale' appears twice in one object"},
      {"a required key missing", {{"\"phi_mz_deg\": -0.2869,", ""}}, "missing key 'phi_mz_deg'"},
      {"an angle as text", {{"\"dtheta1_deg\": -1.2159", "\"dtheta1_deg\": \"-1.2\""}}, "key 'dtheta1_deg' must be a finite number"},
      {"a lever arm of two numbers", {{"[0.1, 1.2, -0.4]", "[0.1, 1.2]"}}, "key 'lever_arm_m' must be an array of 3 numbers"},
      {"a lever arm of a kilometre", {{"[0.1, 1.2, -0.4]", "[0.1, 1000, -0.4]"}}, "key 'lever_arm_m' has 1000"},
      {"an array, not an object", {{"{", "["}, {"\n}", "\n]"}}, "not valid JSON"},
      {"not JSON", {{"{", "phi_mz_deg = 1\n{"}}, "not valid JSON"},
      {"a misspelt optional key", {{"\"lever_arm_m\"", "\"lever_arm\""}}, "key 'lever_arm': unknown key; did you mean lever_arm_m?"},
      {"a misspelt delay", {{"\"delay_s\"", "\"delay\""}}, "key 'delay': unknown key; did you mean delay_s?"},
      {"a misspelt required key", {{"\"phi_mz_deg\"", "\"phi_mz_dge\""}}, "key 'phi_mz_dge': unknown key; did you mean phi_mz_deg?"},
      {"a key no writer writes", {{"\"scale\": 0.0002", "\"scale\": 0.0002, \"temperature_c\": 21"}}, "key 'temperature_c': unknown key (known here: "},
  };
  run_table(good, file, cases,
            [&] { return "dr " + at("drive").string() + " -q --calib " + file.string() + " --out " + at("dr.json").string(); }, scratch());
}

// drive.json: read first by ins, dr and calibrate, before any CSV file.
TEST_F(BadInputs, DriveDescriptions) {
  const std::string good = slurp(kJsonSeeds / "drive.json");
  const fs::path file = at("drive/drive.json");
  const std::vector<Case> cases{
      {"theta_d of 0", {{"\"theta_d_deg\": 70.0", "\"theta_d_deg\": 0"}}, "key 'ldv.theta_d_deg' is 0 deg: it must be 1 .. 89 deg"},
      {"theta_d of 90", {{"\"theta_d_deg\": 70.0", "\"theta_d_deg\": 90"}}, "key 'ldv.theta_d_deg' is 90 deg"},
      {"a wavelength of 0", {{"\"wavelength_m\": 5.32e-07", "\"wavelength_m\": 0"}}, "key 'ldv.wavelength_m' is 0 m"},
      {"a negative static period", {{"\"static_s\": 120.0", "\"static_s\": -5"}}, "key 'static_s' is -5 s: it must be 1 .. 86400 s"},
      {"an LDV rate of 0", {{"\"ldv\": 100.0", "\"ldv\": 0"}}, "key 'rates_hz.ldv' is 0 Hz: it must be 1 .. 100000 Hz"},
      {"an LDV rate as text", {{"\"ldv\": 100.0", "\"ldv\": \"fast\""}}, "key 'rates_hz.ldv' must be a finite number"},
      {"ldv as text",
       {{"\"ldv\": {\n    \"convention\": \"dtheta_i = theta_i - theta_d; C_m_b = Rz(phi_mz) (see docs/conventions.md)\",\n"
         "    \"theta_d_deg\": 70.0,\n    \"wavelength_m\": 5.32e-07\n  }",
         "\"ldv\": \"x\""}},
       "key 'ldv' must be an object, found \"x\""},
      {"rates as text", {{"\"rates_hz\": {\n    \"gnss\": 10.0,\n    \"imu\": 100.0,\n    \"ldv\": 100.0,\n    \"truth\": 10.0\n  }", "\"rates_hz\": \"x\""}},
       "key 'rates_hz' must be an object, found \"x\""},
      {"a misspelt static period", {{"\"static_s\"", "\"static\""}}, "key 'static': unknown key; did you mean static_s?"},
      {"a misspelt rate", {{"\"ldv\": 100.0", "\"ldvv\": 100.0"}}, "key 'rates_hz.ldvv': unknown key; did you mean ldv?"},
      {"a misspelt truth", {{"\"dtheta1_deg\": -1.21587", "\"dtheta_1_deg\": -1.21587"}},
       "key 'truth.ldv.dtheta_1_deg': unknown key; did you mean dtheta1_deg?"},
      {"a section no writer writes", {{"\"static_s\": 120.0", "\"static_s\": 120.0, \"driver\": {\"id\": 7}"}},
       "key 'driver': unknown key (known here: format, format_version, generator, static_s, imu, rates_hz, ldv, truth, gnss, vehicle)"},
      {"an IMU's data sheet without its random walks",
       {{"\"static_s\": 120.0", "\"static_s\": 120.0, \"imu\": {\"gyro_bias_deg_h\": 1, \"accel_bias_ug\": 300}"}},
       "missing key 'imu.arw_deg_rth'"},
      {"a negative gyro bias",
       {{"\"static_s\": 120.0", "\"static_s\": 120.0, \"imu\": {\"gyro_bias_deg_h\": -1, \"accel_bias_ug\": 300, "
                                 "\"arw_deg_rth\": 0.1, \"vrw_ug_rthz\": 50}"}},
       "key 'imu.gyro_bias_deg_h' is -1 deg/h: it must be 0 .. 3600 deg/h"},
      {"a misspelt IMU key",
       {{"\"static_s\": 120.0", "\"static_s\": 120.0, \"imu\": {\"gyro_bias_deg_h\": 1, \"accel_bias_ug\": 300, "
                                 "\"arw_deg_rthz\": 0.1, \"vrw_ug_rthz\": 50}"}},
       "key 'imu.arw_deg_rthz': unknown key; did you mean arw_deg_rth?"},
      {"a key a known section does not have", {{"\"static_s\": 120.0", "\"static_s\": 120.0, \"vehicle\": {\"id\": 7}"}},
       "key 'vehicle.id': unknown key (known here: no_slip_point_m)"},
      {"another format", {{"\"ldvrig-drive\"", "\"somebody-else\""}}, "key 'format' is \"somebody-else\", not \"ldvrig-drive\""},
      {"a version this ldvrig does not read", {{"\"format_version\": 1", "\"format_version\": 2"}},
       "format_version 2, and this ldvrig reads version 1"},
      {"no format", {{"\"format\": \"ldvrig-drive\",", ""}}, "missing key 'format'"},
      {"a key twice", {{"\"static_s\": 120.0", "\"static_s\": 120.0, \"static_s\": 1"}}, "key 'static_s' appears twice"},
      {"a number beyond a double", {{"\"static_s\": 120.0", "\"static_s\": 1e400"}}, "not valid JSON"},
      {"not an object", {{"", "x"}}, "not valid JSON"},
  };
  for (const char* command : {"ins", "calibrate"})
    run_table(good, file, cases, [&] { return std::string(command) + " -q " + at("drive").string() + " --out " + at("o.json").string(); },
              scratch());
}

TEST_F(BadInputs, ADriveWithoutItsDescriptionOrWithAFolderForIt) {
  fs::create_directories(at("drive"));
  Result r = run_ldvrig("ins -q " + at("drive").string() + " --out " + at("o.json").string(), scratch());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(at("drive/drive.json").string() + ": no such file: a drive folder holds drive.json"));
  fs::create_directories(at("drive/drive.json"));
  r = run_ldvrig("ins -q " + at("drive").string() + " --out " + at("o.json").string(), scratch());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(at("drive/drive.json").string() + ": not a file"));
}

// A drive's CSV files: a real drive (sim-drive's short scenario), one file spoilt per case; the
// others are links to the good ones.
class BadDrives : public BadInputs {
 protected:
  static void SetUpTestSuite() {
    good_ = new ldvrig::test::TempDir();
    const Result r = run_ldvrig("-q sim-drive --scenario short --static-s 30 --out " + (good_->path() / "drive").string(), good_->path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete good_; }

  // The drive with `file` rewritten by `spoil`; returns the folder.
  fs::path spoilt(const std::string& file, const std::function<std::string(std::string)>& spoil) {
    const fs::path d = at("drive-" + std::to_string(++count_));
    fs::create_directories(d);
    for (const auto& e : fs::directory_iterator(good_->path() / "drive"))
      if (e.path().filename() != file) fs::create_symlink(e.path(), d / e.path().filename());
    write(d / file, spoil(slurp(good_->path() / "drive" / file)));
    return d;
  }
  void expect_refused(const std::string& command, const fs::path& drive, const std::string& file, const std::string& says) {
    const Result r = run_ldvrig(command + " -q " + drive.string() + " --out " + at("o.json").string(), scratch());
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr((drive / file).string() + ":"));
    EXPECT_THAT(r.err, HasSubstr(says));
    EXPECT_FALSE(fs::exists(at("o.json"))) << "an output was written for work that was not done";
  }
  static ldvrig::test::TempDir* good_;
  int count_ = 0;
};
ldvrig::test::TempDir* BadDrives::good_ = nullptr;

std::string replace_line(std::string text, std::size_t line, const std::string& with) {
  std::size_t start = 0;
  for (std::size_t i = 0; i < line; ++i) start = text.find('\n', start) + 1;
  const std::size_t end = text.find('\n', start);
  return text.replace(start, end - start, with);
}

std::string last_line_with_time(std::string text, const std::string& t) {
  const std::size_t end = text.rfind('\n', text.size() - 2) + 1;
  const std::size_t comma = text.find(',', end);
  return text.replace(end, comma - end, t);
}

TEST_F(BadDrives, CsvFilesWhoseNumbersCannotBeMeasurements) {
  std::size_t n = 0;
  const auto imu_line_2 = [](std::string s) { return replace_line(s, 2, "0.02,1e308,0,0,0,0,9.8"); };
  for (const char* command : {"ins", "dr", "calibrate"}) {
    SCOPED_TRACE(command);
    expect_refused(command, spoilt("imu.csv", imu_line_2), "imu.csv", ":3: an angle increment of 1e+308 rad in 0.01 s");
    expect_refused(command, spoilt("imu.csv", [](std::string s) { return replace_line(s, 2, "0.02,0,0,0,0,0,1e300"); }), "imu.csv",
                   ":3: a velocity increment of 1e+300 m/s");
    expect_refused(command, spoilt("imu.csv", [](std::string s) { return last_line_with_time(s, "1e308"); }), "imu.csv",
                   "s after the sample before: an IMU interval of more than 10 s");
    expect_refused(command, spoilt("imu.csv", [](std::string s) { return s.substr(0, s.size() - 3); }), "imu.csv",
                   "the last line has no newline");
    expect_refused(command, spoilt("drive.json", [](std::string s) {
                     return s.replace(s.find("\"static_s\": 30.0"), 16, "\"static_s\": 700.0");
                   }), "imu.csv", ": the IMU data end with the static period of 700");
    n += 5;
  }
  const auto header_only = [](std::string s) { return s.substr(0, s.find('\n') + 1); };
  expect_refused("dr", spoilt("ldv.csv", header_only), "ldv.csv", ": no valid LDV sample after the alignment");
  const Result r = run_ldvrig("calibrate -q " + spoilt("ldv.csv", header_only).string() + " --out " + at("o.json").string(), scratch());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("ldv.csv: the filter made no update with the LDV's speeds"));
  EXPECT_FALSE(fs::exists(at("o.json")));
  std::printf("[ bad inputs ] %zu cases for a drive's CSV files\n", n + 2);
}

}  // namespace

namespace {

// Each error names the thing at fault, and no bad argument ends in a success.
TEST_F(BadInputs, MessagesNameTheThingAtFault) {
  // A station whose map is bad: the map is named before any device or LDV is looked for.
  std::string station = slurp(kFixtures / "stations" / "example-station.toml");
  station.replace(station.find("../maps/sim-stage.toml"), 22, "../maps/map.toml");
  write(at("stations/station.toml"), station);
  write(at("maps/map.toml"), "[device]\nname = \"x\"\naddressing = \"pdu\"\n[quantities.a]\naddress = 1\nscale = inf\n");
  Result r = run_ldvrig("fat -q --station " + at("stations/station.toml").string() + " --out " + at("out").string() + " --db " +
                            at("r.db").string(),
                        scratch());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(at("maps/map.toml").string() + ": quantities.a.scale: must be a finite number"));
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("LDV")));
  // A date that is not one.
  r = run_ldvrig("results list --since garbage --db " + at("r.db").string(), scratch());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--since: must be an ISO 8601 date or UTC time"));
  // A file that is not a database is not made one.
  write(at("empty.db"), "");
  r = run_ldvrig("results list --db " + at("empty.db").string(), scratch());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(at("empty.db").string() + ": an empty file, not a results database"));
  EXPECT_EQ(fs::file_size(at("empty.db")), 0u);
  write(at("text.db"), "run,kind\n");
  r = run_ldvrig("results list --db " + at("text.db").string(), scratch());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(at("text.db").string() + ": not an SQLite file"));
  // A serial longer than the protocol's field is refused, not cut to another LDV's.
  r = run_ldvrig("ldv info --sim --sim-dut-serial LDV-SIM-0001-EXTRA", scratch());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--sim-dut-serial: must be 1..16 printable ASCII characters"));
  // Another unit's calibration accepted by a name no LDV can have, or for a reason the record
  // could not hold: refused at the command line, as the station API refuses them.
  write(at("calib.json"), "{}");
  const std::string checkout = "checkout --sim --calib " + at("calib.json").string() + " --out " + at("co").string();
  r = run_ldvrig(checkout + " --accept-calibration-of LDV-SIM-0001-EXTRA --reason twin", scratch());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--accept-calibration-of: must be 1..16 printable ASCII characters"));
  r = run_ldvrig(checkout + " --accept-calibration-of LDV-B --reason " + std::string(65, 'x'), scratch());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--reason: the reason "));
  r = run_ldvrig(checkout + " --accept-calibration-of LDV-B --reason 'twin\x01unit'", scratch());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--reason: the reason "));
  EXPECT_FALSE(std::filesystem::exists(at("co")));
  // A static period of zero from the command line.
  r = run_ldvrig("ins -q " + scratch().string() + " --static-s 0", scratch());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--static-s"));
  // An infinite number where a positive one is asked for: no limit is not a limit. Refused before
  // anything opens (no record folder, no database).
  const std::string out = " --out " + at("inf").string();
  for (const std::string& command : {"fat --sim" + out, "checkout --sim --calib " + (kJsonSeeds / "calib.json").string() + out,
                                     "serve --sim --listen 127.0.0.1:0 --runs-dir " + at("inf").string()}) {
    SCOPED_TRACE(command);
    r = run_ldvrig(command + " -q --time-limit-s inf --db " + at("inf.db").string(), scratch());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("--time-limit-s: Value inf is not a finite number above 0"));
    EXPECT_FALSE(fs::exists(at("inf")));
    EXPECT_FALSE(fs::exists(at("inf.db")));
  }
  r = run_ldvrig("ins -q " + scratch().string() + " --static-s inf", scratch());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--static-s: Value inf is not a finite number above 0"));
  for (const char* arw : {"inf", "-0.001"}) {
    r = run_ldvrig(std::string("paper -q --arw-deg-rth ") + arw + out, scratch());
    EXPECT_EQ(r.exit_code, 2) << arw;
    EXPECT_THAT(r.err, HasSubstr(std::string("--arw-deg-rth: Value ") + arw + " is not a finite number of at least 0"));
    EXPECT_FALSE(fs::exists(at("inf"))) << "nothing simulated";
  }
}

// RFC 4180: a field with a comma, a quote, CR or LF is quoted, its quotes doubled.
TEST_F(BadInputs, ExportedCsvQuotesWhatNeedsQuotes) {
  std::string limits = slurp(kFixtures / "limits" / "fat-limits.toml");
  const std::string unit = "[measurements.protocol_major]\nunit = \"-\"";
  limits.replace(limits.find(unit), unit.size(), "[measurements.protocol_major]\nunit = \"major, \\\"v\\\"\"");
  write(at("limits.toml"), limits);
  const Result run = run_ldvrig("fat --sim -q --time-limit-s 4 --limits " + at("limits.toml").string() + " --out " + at("out").string() +
                                    " --db " + at("r.db").string(),
                                scratch());
  ASSERT_EQ(run.exit_code, 2) << run.err;  // TIMEOUT: the identify phase, with protocol_major, is in
  const Result r = run_ldvrig("results export --db " + at("r.db").string(), scratch());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr(",protocol_major,1,\"major, \"\"v\"\"\",1,1,PASS,true\n"));  // the last column: simulated
}

}  // namespace
