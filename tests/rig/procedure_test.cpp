// The bench procedures end to end, as a user runs them: ldvrig fat and ldvrig checkout on the
// simulated bench (stage and belt over Modbus TCP, the LDV emulated under umockdev), the record,
// the results database, the report in headless Chromium.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "../nav/test_util.hpp"
#include "cli_helpers.hpp"
#include "command_output.hpp"
#include "junit_check.hpp"

using namespace ldvrig::test;
using ::testing::HasSubstr;

namespace {

const std::string kQuickPlan = std::string(LDVRIG_TEST_PLANS_DIR) + "/fat-quick.toml";

// The measurement of that name in a record.
nlohmann::json measurement(const nlohmann::json& record, const std::string& name) {
  for (const auto& m : record["measurements"])
    if (m["name"] == name) return m;
  ADD_FAILURE() << "no measurement " << name;
  return {};
}

class Procedures : public ::testing::Test {
 protected:
  std::filesystem::path db() const { return scratch_.path() / "results.db"; }
  TempDir scratch_;
};

}  // namespace

// One full FAT of a good DUT (a minute), then what rests on it: the record, the calibration file,
// the results database, the report in Chromium, and checkouts of the same DUT and of a knocked one.
TEST_F(Procedures, AGoodDutPassesAndItsRecordDatabaseReportAndCheckoutsHold) {
  const auto fat_dir = scratch_.path() / "fat";
  const Result fat = run_ldvrig("-q fat --sim --sim-dut-dtheta1-deg 0.35 --sim-dut-dtheta2-deg -0.22 --sim-dut-scale 0.0015 --out " +
                                    fat_dir.string() + " --db " + db().string() + " --operator tester --junit " + (scratch_.path() / "fat-junit.xml").string(),
                                scratch_.path());
  const auto record = [&] { return json_at(fat_dir / "record.json"); };
  {
    SCOPED_TRACE("the FAT's JUnit file, as a CI server reads it");
    const auto junit = scratch_.path() / "fat-junit.xml";
    EXPECT_EQ(junit_schema_problems(junit), "");
    EXPECT_EQ(junit_xpath(junit, "/testsuite/@name"), "fat LDV-SIM-0001");
    EXPECT_EQ(junit_xpath(junit, "/testsuite/@hostname"), "sim");
    EXPECT_EQ(junit_xpath(junit, "/testsuite/@failures") + junit_xpath(junit, "/testsuite/@errors"), "00");
    EXPECT_EQ(junit_xpath(junit, "count(//testcase)"), std::to_string(record()["measurements"].size() + 2));  // + calibration_file, outcome
    EXPECT_EQ(junit_xpath(junit, "//testcase[@name='dtheta1_deg']/@classname"), "fat.bench_fit");
    EXPECT_THAT(junit_xpath(junit, "/testsuite/system-out"), HasSubstr("[[ATTACHMENT|" + (fat_dir / "record.json").string() + "]]"));
    EXPECT_THAT(junit_xpath(junit, "/testsuite/system-out"), HasSubstr("report: " + (fat_dir / "report.html").string()));
    EXPECT_THAT(junit_xpath(junit, "/testsuite/system-out"), HasSubstr("[[ATTACHMENT|" + (fat_dir / "calib.json").string() + "]]"));
    EXPECT_THAT(fat.out, HasSubstr("junit:    " + junit.string()));
  }
  {
    SCOPED_TRACE("the FAT");
    ASSERT_EQ(fat.exit_code, 0) << fat.out << fat.err;
    EXPECT_THAT(fat.out, HasSubstr("FAT: PASS"));
    EXPECT_THAT(fat.out, HasSubstr("record:   " + (fat_dir / "record.json").string()));
    const nlohmann::json r = record();
    EXPECT_EQ(r["outcome"], "PASS");
    EXPECT_EQ(r["dut"]["serial"], "LDV-SIM-0001");
    EXPECT_EQ(r["operator"], "tester");
    EXPECT_EQ(r["attempt"], 1);  // the DUT's first FAT in this database
    EXPECT_EQ(r["limits"]["sha256"].get<std::string>().size(), 64u);
    // What the run rests on, by content: the plan and the limits as read, the register maps.
    const auto plan_file = std::filesystem::path(LDVRIG_FIXTURE_MAPS_DIR) / ".." / "plans" / "fat.toml";
    EXPECT_EQ(r["plan"]["name"], "ldv-fat");
    EXPECT_EQ(r["plan"]["content"], slurp(plan_file));
    EXPECT_EQ(r["plan"]["sha256"], output_of("sha256sum " + plan_file.string() + " | cut -c1-64 | tr -d '\\n'"));
    EXPECT_EQ(r["limits"]["content"].get<std::string>().size(), std::filesystem::file_size(r["limits"]["file"].get<std::string>()));
    EXPECT_EQ(r["station"]["configuration"]["stage"]["map_sha256"].get<std::string>().size(), 64u);
    EXPECT_FALSE(r["dut"]["firmware"].get<std::string>().empty());
    const auto within_3_sigma = [&](const std::string& name, const std::string& sigma, double truth) {
      const double value = measurement(r, name)["value"], s = measurement(r, sigma)["value"];
      EXPECT_LT(std::abs(value - truth), 3 * s) << name << " " << value << " +- " << s;
    };
    within_3_sigma("dtheta1_deg", "dtheta1_sigma_deg", 0.35);
    within_3_sigma("dtheta2_deg", "dtheta2_sigma_deg", -0.22);
    for (const auto& m : r["measurements"]) {
      EXPECT_TRUE(m.contains("name") && m.contains("value") && m.contains("unit") && m.contains("low") && m.contains("high"));
      EXPECT_NE(m["outcome"], "FAIL") << m.dump();
  }
  EXPECT_NEAR(measurement(r, "ldv_latency_ms")["value"].get<double>(), 2.0, 1.5);  // the injected latency
  // The calibration file has the keys the navigation commands read, and where it came from.
  const nlohmann::json calib = json_at(fat_dir / "calib.json");
  EXPECT_NEAR(calib["dtheta1_deg"].get<double>(), measurement(r, "dtheta1_deg")["value"].get<double>(), 1e-12);
  EXPECT_TRUE(calib.contains("phi_mz_deg") && calib.contains("scale") && calib.contains("sigma_dtheta1_deg"));
  EXPECT_EQ(calib["format"], "ldvrig-calibration");
  EXPECT_EQ(calib["format_version"], 2);
  EXPECT_EQ(calib["provenance"]["run_id"], r["id"]);
  EXPECT_EQ(calib["provenance"]["dut_serial"], "LDV-SIM-0001");
  EXPECT_EQ(calib["provenance"]["plan_sha256"], r["plan"]["sha256"]);
  // The raw captures, with their hashes.
  ASSERT_EQ(r["captures"].size(), 2u);
  EXPECT_TRUE(std::filesystem::exists(fat_dir / r["captures"][0]["file"].get<std::string>()));
  EXPECT_LT(std::abs(r["bench_at_end"]["belt_mps"].get<double>()), 0.005);
  }
  {
    SCOPED_TRACE("the results database");
    Result l = run_ldvrig("results list --json --serial LDV-SIM-0001 --db " + db().string(), scratch_.path());
    ASSERT_EQ(l.exit_code, 0) << l.err;
    const nlohmann::json runs = nlohmann::json::parse(l.out);
    ASSERT_GE(runs.size(), 1u);
    const std::string id = runs[0]["id"];
    EXPECT_EQ(runs[0]["outcome"], "PASS");
    // The row keeps the plan's and the limits' hashes, and that the bench was simulated, as the record does.
    EXPECT_EQ(runs[0]["plan_sha256"], record()["plan"]["sha256"]);
    EXPECT_EQ(runs[0]["limits_sha256"], record()["limits"]["sha256"]);
    EXPECT_EQ(runs[0]["simulated"], true);
    EXPECT_EQ(record()["simulated"], true);
    // Stats and the fleet page are of the product: a simulated bench's runs only when asked for.
    Result stats = run_ldvrig("results stats --json --db " + db().string(), scratch_.path());
    ASSERT_EQ(stats.exit_code, 0) << stats.err;
    EXPECT_EQ(nlohmann::json::parse(stats.out)["runs"], 0);
    stats = run_ldvrig("results stats --json --include-simulated --db " + db().string(), scratch_.path());
    ASSERT_EQ(stats.exit_code, 0) << stats.err;
    const nlohmann::json with_simulated = nlohmann::json::parse(stats.out);
    EXPECT_GE(with_simulated["runs"].get<int>(), 1);
    const std::string plan_group = "ldv-fat 1.0 (sha256 " + record()["plan"]["sha256"].get<std::string>().substr(0, 12) + ")";
    EXPECT_TRUE(std::any_of(with_simulated["yields"].begin(), with_simulated["yields"].end(),
                            [&](const nlohmann::json& y) { return y["by"] == "plan" && y["key"] == plan_group; }))
        << with_simulated["yields"].dump();
    Result page = run_ldvrig("results report --db " + db().string() + " --out " + (scratch_.path() / "fleet.html").string(), scratch_.path());
    EXPECT_EQ(page.exit_code, 2);
    EXPECT_THAT(page.err, HasSubstr("runs on a simulated bench are left out: --include-simulated counts them"));
    Result none = run_ldvrig("results list --json --outcome FAIL --kind fat --station-id sim --since 2026-01-01 --db " + db().string(), scratch_.path());
    EXPECT_EQ(nlohmann::json::parse(none.out).size(), 0u);
    // --station is a station file here too: results reads the database its [results] db names.
    const auto station = scratch_.path() / "station.toml";
    const std::string maps = LDVRIG_FIXTURE_MAPS_DIR;
    std::ofstream(station) << "[station]\nid = \"sim\"\n[stage]\ntransport = \"tcp\"\nhost = \"127.0.0.1\"\nport = 1502\nmap = \"" << maps
                           << "/sim-stage.toml\"\n[belt]\ntransport = \"tcp\"\nhost = \"127.0.0.1\"\nport = 1503\nmap = \"" << maps
                           << "/sim-belt.toml\"\n[limits]\ntilt_deg = [-15, 15]\nrotation_deg = [-30, 30]\naxis_max_speed_deg_s = 20\n"
                           << "axis_max_acceleration_deg_s2 = 80\nbelt_max_speed_mps = 2\n[results]\ndb = \"" << db().filename().string() << "\"\n";
    Result by_station = run_ldvrig("results list --json --station " + station.string(), scratch_.path());
    ASSERT_EQ(by_station.exit_code, 0) << by_station.err;
    EXPECT_EQ(nlohmann::json::parse(by_station.out)[0]["id"], id);
    EXPECT_EQ(run_ldvrig("results list --station " + station.string() + " --db x.db", scratch_.path()).exit_code, 2);  // one or the other
    Result show = run_ldvrig("results show " + id + " --json --db " + db().string(), scratch_.path());
    ASSERT_EQ(show.exit_code, 0) << show.err;
    EXPECT_EQ(nlohmann::json::parse(show.out)["phases"][0]["name"], "identify");
    const auto csv = scratch_.path() / "export.csv";
    Result exp = run_ldvrig("results export --format csv --out " + csv.string() + " --db " + db().string(), scratch_.path());
    ASSERT_EQ(exp.exit_code, 0) << exp.err;
    EXPECT_THAT(slurp(csv), HasSubstr(",bench_fit,dtheta1_deg,"));
    EXPECT_EQ(run_ldvrig("results list --db " + (scratch_.path() / "nothing.db").string(), scratch_.path()).exit_code, 2);
  }
  {
    SCOPED_TRACE("the report in headless Chromium");
    const auto report = fat_dir / "report.html";
    // Chromium's own log goes to console.txt (its page console among it); the DOM to standard output.
    const std::string out = output_of("{ chromium --headless --no-sandbox --disable-gpu --enable-logging=stderr --v=0 "
                                      "--virtual-time-budget=3000 --dump-dom file://" + report.string() + " 2>" +
                                      (scratch_.path() / "console.txt").string() + "; }");
    EXPECT_THAT(out, HasSubstr("<div id=\"verdict\" class=\"PASS\">PASS</div>"));
    EXPECT_THAT(out, HasSubstr("<svg"));
    EXPECT_THAT(out, HasSubstr("dtheta1_deg"));
    EXPECT_THAT(out, HasSubstr("<table id=\"provenance\"><tbody><tr><th>run</th><td>" + record()["id"].get<std::string>() + "</td></tr>"));
    EXPECT_THAT(out, HasSubstr("<th>plan</th><td>ldv-fat v1.0"));
    EXPECT_THAT(out, HasSubstr("<th>DUT firmware</th><td>" + record()["dut"]["firmware"].get<std::string>() + "</td>"));
    const std::string console = slurp(scratch_.path() / "console.txt");
    EXPECT_THAT(console, ::testing::Not(HasSubstr("CONSOLE"))) << console;
    EXPECT_THAT(console, ::testing::Not(HasSubstr("Uncaught"))) << console;
  }
  {
    SCOPED_TRACE("checkouts");
    ASSERT_EQ(fat.exit_code, 0);
    const std::string calib = " --calib " + (fat_dir / "calib.json").string() + " --db " + db().string();
    Result go = run_ldvrig("checkout --sim --sim-dut-dtheta1-deg 0.35 --sim-dut-dtheta2-deg -0.22 --sim-dut-scale 0.0015 --out " +
                               (scratch_.path() / "go").string() + calib,
                           scratch_.path());
    EXPECT_EQ(go.exit_code, 0) << go.out << go.err;
    EXPECT_THAT(go.out, HasSubstr("CHECKOUT: PASS\nGO: the stored calibration holds\n"));  // the verdict in words below it
    EXPECT_THAT(go.err, HasSubstr("CHECKOUT LDV-SIM-0001"));  // the progress bar names the LDV found, without --serial
    // The same DUT on a bench of a drive per axis (two Oriental AZ drivers): the same verdict, and the
    // record names both drives.
    const std::string per_axis = (std::filesystem::path(LDVRIG_FIXTURE_MAPS_DIR) / ".." / "sim-bench" / "per-axis.toml").string();
    Result drives = run_ldvrig("-q checkout --sim --sim-config " + per_axis + " --out " + (scratch_.path() / "per-axis").string() + calib,
                               scratch_.path());
    EXPECT_EQ(drives.exit_code, 0) << drives.out << drives.err;
    EXPECT_THAT(drives.out, HasSubstr("GO: the stored calibration holds"));
    const nlohmann::json station = json_at(scratch_.path() / "per-axis" / "record.json")["station"]["configuration"];
    EXPECT_THAT(station["tilt"]["map"].get<std::string>(), HasSubstr("oriental-az-axis.toml"));
    EXPECT_THAT(station["rotation"]["map"].get<std::string>(), HasSubstr("oriental-az-axis.toml"));
    EXPECT_FALSE(station.contains("stage"));
    // The probe was knocked: dtheta1 moved by 0.2 deg since the FAT.
    Result knocked = run_ldvrig("-q checkout --sim --sim-dut-dtheta1-deg 0.55 --sim-dut-dtheta2-deg -0.22 --sim-dut-scale 0.0015 --out " +
                                    (scratch_.path() / "knocked").string() + calib + " --junit " + (scratch_.path() / "knocked.xml").string(),
                                scratch_.path());
    EXPECT_EQ(knocked.exit_code, 1) << knocked.out << knocked.err;
    EXPECT_EQ(junit_schema_problems(scratch_.path() / "knocked.xml"), "");
    EXPECT_EQ(junit_xpath(scratch_.path() / "knocked.xml", "//testcase[@name='checkout_delta_dtheta1_deg']/failure/@type"), "FAIL");
    EXPECT_THAT(knocked.out, HasSubstr("NO-GO"));
    const nlohmann::json r = json_at(scratch_.path() / "knocked" / "record.json");
    EXPECT_EQ(r["outcome"], "FAIL");
    EXPECT_EQ(r["attempt"], 3);  // its third checkout: the retests of a unit are counted
    EXPECT_EQ(junit_xpath(scratch_.path() / "knocked.xml", "//property[@name='attempt']/@value"), "3");
    EXPECT_EQ(measurement(r, "checkout_delta_dtheta1_deg")["outcome"], "FAIL");
    EXPECT_NEAR(measurement(r, "checkout_delta_dtheta1_deg")["value"].get<double>(), 0.2, 0.01);
    // The record keeps the calibration it checked, by content and hash.
    const nlohmann::json used = json_at(scratch_.path() / "go" / "record.json")["calibration"];
    EXPECT_EQ(used["content"], json_at(fat_dir / "calib.json"));
    EXPECT_EQ(used["sha256"], output_of("sha256sum " + (fat_dir / "calib.json").string() + " | cut -c1-64 | tr -d '\\n'"));
    EXPECT_EQ(used["dut_serial"], "LDV-SIM-0001");
    EXPECT_TRUE(used["accepted_for_another_unit"].is_null());
  }
  {
    SCOPED_TRACE("a checkout of another unit's calibration, or of none");
    const std::string dut = " --sim-dut-dtheta1-deg 0.35 --sim-dut-dtheta2-deg -0.22 --sim-dut-scale 0.0015 --sim-dut-serial LDV-B";
    const std::string calib = " --calib " + (fat_dir / "calib.json").string() + " --db " + db().string();
    Result other = run_ldvrig("-q checkout --sim" + dut + " --out " + (scratch_.path() / "other").string() + calib, scratch_.path());
    EXPECT_EQ(other.exit_code, 2) << other.out << other.err;
    EXPECT_THAT(other.err, HasSubstr((fat_dir / "calib.json").string() + " is the calibration of LDV-SIM-0001, and the LDV under test "
                                     "is LDV-B"));
    EXPECT_THAT(other.err, HasSubstr("--accept-calibration-of LDV-SIM-0001 --reason TEXT"));
    EXPECT_FALSE(std::filesystem::exists(scratch_.path() / "other"));  // refused before the run began: no record, no row
    nlohmann::json unnamed = json_at(fat_dir / "calib.json");
    unnamed["provenance"].erase("dut_serial");
    const auto unnamed_file = scratch_.path() / "unnamed.json";
    std::ofstream(unnamed_file) << unnamed.dump(2);
    Result none = run_ldvrig("-q checkout --sim --calib " + unnamed_file.string() + " --out " + (scratch_.path() / "unnamed").string() +
                                 " --db " + db().string(),
                             scratch_.path());
    EXPECT_EQ(none.exit_code, 2) << none.out << none.err;
    EXPECT_THAT(none.err, HasSubstr("names no LDV (no provenance.dut_serial), and the LDV under test is LDV-SIM-0001"));
    EXPECT_THAT(none.err, HasSubstr("--accept-calibration-of none --reason TEXT"));
    Result wrong = run_ldvrig("-q checkout --sim" + dut + " --accept-calibration-of LDV-C --reason twin --out " +
                                  (scratch_.path() / "wrong").string() + calib,
                              scratch_.path());
    EXPECT_EQ(wrong.exit_code, 2);
    EXPECT_THAT(wrong.err, HasSubstr("--accept-calibration-of LDV-C: " + (fat_dir / "calib.json").string() +
                                     " is the calibration of LDV-SIM-0001 (accept it as --accept-calibration-of LDV-SIM-0001)"));
    // Accepted by name, with a reason: the run goes ahead, and the record and the report say so.
    const auto accepted_dir = scratch_.path() / "accepted";
    Result accepted = run_ldvrig("-q checkout --sim" + dut + " --accept-calibration-of LDV-SIM-0001 --reason 'own calib.json lost; "
                                 "<b>twin</b> unit' --out " + accepted_dir.string() + calib,
                                 scratch_.path());
    EXPECT_EQ(accepted.exit_code, 0) << accepted.out << accepted.err;
    const nlohmann::json used = json_at(accepted_dir / "record.json")["calibration"];
    EXPECT_EQ(used["accepted_for_another_unit"]["calibration_of"], "LDV-SIM-0001");
    EXPECT_EQ(used["accepted_for_another_unit"]["reason"], "own calib.json lost; <b>twin</b> unit");
    EXPECT_THAT(slurp(accepted_dir / "report.html"),
                HasSubstr("The calibration of LDV-SIM-0001 was checked on LDV LDV-B (--accept-calibration-of), because: own "
                          "calib.json lost; &lt;b&gt;twin&lt;/b&gt; unit"));
    Result rows = run_ldvrig("results list --json --serial LDV-B --db " + db().string(), scratch_.path());
    EXPECT_EQ(nlohmann::json::parse(rows.out).size(), 1u);  // only the accepted one began
  }
  {
    SCOPED_TRACE("the record's captures: sized and hashed whole, and verified");
    const nlohmann::json r = record();
    for (const auto& c : r["captures"]) {
      const auto file = fat_dir / c["file"].get<std::string>();
      EXPECT_EQ(std::filesystem::file_size(file), c["bytes"].get<std::uint64_t>()) << file;
    }
    Result v = run_ldvrig("results verify " + r["id"].get<std::string>() + " --db " + db().string(), scratch_.path());
    EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
    EXPECT_THAT(v.out, HasSubstr("2 of 2 captures match the record"));
    // One byte changed in a capture (same size): verify fails naming it.
    const auto frames = fat_dir / r["captures"][0]["file"].get<std::string>();
    std::string bytes = slurp(frames);
    bytes[bytes.size() / 2] = bytes[bytes.size() / 2] == '1' ? '2' : '1';
    std::ofstream(frames, std::ios::binary) << bytes;
    v = run_ldvrig("results verify --record " + (fat_dir / "record.json").string(), scratch_.path());
    EXPECT_EQ(v.exit_code, 1) << v.out << v.err;
    EXPECT_THAT(v.out, HasSubstr("DIFFER " + r["captures"][0]["file"].get<std::string>() + ": its SHA-256 is "));
    EXPECT_THAT(v.out, HasSubstr("1 of 2 captures match the record"));
  }
  {
    SCOPED_TRACE("the run's folder holding another run's record");
    const std::string fat_id = record()["id"], other_id = json_at(scratch_.path() / "knocked" / "record.json")["id"];
    std::filesystem::copy_file(scratch_.path() / "knocked" / "record.json", fat_dir / "record.json",
                               std::filesystem::copy_options::overwrite_existing);
    Result v = run_ldvrig("results verify " + fat_id + " --db " + db().string(), scratch_.path());
    EXPECT_EQ(v.exit_code, 1) << v.out << v.err;
    EXPECT_THAT(v.out, HasSubstr((fat_dir / "record.json").string() + " is the record of run " + other_id + ", not of run " + fat_id));
    EXPECT_THAT(v.out, ::testing::Not(HasSubstr("captures match")));
  }
}

// A run writes only into a new or empty folder: one that holds anything (another run's record and
// calibration above all) is refused before the database, the LDV or the bench is touched.
TEST_F(Procedures, ARunWritesOnlyIntoANewOrEmptyFolder) {
  const auto used = scratch_.path() / "used";
  std::filesystem::create_directories(used);
  std::ofstream(used / "record.json") << R"({"id": "fat-LDV-A-01"})";
  std::ofstream(used / "calib.json") << R"({"dtheta1_deg": 0.1})";
  for (const std::string& procedure : std::vector<std::string>{"fat", "checkout --calib " + (used / "calib.json").string()}) {
    SCOPED_TRACE(procedure);
    const Result r = run_ldvrig("-q " + procedure + " --sim --out " + used.string() + " --db " + db().string(), scratch_.path());
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_THAT(r.err, HasSubstr("--out " + used.string() + ": not empty (it holds run fat-LDV-A-01; 2 entries: calib.json, "
                                 "record.json): a run writes only into a new or empty folder"));
  }
  EXPECT_EQ(slurp(used / "record.json"), R"({"id": "fat-LDV-A-01"})");
  EXPECT_FALSE(std::filesystem::exists(db()));
  const auto stray = scratch_.path() / "stray";
  std::filesystem::create_directories(stray);
  std::ofstream(stray / "notes.txt") << "bench 3\n";
  Result r = run_ldvrig("-q fat --sim --out " + stray.string() + " --db " + db().string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--out " + stray.string() + ": not empty (1 entry: notes.txt)"));
  r = run_ldvrig("-q fat --sim --out " + (stray / "notes.txt").string() + " --db " + db().string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--out " + (stray / "notes.txt").string() + ": is not a folder"));
}

TEST_F(Procedures, ADutBeyondItsDthetaLimitFailsAndTheMeasurementIsNamed) {
  std::filesystem::create_directories(scratch_.path() / "bad");  // an empty folder is a fresh one
  const Result r = run_ldvrig("-q fat --sim --sim-dut-dtheta1-deg 1.4 --plan " + kQuickPlan + " --out " + (scratch_.path() / "bad").string() +
                                  " --db " + db().string() + " --operator '<op & \"1\">' --junit " + (scratch_.path() / "bad.xml").string(),
                              scratch_.path());
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  const auto junit = scratch_.path() / "bad.xml";
  EXPECT_EQ(junit_schema_problems(junit), "");
  EXPECT_EQ(junit_xpath(junit, "//testcase[@name='dtheta1_deg']/failure/@type"), "FAIL");
  EXPECT_THAT(junit_xpath(junit, "//testcase[@name='dtheta1_deg']/failure/@message"), ::testing::ContainsRegex("dtheta1_deg = 1\\.[34][0-9]* deg, outside its limits \\[-1, 1\\] deg"));
  EXPECT_EQ(junit_xpath(junit, "//testcase[@name='calibration_file']/skipped/@message"), "the DUT failed: no calibration file is issued");
  EXPECT_EQ(junit_xpath(junit, "//property[@name='operator']/@value"), "<op & \"1\">");
  EXPECT_THAT(r.out, HasSubstr("FAT: FAIL"));
  const nlohmann::json rec = json_at(scratch_.path() / "bad" / "record.json");
  EXPECT_EQ(rec["outcome"], "FAIL");
  EXPECT_EQ(measurement(rec, "dtheta1_deg")["outcome"], "FAIL");
  EXPECT_NEAR(measurement(rec, "dtheta1_deg")["value"].get<double>(), 1.4, 0.01);
  EXPECT_FALSE(std::filesystem::exists(scratch_.path() / "bad" / "calib.json"));  // no calibration for a failed DUT
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("calib:")));
  EXPECT_THAT(r.out, ::testing::ContainsRegex("dtheta1_deg +1\\.[34][0-9]* +deg +-1 +1 +FAIL"));
}

TEST_F(Procedures, AStageFaultMidRunEndsAsErrorWithTheBeltStoppedAndTheFinishedPhasesKept) {
  const auto config = scratch_.path() / "faulty.toml";
  std::ofstream(config) << "[[stage.faults]]\nkind = \"axis_alarm\"\naxis = \"tilt\"\nafter_s = 6.0\n";
  const auto out = scratch_.path() / "fault";
  const Result r = run_ldvrig("-q fat --sim --sim-config " + config.string() + " --plan " + kQuickPlan + " --out " + out.string() +
                                  " --db " + db().string() + " --junit " + (out / "junit.xml").string(),
                              scratch_.path());
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("FAT: ERROR"));
  EXPECT_EQ(junit_schema_problems(out / "junit.xml"), "");
  EXPECT_EQ(junit_xpath(out / "junit.xml", "//testcase[@name='outcome']/error/@type"), "ERROR");
  EXPECT_THAT(junit_xpath(out / "junit.xml", "//testcase[@name!='outcome']/error/@message"), HasSubstr("drive alarm"));
  const nlohmann::json rec = json_at(out / "record.json");
  EXPECT_EQ(rec["outcome"], "ERROR");
  EXPECT_THAT(rec["ended_because"].get<std::string>(), HasSubstr("drive alarm"));
  EXPECT_LT(std::abs(rec["bench_at_end"]["belt_mps"].get<double>()), 0.005);
  EXPECT_EQ(rec["bench_at_end"]["tilt_velocity_rad_s"].get<double>(), 0.0);
  // The database holds every phase that finished, and the one that erred.
  Result show = run_ldvrig("results show " + rec["id"].get<std::string>() + " --json --db " + db().string(), scratch_.path());
  const nlohmann::json phases = nlohmann::json::parse(show.out)["phases"];
  ASSERT_GE(phases.size(), 2u);
  EXPECT_EQ(phases[0]["outcome"], "PASS");
  EXPECT_EQ(phases.back()["outcome"], "ERROR");
  EXPECT_EQ(nlohmann::json::parse(show.out)["outcome"], "ERROR");
}

TEST_F(Procedures, SigintEndsTheRunAsAbortedWithTheBeltStoppedAndTheFinishedPhasesKept) {
  const auto out = scratch_.path() / "aborted";
  Spawned fat("-q fat --sim --plan " + kQuickPlan + " --out " + out.string() + " --db " + db().string() + " --junit " + (scratch_.path() / "aborted.xml").string(),
              scratch_.path());
  ASSERT_TRUE(eventually(
      [&] {
        if (!std::filesystem::exists(out / "record.json")) return false;
        try {
          return json_at(out / "record.json")["phases"].size() >= 4;  // in the middle of speed linearity
        } catch (const std::exception&) {
          return false;
        }
      },
      std::chrono::seconds(60)));
  kill(fat.pid, SIGINT);
  EXPECT_EQ(fat.wait_exit(), 3) << slurp(scratch_.path() / "bg-err.txt");
  const nlohmann::json rec = json_at(out / "record.json");
  EXPECT_EQ(rec["outcome"], "ABORTED");
  EXPECT_LT(std::abs(rec["bench_at_end"]["belt_mps"].get<double>()), 0.005);
  const auto junit = scratch_.path() / "aborted.xml";
  EXPECT_EQ(junit_schema_problems(junit), "");
  EXPECT_EQ(junit_xpath(junit, "//testcase[@name='outcome']/error/@type"), "ABORTED");
  EXPECT_EQ(junit_xpath(junit, "//testcase[@name!='outcome']/error/@type"), "ABORTED");  // the phase it interrupted
  Result list = run_ldvrig("results list --json --outcome ABORTED --db " + db().string(), scratch_.path());
  EXPECT_EQ(nlohmann::json::parse(list.out).size(), 1u);
}

TEST_F(Procedures, ARunPastItsTimeLimitEndsAsTimeoutWithTheBenchAtRest) {
  const auto out = scratch_.path() / "late";
  const Result r = run_ldvrig("-q fat --sim --plan " + kQuickPlan + " --time-limit-s 4 --out " + out.string() + " --db " + db().string() +
                                  " --junit " + (scratch_.path() / "late.xml").string(),
                              scratch_.path());
  EXPECT_EQ(junit_schema_problems(scratch_.path() / "late.xml"), "");
  EXPECT_EQ(junit_xpath(scratch_.path() / "late.xml", "//testcase[@name='outcome']/error/@type"), "TIMEOUT");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("FAT: TIMEOUT (the procedure ran past its time limit of 4 s"));
  const nlohmann::json rec = json_at(out / "record.json");
  EXPECT_EQ(rec["outcome"], "TIMEOUT");
  EXPECT_LT(std::abs(rec["bench_at_end"]["belt_mps"].get<double>()), 0.005);
}

namespace {

const std::string kCertificates =
    "[[certificates]]\ninstrument = \"tilt and rotation encoders\"\nid = \"CAL-2025-0142\"\ndue = 2025-11-30\n"
    "[[certificates]]\ninstrument = \"belt speed reference\"\nid = \"CAL-2026-0077\"\ndue = 2999-01-01\n";

// The bench's own calibration: a FAT on a station with an expired certificate ends before anything
// moves; with --allow-expired-station it runs, and its record and report say so.
TEST_F(Procedures, AnExpiredStationCertificateStopsTheFatUnlessAllowedAndThenTheRecordSaysSo) {
  const auto config = scratch_.path() / "bench.toml";
  std::ofstream(config) << kCertificates;
  const auto out = scratch_.path() / "fat";
  Result r = run_ldvrig("-q fat --sim --sim-config " + config.string() + " --out " + out.string() + " --db " + db().string(), scratch_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("certificates: expired on "));
  EXPECT_THAT(r.err, HasSubstr("tilt and rotation encoders (certificate CAL-2025-0142, due 2025-11-30)"));
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("CAL-2026-0077")));
  EXPECT_FALSE(std::filesystem::exists(out / "record.json"));
  r = run_ldvrig("-q fat --sim --allow-expired-station --time-limit-s 4 --sim-config " + config.string() + " --out " + out.string() +
                     " --db " + db().string(),
                 scratch_.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;  // TIMEOUT: the record is what this test reads
  const nlohmann::json certificates = json_at(out / "record.json")["station"]["configuration"]["certificates"];
  ASSERT_EQ(certificates.size(), 2u);
  EXPECT_EQ(certificates[0]["id"], "CAL-2025-0142");
  EXPECT_TRUE(certificates[0]["expired"].get<bool>());
  EXPECT_FALSE(certificates[1]["expired"].get<bool>());
  const std::string report = slurp(out / "report.html");
  EXPECT_THAT(report, HasSubstr("id=\"expired-certificates\""));
  EXPECT_THAT(report, HasSubstr("tilt and rotation encoders (certificate CAL-2025-0142, due 2025-11-30)"));
  EXPECT_THAT(report, ::testing::Not(HasSubstr("CAL-2026-0077, due")));
}

}  // namespace
