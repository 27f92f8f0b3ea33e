// JUnit files of records (rig/records/junit_of_record.hpp) as a CI server reads them: valid against
// the published schemas, each outcome where a CI server looks for it, and text that could break XML
// made safe.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "../nav/test_util.hpp"
#include "junit_check.hpp"
#include "ldvrig/rig/records/junit_of_record.hpp"

using namespace ldvrig::rig;
using ldvrig::test::junit_schema_problems;
using ldvrig::test::junit_xpath;
using nlohmann::json;
using ::testing::HasSubstr;

namespace {

json measurement(const std::string& name, const std::string& phase, json value, const std::string& outcome) {
  return {{"name", name}, {"phase", phase}, {"value", value}, {"unit", "deg"}, {"low", -1.0}, {"high", 1.0}, {"outcome", outcome}};
}

json phase(const std::string& name, const std::string& outcome, json measurements, json error = nullptr, double seconds = 2.5) {
  return {{"name", name}, {"outcome", outcome}, {"started", "2026-12-23T10:00:00Z"}, {"ended", "2026-12-23T10:00:02Z"},
          {"duration_s", seconds}, {"error", error}, {"measurements", measurements}, {"data", json::object()}};
}

json record(const std::string& outcome, json phases, const std::string& why = "") {
  json r{{"format", "ldvrig-test-record"}, {"id", "fat-LDV-0042-x"}, {"kind", "fat"}, {"outcome", outcome},
         {"dut", {{"serial", "LDV-0042"}}}, {"station", {{"id", "station-3"}}}, {"operator", "tester"},
         {"started", "2026-12-23T10:00:00Z"}, {"ended", "2026-12-23T10:01:00Z"}, {"duration_s", 60.25},
         {"software", {{"version", "0.1.0"}, {"commit", "abc"}, {"dirty", false}}}, {"phases", phases}, {"simulated", false}};
  if (!why.empty()) r["ended_because"] = why;
  return r;
}

class JUnit : public ::testing::Test {
 protected:
  // The record's JUnit file, after it validated.
  std::filesystem::path written(const json& rec) {
    const auto file = dir_.path() / ("junit-" + std::to_string(n_++) + ".xml");
    write_junit(file, junit_of_record(rec, {}));
    EXPECT_EQ(junit_schema_problems(file), "") << ldvrig::test::output_of("cat " + file.string());
    return file;
  }
  ldvrig::test::TempDir dir_;
  int n_ = 0;
};

}  // namespace

TEST_F(JUnit, APassingRunIsASuiteOfPassingMeasurementsWithItsPhasesTimes) {
  const auto f = written(record("PASS", json::array({phase("bench_fit", "PASS", json::array({measurement("dtheta1_deg", "bench_fit", 0.3, "PASS"),
                                                                                             measurement("scale", "bench_fit", 0.9, "MARGINAL")}),
                                                             nullptr, 4.125)})));
  EXPECT_EQ(junit_xpath(f, "/testsuite/@name"), "fat LDV-0042");
  EXPECT_EQ(junit_xpath(f, "/testsuite/@hostname"), "station-3");
  EXPECT_EQ(junit_xpath(f, "/testsuite/@timestamp"), "2026-12-23T10:00:00");
  EXPECT_EQ(junit_xpath(f, "/testsuite/@time"), "60.250");
  EXPECT_EQ(junit_xpath(f, "/testsuite/@tests"), "3");  // two measurements and the verdict
  EXPECT_EQ(junit_xpath(f, "/testsuite/@failures"), "0");
  EXPECT_EQ(junit_xpath(f, "//testcase[@name='dtheta1_deg']/@classname"), "fat.bench_fit");
  EXPECT_EQ(junit_xpath(f, "//testcase[@name='dtheta1_deg']/@time"), "4.125");
  EXPECT_EQ(junit_xpath(f, "count(//testcase[@name='scale']/*)"), "0");  // MARGINAL passes...
  EXPECT_THAT(junit_xpath(f, "/testsuite/system-out"), HasSubstr("MARGINAL: scale = 0.9 deg"));  // ...and is named
}

TEST_F(JUnit, AFailedMeasurementIsAFailureWithItsValueUnitAndLimitsAndSoIsTheVerdict) {
  const auto f = written(record("FAIL", json::array({phase("bench_fit", "FAIL", json::array({measurement("dtheta1_deg", "bench_fit", 1.4, "FAIL"),
                                                                                             measurement("dtheta2_deg", "bench_fit", 0.2, "PASS")})),
                                                     phase("calibration_file", "SKIP", json::array(), "the DUT failed: no calibration file is issued", 0.0)})));
  EXPECT_EQ(junit_xpath(f, "//testcase[@name='dtheta1_deg']/failure/@type"), "FAIL");
  EXPECT_EQ(junit_xpath(f, "//testcase[@name='dtheta1_deg']/failure/@message"), "dtheta1_deg = 1.4 deg, outside its limits [-1, 1] deg");
  EXPECT_EQ(junit_xpath(f, "count(//testcase[@name='dtheta2_deg']/*)"), "0");
  EXPECT_EQ(junit_xpath(f, "//testcase[@name='calibration_file']/skipped/@message"), "the DUT failed: no calibration file is issued");
  EXPECT_EQ(junit_xpath(f, "//testcase[@name='outcome']/failure/@message"), "FAIL: bench_fit dtheta1_deg");
  EXPECT_EQ(junit_xpath(f, "/testsuite/@failures"), "2");
  EXPECT_EQ(junit_xpath(f, "/testsuite/@skipped"), "1");
  EXPECT_EQ(junit_xpath(f, "/testsuite/@errors"), "0");
}

TEST_F(JUnit, AnUnsetMeasurementFails) {
  const auto f = written(record("FAIL", json::array({phase("never_measured", "FAIL", json::array({measurement("ldv_latency_ms", "never_measured", nullptr, "UNSET")}))})));
  EXPECT_EQ(junit_xpath(f, "//testcase[@name='ldv_latency_ms']/failure/@type"), "UNSET");
  EXPECT_THAT(junit_xpath(f, "//testcase[@name='ldv_latency_ms']/failure/@message"), HasSubstr("never measured"));
}

TEST_F(JUnit, AnErrorAndAnAbortAreErrorsOfTheirTypeWithWhyAndTheMeasurementsTakenBeforeThemKept) {
  const auto error = written(record("ERROR", json::array({phase("zero_speed", "PASS", json::array({measurement("zero_speed_v1_mps", "zero_speed", 0.0, "PASS")})),
                                                          phase("tilt_sweep", "ERROR", json::array(), "tilt: drive alarm 0x0010")}),
                                    "tilt: drive alarm 0x0010"));
  EXPECT_EQ(junit_xpath(error, "//testcase[@classname='fat.tilt_sweep']/error/@type"), "ERROR");
  EXPECT_EQ(junit_xpath(error, "//testcase[@classname='fat.tilt_sweep']/error/@message"), "tilt: drive alarm 0x0010");
  EXPECT_EQ(junit_xpath(error, "//testcase[@name='outcome']/error/@type"), "ERROR");
  EXPECT_EQ(junit_xpath(error, "count(//testcase[@name='zero_speed_v1_mps']/*)"), "0");
  EXPECT_EQ(junit_xpath(error, "/testsuite/@errors"), "2");

  const auto aborted = written(record("ABORTED", json::array({phase("speed_linearity", "ERROR", json::array({measurement("linearity_error_pct", "speed_linearity", 0.1, "PASS")}),
                                                                    "interrupted by SIGINT")}),
                                      "interrupted by SIGINT"));
  EXPECT_EQ(junit_xpath(aborted, "//testcase[@name='speed_linearity']/error/@type"), "ABORTED");
  EXPECT_EQ(junit_xpath(aborted, "//testcase[@name='outcome']/error/@type"), "ABORTED");
  EXPECT_EQ(junit_xpath(aborted, "//testcase[@name='outcome']/error/@message"), "interrupted by SIGINT");
  EXPECT_EQ(junit_xpath(aborted, "count(//testcase[@name='linearity_error_pct']/*)"), "0");

  const auto timeout = written(record("TIMEOUT", json::array(), "the procedure ran past its time limit of 4 s"));
  EXPECT_EQ(junit_xpath(timeout, "//testcase[@name='outcome']/error/@type"), "TIMEOUT");
}

TEST_F(JUnit, ARecordOfARunThatNeverEndedIsAnError) {
  json r = record("", json::array());
  r["outcome"] = nullptr;
  r["ended"] = nullptr;
  r.erase("duration_s");
  const auto f = written(r);
  EXPECT_THAT(junit_xpath(f, "//testcase[@name='outcome']/error/@message"), HasSubstr("did not finish"));
  EXPECT_EQ(junit_xpath(f, "/testsuite/@time"), "0.000");
}

TEST_F(JUnit, MarkupControlCharactersAndBytesThatAreNotUtf8InASerialOrOperatorAreMadeSafe) {
  json r = record("PASS", json::array());
  r["dut"]["serial"] = "LDV<&>\"'\x01\x1f\tX";
  r["operator"] = std::string("o\xff\xfep\r\nq");
  const auto f = written(r);  // valid XML against both schemas
  EXPECT_EQ(junit_xpath(f, "/testsuite/@name"), "fat LDV<&>\"'\\x01\\x1F\tX");
  EXPECT_EQ(junit_xpath(f, "//property[@name='dut_serial']/@value"), "LDV<&>\"'\\x01\\x1F\tX");
  EXPECT_EQ(junit_xpath(f, "//property[@name='operator']/@value"), "o\xEF\xBF\xBD\xEF\xBF\xBDp\r\nq");
}

TEST_F(JUnit, AWorkThatEndedBeforeJudgingIsOneErrorThatSaysWhy) {
  const auto f = dir_.path() / "early.xml";
  write_junit(f, junit_of_error("fat (no LDV opened)", "", "fat", "ERROR", "the bench is controlled by another session"));
  EXPECT_EQ(junit_schema_problems(f), "");
  EXPECT_EQ(junit_xpath(f, "/testsuite/@hostname"), "localhost");
  EXPECT_EQ(junit_xpath(f, "//testcase/error/@message"), "the bench is controlled by another session");
}

TEST_F(JUnit, TheSchemaCheckBitesOnAFileThatBreaksIt) {
  const auto f = dir_.path() / "broken.xml";
  write_junit(f, junit_of_record(record("PASS", json::array()), {}));
  std::string xml = ldvrig::test::output_of("cat " + f.string());
  xml.replace(xml.find(" hostname="), 1, " x");  // "xhostname": the required attribute is gone
  std::ofstream(f) << xml;
  EXPECT_THAT(junit_schema_problems(f), HasSubstr("windyroad-JUnit.xsd"));
}
