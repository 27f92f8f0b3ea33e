// The fleet report as a quality engineer opens it: made by ldvrig results report from a fleet's
// database, loaded in headless Chromium over its DevTools protocol (tests/browser/page_check.py).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli_helpers.hpp"
#include "command_output.hpp"

namespace ldvrig::test {
namespace {

using ::testing::HasSubstr;

TEST(FleetReportPage, OpensInChromiumWithNoConsoleErrorAndNamesTheDriftingStation) {
  const auto dir = std::filesystem::temp_directory_path() / ("ldvrig-fleet-page-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto db = dir / "fleet.db", page = dir / "fleet.html";
  ASSERT_EQ(std::system((std::string(LDVRIG_MAKE_FLEET) + " " + db.string() + " --stations 4 --runs 60 --drifting 2").c_str()), 0);
  const Result stats = run_ldvrig("results stats --db " + db.string(), dir);
  ASSERT_EQ(stats.exit_code, 0) << stats.err;
  EXPECT_THAT(stats.out, HasSubstr("240 finished runs in " + db.string()));
  EXPECT_THAT(stats.out, ::testing::ContainsRegex("dtheta1_deg +deg +240 .* ldv-acceptance 1.0 \\(sha256 b{12}\\) \\(240\\)"));
  EXPECT_THAT(stats.out, ::testing::ContainsRegex("station +ST-03 +fat +60 +0 +[0-9]+ +[0-9.]+ % +100.0 % +[0-9.]+ %"));
  EXPECT_THAT(stats.out, HasSubstr("runs did not pass"));
  const Result made = run_ldvrig("results report --db " + db.string() + " --out " + page.string(), dir);
  ASSERT_EQ(made.exit_code, 0) << made.err;
  EXPECT_THAT(made.out, HasSubstr("(240 runs, 4 stations)"));
  const std::string out = output_of(std::string(LDVRIG_PAGE_CHECK) + " file://" + page.string() +
                                    " --eval \"document.querySelectorAll('svg.chart').length\""
                                    " --eval \"document.getElementById('stands-apart').innerText\""
                                    " --eval \"document.querySelectorAll('#yields tr').length\""
                                    " --eval \"document.querySelector('#yields tr').innerText\""
                                    " --eval \"document.querySelectorAll('section.measurement').length\""
                                    " --eval \"document.documentElement.scrollWidth <= 1280\"");
  const nlohmann::json r = nlohmann::json::parse(out.substr(out.find('{')), nullptr, false);
  ASSERT_FALSE(r.is_discarded()) << out;
  EXPECT_EQ(r["console"], nlohmann::json::array()) << out;
  EXPECT_EQ(r["exceptions"], nlohmann::json::array()) << out;
  EXPECT_EQ(r["failed_requests"], nlohmann::json::array()) << out;
  const nlohmann::json& v = r["values"];
  // Seven key measurements, each an individuals chart and a histogram, and the yield over time.
  EXPECT_EQ(v["document.querySelectorAll('section.measurement').length"], 7) << out;
  EXPECT_EQ(v["document.querySelectorAll('svg.chart').length"], 15) << out;
  EXPECT_THAT(v["document.getElementById('stands-apart').innerText"].get<std::string>(),
              ::testing::MatchesRegex("Station ST-03 (drifts|is offset) in dtheta1_deg.*"));
  EXPECT_THAT(v["document.getElementById('stands-apart').innerText"].get<std::string>(), ::testing::Not(HasSubstr("ST-01")));
  // all, four stations, one plan, one limits version, each with a header: 1 + 7 rows.
  EXPECT_EQ(v["document.querySelectorAll('#yields tr').length"], 8) << out;
  for (const char* column : {"aborted", "first-pass yield", "final yield", "retest rate"})
    EXPECT_THAT(v["document.querySelector('#yields tr').innerText"].get<std::string>(), HasSubstr(column)) << out;
  EXPECT_EQ(v["document.documentElement.scrollWidth <= 1280"], true) << out;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ldvrig::test
