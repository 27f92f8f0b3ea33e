// The station server's API as another tool drives it (docs/station-ui.md, "The API"): the real
// `ldvrig serve --sim` over HTTP on loopback, every endpoint, the one-run rule, bad input, the
// Origin and token rules, the runs folder, abort and SIGTERM, and many clients on the event stream.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <fstream>
#include <future>
#include <set>
#include <thread>

#include "../rig/junit_check.hpp"
#include "served_station.hpp"

namespace ldvrig::test {
namespace {

using ::testing::HasSubstr;

const std::string kQuickPlan = std::string(LDVRIG_TEST_PLANS_DIR) + "/fat-quick.toml";

class StationApi : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("ldvrig-station-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" + std::to_string(getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }
  // Aborts the run over the API and follows its events to its end, which must be ABORTED.
  static std::vector<StreamEvent> aborted(const ServedStation& station, const std::string& id,
                                          std::future<std::vector<StreamEvent>>& followed) {
    const httplib::Result answer = station.post("/api/runs/" + id + "/abort", "{}");
    EXPECT_TRUE(answer && answer->status == 202) << (answer ? answer->body : "no answer");
    std::vector<StreamEvent> events = followed.get();
    EXPECT_TRUE(!events.empty() && events.back().type == "run_ended" && events.back().data["outcome"] == "ABORTED")
        << (events.empty() ? "no events" : events.back().data.dump());
    return events;
  }
  std::string sim_args(const std::string& more = "") const {
    return "--sim --listen 127.0.0.1:0 --runs-dir " + (dir_ / "runs").string() + " --db " + (dir_ / "results.db").string() +
           " --fat-plan " + kQuickPlan + " " + more;
  }
  static std::string start_body(const std::string& procedure = "fat", const std::string& serial = "LDV-SIM-0001") {
    return nlohmann::json{{"procedure", procedure}, {"serial", serial}, {"operator", "Ann Operator"}}.dump();
  }
  std::filesystem::path dir_;
};

nlohmann::json body_of(const httplib::Result& r) { return r ? nlohmann::json::parse(r->body, nullptr, false) : nlohmann::json(); }

// The rows of the table in docs/station-ui.md whose header row begins with `header`, as cells.
std::vector<std::vector<std::string>> doc_table(const std::string& header) {
  std::ifstream in(std::string(LDVRIG_DOCS_DIR) + "/station-ui.md");
  std::vector<std::vector<std::string>> rows;
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(header, 0) == 0) {
      inside = true;
      continue;
    }
    if (!inside) continue;
    if (line.rfind("|", 0) != 0) break;
    if (line.rfind("|---", 0) == 0) continue;
    std::vector<std::string> cells;
    std::stringstream parts(line.substr(1));
    for (std::string cell; std::getline(parts, cell, '|');) cells.push_back(cell.substr(cell.find_first_not_of(' '), cell.find_last_not_of(' ') - cell.find_first_not_of(' ') + 1));
    rows.push_back(cells);
  }
  return rows;
}

// Types in the order they came, each phase once.
std::vector<std::string> types_of(const std::vector<StreamEvent>& events) {
  std::vector<std::string> t;
  for (const StreamEvent& e : events) t.push_back(e.type);
  return t;
}

TEST_F(StationApi, AFatAndThenACheckoutStartedOverTheApiRunToPassAndEveryEndpointSaysSo) {
  ServedStation station(dir_, sim_args());
  ASSERT_GT(station.port, 0) << slurp(dir_ / "bg-err.txt");
  EXPECT_EQ(body_of(station.get("/api/runs")), nlohmann::json::array());  // nothing run yet

  auto followed = follow_events_from_now(station.port, "run_ended");  // connected before the run starts
  const httplib::Result started = station.post("/api/runs", start_body());
  ASSERT_TRUE(started);
  ASSERT_EQ(started->status, 202) << started->body;
  const std::string id = body_of(started)["id"];
  EXPECT_THAT(id, ::testing::StartsWith("fat-LDV-SIM-0001-"));

  // One run per station: a second start is refused, naming the run in progress.
  const httplib::Result second = station.post("/api/runs", start_body("checkout"));
  ASSERT_TRUE(second);
  EXPECT_EQ(second->status, 409);
  EXPECT_EQ(body_of(second)["run"], id);
  // The record as it stands: no outcome yet.
  ASSERT_TRUE(eventually([&] { return station.get("/api/runs/" + id)->status == 200; }));
  EXPECT_TRUE(body_of(station.get("/api/runs/" + id))["outcome"].is_null());
  // While the run holds the bench, the station's check is not run (it would read the bench).
  EXPECT_TRUE(body_of(station.get("/api/station"))["check"].is_null());
  EXPECT_TRUE(body_of(station.get("/api/station"))["interlocks"].is_null());  // the run's own monitor watches them
  EXPECT_EQ(body_of(station.get("/api/interlocks"))["running"], true);

  const std::vector<StreamEvent> events = followed.get();
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.front().type, "state");
  ASSERT_EQ(events.back().type, "run_ended") << nlohmann::json(types_of(events)).dump();
  EXPECT_EQ(events.back().data["outcome"], "PASS") << events.back().data.dump();
  EXPECT_EQ(events.back().data["id"], id);
  EXPECT_EQ(events.back().data["failed"], nlohmann::json::array());
  EXPECT_LT(std::abs(events.back().data["bench_at_end"]["belt_mps"].get<double>()), 0.005);
  // Every phase of the record began and ended on the stream, in order, each measurement with its outcome.
  const nlohmann::json record = body_of(station.get("/api/runs/" + id));
  EXPECT_EQ(record["outcome"], "PASS");
  std::vector<std::string> began, ended, measured;
  std::uint64_t last_seq = 0;
  bool progress_with_eta = false;
  for (const StreamEvent& e : events) {
    if (e.type == "phase_started") began.push_back(e.data["name"]);
    if (e.type == "phase_ended") ended.push_back(e.data["name"]);
    if (e.type == "measurement") {
      measured.push_back(e.data["name"]);
      EXPECT_TRUE(e.data["outcome"] == "PASS" || e.data["outcome"] == "MARGINAL") << e.data.dump();
    }
    if (e.type == "progress" && e.data["remaining_s"].is_number() && e.data["elapsed_s"].get<double>() > 0) progress_with_eta = true;
    if (e.type != "state") {
      EXPECT_GT(e.data["seq"].get<std::uint64_t>(), last_seq);  // numbered, none twice
      last_seq = e.data["seq"];
    }
  }
  std::vector<std::string> phases, measurements;
  for (const auto& p : record["phases"]) phases.push_back(p["name"]);
  for (const auto& m : record["measurements"]) measurements.push_back(m["name"]);
  EXPECT_EQ(began, phases);
  EXPECT_EQ(ended, phases);
  EXPECT_EQ(measured, measurements);
  EXPECT_TRUE(progress_with_eta);
  // The progress is the share of the FAT's expected time done: it only grows, and stays below 1
  // until the end (that it counted every step it planned, the FAT checks itself: a run that counted
  // another number ends ERROR).
  std::vector<double> fractions;
  for (const StreamEvent& e : events)
    if (e.type == "progress") fractions.push_back(e.data["fraction"]);
  ASSERT_GE(fractions.size(), 5u);
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end())) << nlohmann::json(fractions).dump();
  EXPECT_GT(fractions[fractions.size() - 2], 0.5);

  // The results database's list, newest first, with the report's address.
  const nlohmann::json runs = body_of(station.get("/api/runs?serial=LDV-SIM-0001&limit=5"));
  ASSERT_EQ(runs.size(), 1u) << runs.dump();
  EXPECT_EQ(runs[0]["id"], id);
  EXPECT_EQ(runs[0]["outcome"], "PASS");
  EXPECT_EQ(runs[0]["report"], "/runs/" + id + "/report.html");
  EXPECT_EQ(body_of(station.get("/api/runs?serial=OTHER")), nlohmann::json::array());
  // The run's files.
  const httplib::Result report = station.get("/runs/" + id + "/report.html");
  ASSERT_TRUE(report);
  EXPECT_EQ(report->status, 200);
  EXPECT_EQ(report->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(report->body.find("fat of LDV LDV-SIM-0001"), std::string::npos);
  // Its JUnit file beside the record, for a CI job that drives the station over the API.
  EXPECT_EQ(ldvrig::test::junit_schema_problems(dir_ / "runs" / id / "junit.xml"), "");
  EXPECT_EQ(ldvrig::test::junit_xpath(dir_ / "runs" / id / "junit.xml", "/testsuite/@failures"), "0");
  const httplib::Result junit = station.get("/runs/" + id + "/junit.xml");
  ASSERT_TRUE(junit);
  EXPECT_EQ(junit->status, 200);
  const httplib::Result calib = station.get("/runs/" + id + "/calib.json");
  ASSERT_TRUE(calib);
  EXPECT_EQ(calib->status, 200);
  EXPECT_EQ(body_of(calib)["provenance"]["run_id"], id);
  const httplib::Result frames = station.get("/runs/" + id + "/" + record["captures"][0]["file"].get<std::string>());
  ASSERT_TRUE(frames);
  EXPECT_EQ(frames->status, 200);
  EXPECT_EQ(frames->body.size(), record["captures"][0]["bytes"].get<std::size_t>());
  // The station: its identity, its check (the run has ended), the LDV connected.
  const nlohmann::json s = body_of(station.get("/api/station"));
  EXPECT_EQ(s["id"], "sim");
  EXPECT_EQ(s["simulated"], true);
  EXPECT_EQ(s["operator_idle_s"], 1800.0);  // the default 30 minutes, for the page
  EXPECT_EQ(s["check"]["usable"], true) << s.dump();
  ASSERT_EQ(s["ldvs"].size(), 1u) << s.dump();
  EXPECT_EQ(s["ldvs"][0]["serial"], "LDV-SIM-0001");
  // Asked again at once: the same check, older, not the bench read again.
  const nlohmann::json again = body_of(station.get("/api/station"));
  EXPECT_EQ(again["checked_at"], s["checked_at"]);
  EXPECT_GE(again["check_age_s"].get<double>(), s["check_age_s"].get<double>());
  std::this_thread::sleep_for(std::chrono::milliseconds(5500));
  const nlohmann::json later = body_of(station.get("/api/station"));
  EXPECT_NE(later["checked_at"], s["checked_at"]);  // past five seconds, a new one
  EXPECT_LT(later["check_age_s"].get<double>(), again["check_age_s"].get<double>() + 5.5);
  EXPECT_EQ(later["check"]["usable"], true);
  // The simulated bench's interlocks, read at each request (the check's are kept 5 s), all holding.
  EXPECT_EQ(later["interlocks"]["all_hold"], true);
  EXPECT_EQ(later["interlocks"]["inputs"].size(), 3u);
  EXPECT_EQ(body_of(station.get("/api/interlocks"))["interlocks"], later["interlocks"]);

  // The documentation's tables, held against the server: every route answers as the table says, and
  // the event stream's types are the table's.
  const auto routes = doc_table("| method | path |");
  ASSERT_EQ(routes.size(), 9u);
  for (const auto& row : routes) {
    std::string path = row[1];
    for (const auto& [word, value] : std::vector<std::pair<std::string, std::string>>{{"RUN", id}, {"FILE", "report.html"}})
      if (const std::size_t at = path.find(word); at != std::string::npos) path.replace(at, word.size(), value);
    if (path == "/api/events") {  // a stream: its first event is the state
      const std::vector<StreamEvent> first = follow_events(station.port, "state", 1);
      ASSERT_EQ(first.size(), 1u);
      EXPECT_EQ(first[0].type, "state");
      continue;
    }
    const httplib::Result r = row[0] == "GET" ? station.get(path) : station.post(path, "{}");
    ASSERT_TRUE(r) << path;
    const int expected = row[0] == "GET" ? 200 : path == "/api/runs" ? 400 : 409;  // POSTs: a body without a serial; a run that has ended
    EXPECT_EQ(r->status, expected) << row[0] << " " << path << " -> " << r->body.substr(0, 200);
    EXPECT_THAT(row[3], HasSubstr(std::to_string(expected))) << path;
  }
  std::set<std::string> documented, streamed;
  for (const auto& row : doc_table("| event | when |")) documented.insert(row[0]);
  for (const StreamEvent& e : events) streamed.insert(e.type);
  EXPECT_EQ(streamed, documented);

  // A checkout of another unit against this FAT's calibration is refused, naming both, before any run;
  // accepted by name and with a reason it would go ahead (here it cannot: no LDV-B on the bus).
  const httplib::Result other = station.post(
      "/api/runs", nlohmann::json{{"procedure", "checkout"}, {"serial", "LDV-B"}, {"operator", "Ann"}, {"calib", id}}.dump());
  ASSERT_TRUE(other);
  EXPECT_EQ(other->status, 400) << other->body;
  EXPECT_EQ(body_of(other)["field"], "calib");
  EXPECT_THAT(body_of(other)["error"].get<std::string>(), HasSubstr("is the calibration of LDV-SIM-0001, and the LDV under test is LDV-B"));
  EXPECT_EQ(body_of(station.get("/api/runs?serial=LDV-B")), nlohmann::json::array());

  // A checkout that names no calibration takes the serial's newest passing FAT's.
  auto checkout_events = follow_events_from_now(station.port, "run_ended");
  const httplib::Result checkout = station.post("/api/runs", start_body("checkout"));
  ASSERT_TRUE(checkout);
  ASSERT_EQ(checkout->status, 202) << checkout->body;
  const std::vector<StreamEvent> c = checkout_events.get();
  ASSERT_FALSE(c.empty());
  EXPECT_EQ(c.back().data["outcome"], "PASS") << c.back().data.dump();
  bool named_calib = false;
  for (const StreamEvent& e : c)
    if (e.type == "run_started") named_calib = e.data["calib"] == (dir_ / "runs" / id / "calib.json").string();
  EXPECT_TRUE(named_calib);
  EXPECT_EQ(body_of(station.get("/api/runs?limit=1")).size(), 1u);
  EXPECT_EQ(body_of(station.get("/api/runs?limit=1"))[0]["kind"], "checkout");
  EXPECT_EQ(station.stop(), 3);
}

TEST_F(StationApi, BadRequestsAreRefusedNamingTheFieldAndStartNothing) {
  ServedStation station(dir_, sim_args());
  ASSERT_GT(station.port, 0) << slurp(dir_ / "bg-err.txt");
  const std::vector<std::pair<std::string, std::string>> bad{  // body, the field named
      {R"({"procedure": "fat", "operator": "Ann"})", "serial"},
      {R"({"procedure": "fat", "serial": "LDV-SIM-0001-TOO-LONG", "operator": "Ann"})", "serial"},
      {R"({"procedure": "fat", "serial": "LDV SIM", "operator": "Ann"})", "serial"},
      {R"({"procedure": "fat", "serial": 17, "operator": "Ann"})", "serial"},
      {R"({"procedure": "fat", "serial": "LDV-SIM-0001", "operator": ""})", "operator"},
      {R"({"procedure": "fat", "serial": "LDV-SIM-0001", "operator": "Ann\u0007"})", "operator"},
      {R"({"procedure": "fatt", "serial": "LDV-SIM-0001", "operator": "Ann"})", "procedure"},
      {R"({"procedure": "fat", "seriall": "LDV-SIM-0001", "operator": "Ann"})", "seriall"},
      {R"({"procedure": "fat", "serial": "LDV-SIM-0001", "operator": "Ann", "calib": "x.json"})", "calib"},
      {R"({"procedure": "checkout", "serial": "LDV-SIM-0001", "operator": "Ann", "calib": "/nonexistent/calib.json"})", "calib"},
      {R"({"procedure": "checkout", "serial": "LDV-SIM-0001", "operator": "Ann"})", "calib"},  // no FAT of it yet
      {R"({"procedure": "fat", "serial": "LDV-SIM-0001", "operator": "Ann", "accept_calibration_of": "LDV-A", "reason": "twin"})",
       "accept_calibration_of"},
      {R"({"procedure": "checkout", "serial": "LDV-SIM-0001", "operator": "Ann", "accept_calibration_of": "LDV A", "reason": "x"})",
       "accept_calibration_of"},
      {R"({"procedure": "checkout", "serial": "LDV-SIM-0001", "operator": "Ann", "accept_calibration_of": "LDV-A"})", "reason"},
      {R"({"procedure": "checkout", "serial": "LDV-SIM-0001", "operator": "Ann", "reason": "twin"})", "reason"},
      {R"([1, 2])", ""},
      {R"({"procedure": )", ""},
  };
  for (const auto& [body, field] : bad) {
    const httplib::Result r = station.post("/api/runs", body);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << body << " -> " << r->body;
    const nlohmann::json j = body_of(r);
    EXPECT_EQ(j.value("field", ""), field) << body << " -> " << r->body;
    EXPECT_FALSE(j.value("error", "").empty()) << body;
  }
  EXPECT_THAT(body_of(station.post("/api/runs", bad[7].first))["error"].get<std::string>(), HasSubstr("did you mean serial?"));
  for (const std::string query : {"limit=0", "limit=abc", "limit=1001", "serail=LDV", "serial=LDV%20SIM"}) {
    const httplib::Result r = station.get("/api/runs?" + query);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << query << " -> " << r->body;
  }
  EXPECT_THAT(body_of(station.get("/api/runs?serail=LDV"))["error"].get<std::string>(), HasSubstr("did you mean serial?"));
  EXPECT_EQ(station.get("/api/nothing")->status, 404);
  EXPECT_EQ(station.get("/api/runs/no-such-run")->status, 404);
  EXPECT_EQ(station.post("/api/runs/no-such-run/abort", "{}")->status, 404);
  EXPECT_EQ(body_of(station.get("/api/runs")), nlohmann::json::array());  // nothing started
  EXPECT_FALSE(std::filesystem::exists(dir_ / "runs") && !std::filesystem::is_empty(dir_ / "runs"));
  EXPECT_EQ(station.stop(), 3);
}

TEST_F(StationApi, AnotherOriginOrAForeignHostNameCannotChangeTheStation) {
  ServedStation station(dir_, sim_args());
  ASSERT_GT(station.port, 0) << slurp(dir_ / "bg-err.txt");
  httplib::Client c = station.client();
  const std::string body = start_body();
  // No Origin, another page's Origin, a form's body: refused before anything starts.
  httplib::Result r = c.Post("/api/runs", body, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403) << r->body;
  r = c.Post("/api/runs", {{"Origin", "http://evil.example"}}, body, "application/json");
  EXPECT_EQ(r->status, 403) << r->body;
  EXPECT_THAT(body_of(r)["error"].get<std::string>(), HasSubstr("another page cannot start or abort a run"));
  r = c.Post("/api/runs", {{"Origin", station.origin()}}, body, "text/plain");
  EXPECT_EQ(r->status, 403) << r->body;
  r = c.Post("/api/runs", {{"Origin", station.origin()}}, "procedure=fat&serial=LDV-SIM-0001", "application/x-www-form-urlencoded");
  EXPECT_EQ(r->status, 403) << r->body;
  // A name rebound to 127.0.0.1 (DNS rebinding): its Host is not this station's, even where the Origin matches it.
  r = c.Post("/api/runs", {{"Host", "evil.example:" + std::to_string(station.port)}, {"Origin", "http://evil.example:" + std::to_string(station.port)}},
             body, "application/json");
  EXPECT_EQ(r->status, 403) << r->body;
  r = c.Get("/api/station", {{"Host", "evil.example:" + std::to_string(station.port)}});
  EXPECT_EQ(r->status, 403) << r->body;
  EXPECT_EQ(body_of(station.get("/api/runs")), nlohmann::json::array());
  // localhost is this station too.
  r = c.Get("/api/runs", {{"Host", "localhost:" + std::to_string(station.port)}});
  EXPECT_EQ(r->status, 200) << r->body;
  // The page forbids framing (another page cannot put it under its own buttons) and loads nothing from elsewhere.
  const httplib::Result page = station.get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->get_header_value("X-Frame-Options"), "DENY");
  EXPECT_THAT(page->get_header_value("Content-Security-Policy"), HasSubstr("frame-ancestors 'none'"));
  EXPECT_THAT(page->body, ::testing::Not(::testing::ContainsRegex("(src|href)=\"(https?:)?//")));
  EXPECT_EQ(station.stop(), 3);
}

// HTTPS with a throw-away certificate: a client that verifies it against that certificate gets the
// station; one that trusts only the system's authorities, or speaks plain HTTP, gets nothing; off
// loopback the token then needs no --insecure-http, and a POST's Origin is https://.
TEST_F(StationApi, OverTlsAClientThatVerifiesTheCertificateGetsTheStationAndNoOtherDoes) {
  std::signal(SIGPIPE, SIG_IGN);  // as the server does: OpenSSL writes with write() to a peer that may have gone
  const auto cert = dir_ / "station.crt", key = dir_ / "station.key";
  ASSERT_EQ(std::system(("openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=127.0.0.1 -addext subjectAltName=IP:127.0.0.1 "
                         "-keyout " + key.string() + " -out " + cert.string() + " 2>/dev/null").c_str()),
            0);
  const auto token_file = dir_ / "token";
  std::ofstream(token_file) << "0123456789abcdef0123456789abcdef\n";
  chmod(token_file.c_str(), 0600);
  const std::string tls = "--tls-cert " + cert.string() + " --tls-key " + key.string();
  Result r = run_ldvrig("serve --tls-cert " + cert.string() + " " + sim_args(), dir_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--tls-cert requires --tls-key"));
  r = run_ldvrig("serve --tls-cert " + key.string() + " --tls-key " + key.string() + " " + sim_args(), dir_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("not a PEM certificate and its private key"));
  const std::string off_loopback = "--token-file " + token_file.string() + " " + tls + " " + sim_args();
  const std::string args = off_loopback.substr(0, off_loopback.find("127.0.0.1:0")) + "0.0.0.0:0" +
                           off_loopback.substr(off_loopback.find("127.0.0.1:0") + 11);
  ServedStation station(dir_, args);
  ASSERT_GT(station.port, 0) << slurp(dir_ / "bg-err.txt");
  EXPECT_THAT(slurp(dir_ / "bg-out.txt"), HasSubstr("listening on https://0.0.0.0:"));
  const httplib::Headers token{{"Authorization", "Bearer 0123456789abcdef0123456789abcdef"}};
  httplib::SSLClient verified("127.0.0.1", station.port);
  verified.set_ca_cert_path(cert.c_str());
  verified.enable_server_certificate_verification(true);
  verified.set_read_timeout(60);
  const httplib::Result got = verified.Get("/api/runs", token);
  ASSERT_TRUE(got) << httplib::to_string(got.error()) << " (verify: " << verified.get_openssl_verify_result() << ")";
  EXPECT_EQ(got->status, 200);
  EXPECT_EQ(verified.Get("/api/runs")->status, 401);  // the token is still needed
  // A POST from the page: its Origin is https://HOST.
  const std::string host = "127.0.0.1:" + std::to_string(station.port);
  httplib::Headers page = token;
  page.emplace("Origin", "http://" + host);
  EXPECT_EQ(verified.Post("/api/runs/none/abort", page, "{}", "application/json")->status, 403);
  page.erase("Origin");
  page.emplace("Origin", "https://" + host);
  EXPECT_NE(verified.Post("/api/runs/none/abort", page, "{}", "application/json")->status, 403);
  httplib::SSLClient trusting_the_system("127.0.0.1", station.port);
  trusting_the_system.enable_server_certificate_verification(true);
  EXPECT_FALSE(trusting_the_system.Get("/api/runs", token));  // a certificate no authority of the system signed
  httplib::Client plain("127.0.0.1", station.port);
  plain.set_read_timeout(10);
  const httplib::Result in_clear = plain.Get("/api/runs", token);
  EXPECT_TRUE(!in_clear || in_clear->status != 200);
}

TEST_F(StationApi, OffLoopbackEveryRequestButThePageNeedsTheToken) {
  // Without a token the server will not listen beyond loopback.
  Result r = run_ldvrig("serve " + sim_args().replace(sim_args().find("127.0.0.1:0"), 11, "0.0.0.0:0"), dir_);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr("--token-file"));
  const auto token_file = dir_ / "token";
  std::ofstream(token_file) << "0123456789abcdef0123456789abcdef\n";
  chmod(token_file.c_str(), 0644);
  const std::string off_loopback = "--token-file " + token_file.string() + " " + sim_args();
  const std::string args = off_loopback.substr(0, off_loopback.find("127.0.0.1:0")) + "0.0.0.0:0" +
                           off_loopback.substr(off_loopback.find("127.0.0.1:0") + 11);
  r = run_ldvrig("serve " + args, dir_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("chmod 600"));
  chmod(token_file.c_str(), 0600);
  // Off loopback over plain HTTP the token travels in clear: refused unless said so.
  r = run_ldvrig("serve " + args, dir_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("over HTTP the token travels in clear: give --tls-cert FILE --tls-key FILE"));
  EXPECT_THAT(r.err, HasSubstr("--insecure-http"));
  // On loopback, or with a certificate, --insecure-http would do nothing: refused, not ignored.
  r = run_ldvrig("serve --insecure-http " + sim_args(), dir_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("is a loopback address, where HTTP is the default"));
  ServedStation station(dir_, "--insecure-http " + args);
  ASSERT_GT(station.port, 0) << slurp(dir_ / "bg-err.txt");
  const std::string host = "station7.factory.example:" + std::to_string(station.port);  // any name: the token guards
  httplib::Client c = station.client();
  httplib::Result g = c.Get("/api/station", {{"Host", host}});
  ASSERT_TRUE(g);
  EXPECT_EQ(g->status, 401);
  EXPECT_THAT(g->get_header_value("WWW-Authenticate"), HasSubstr("Bearer"));
  g = c.Get("/api/runs", {{"Host", host}, {"Authorization", "Bearer 0123456789abcdef0123456789abcdeX"}});
  EXPECT_EQ(g->status, 401);
  EXPECT_THAT(body_of(g)["error"].get<std::string>(), HasSubstr("not this station's"));
  g = c.Get("/api/events", {{"Host", host}});
  EXPECT_EQ(g->status, 401);
  g = c.Get("/api/runs", {{"Host", host}, {"Authorization", "Bearer 0123456789abcdef0123456789abcdef"}});
  EXPECT_EQ(g->status, 200) << g->body;
  g = c.Get("/api/runs", {{"Host", host}, {"Cookie", "theme=dark; ldvrig_token=0123456789abcdef0123456789abcdef"}});
  EXPECT_EQ(g->status, 200) << g->body;
  g = c.Get("/", {{"Host", host}});  // the page itself, which asks for the token
  EXPECT_EQ(g->status, 200);
  EXPECT_THAT(g->body, HasSubstr("This station needs its token"));
  // With the token, a POST still needs its own Origin.
  httplib::Result p = c.Post("/api/runs", {{"Host", host}, {"Authorization", "Bearer 0123456789abcdef0123456789abcdef"}}, "{}", "application/json");
  EXPECT_EQ(p->status, 403);
  p = c.Post("/api/runs", {{"Host", host}, {"Origin", "http://" + host}, {"Authorization", "Bearer 0123456789abcdef0123456789abcdef"}},
             R"({"procedure": "fat"})", "application/json");
  EXPECT_EQ(p->status, 400) << p->body;  // past the token and the Origin: the body is judged
  EXPECT_EQ(station.stop(), 3);
}

TEST_F(StationApi, PathsUnderRunsCannotLeaveTheRunsFolder) {
  const auto runs = dir_ / "runs";
  std::filesystem::create_directories(runs / "fat-A-1");
  std::ofstream(runs / "fat-A-1" / "ok.txt") << "inside";
  std::ofstream(dir_ / "secret.txt") << "SECRET";
  std::filesystem::create_symlink(dir_ / "secret.txt", runs / "fat-A-1" / "link.txt");
  std::filesystem::create_directories(dir_ / "outside");
  std::ofstream(dir_ / "outside" / "secret.txt") << "SECRET";
  std::filesystem::create_directory_symlink(dir_ / "outside", runs / "fat-B-1");
  ServedStation station(dir_, sim_args());
  ASSERT_GT(station.port, 0) << slurp(dir_ / "bg-err.txt");
  const httplib::Result ok = station.get("/runs/fat-A-1/ok.txt");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
  EXPECT_EQ(ok->body, "inside");
  for (const std::string path : {"/runs/fat-A-1/../../secret.txt", "/runs/fat-A-1/..%2F..%2Fsecret.txt", "/runs/fat-A-1/%2e%2e/%2e%2e/secret.txt",
                                  "/runs/..%2Fsecret.txt/x", "/runs/%2e%2e/secret.txt", "/runs/fat-A-1/link.txt", "/runs/fat-B-1/secret.txt",
                                  "/runs/fat-A-1/", "/runs/fat-A-1/.", "/runs/fat-A-1//ok.txt", "/runs/fat-A-1/ok.txt%00.html",
                                  "/runs/fat-A-1/..\\..\\secret.txt", "/api/runs/..%2F..%2Fsecret.txt"}) {
    const httplib::Result r = station.get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_NE(r->status, 200) << path;
    EXPECT_THAT(r->body, ::testing::Not(HasSubstr("SECRET"))) << path;
  }
  EXPECT_EQ(station.stop(), 3);
}

// serve --wait-for-bench: a run waits while another session holds the bench (here flock(1) holding
// the lock of its stage's address), and says so; an abort while it waits ends it ABORTED, its place
// in the queue given up, its JUnit file written.
TEST_F(StationApi, ARunWaitsForABenchThatAnotherSessionHoldsAndAnAbortEndsTheWait) {
  ServedStation station(dir_, sim_args("--wait-for-bench 10min"));
  ASSERT_GT(station.port, 0) << slurp(dir_ / "bg-err.txt");
  std::string stage;
  nlohmann::json devices;
  ASSERT_TRUE(eventually(  // the first GET reads the whole bench: on a loaded machine it may outlast the client's timeout
      [&] {
        devices = body_of(station.get("/api/station")).value("devices", nlohmann::json::array());
        for (const auto& d : devices)
          if (d["section"] == "stage") stage = d["where"].get<std::string>();
        return !stage.empty();
      },
      std::chrono::seconds(60)))
      << devices.dump();
  std::replace(stage.begin(), stage.end(), ':', '_');
  const std::string lock = "/run/lock/ldvrig-tcp_" + stage + "_unit1.lock";
  const pid_t holder = fork();
  if (holder == 0) {  // a process group of its own (flock and its sleep), away from the test's output
    setpgid(0, 0);
    if (freopen("/dev/null", "w", stdout) == nullptr || freopen("/dev/null", "w", stderr) == nullptr) _exit(126);
    execlp("flock", "flock", lock.c_str(), "sleep", "600", static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(holder, holder);  // also here: the group exists before anything may kill it
  struct GroupKilledAtEnd {
    pid_t group;
    ~GroupKilledAtEnd() {
      kill(-group, SIGKILL);
      waitpid(group, nullptr, 0);
    }
  } const holder_ends{holder};
  ASSERT_TRUE(eventually([&] { return ldvrig::test::output_of("cat /proc/locks").find(" FLOCK ") != std::string::npos &&
                                      std::filesystem::exists(lock); }, std::chrono::seconds(30)));
  auto followed = follow_events_from_now(station.port, "run_ended");
  const std::string id = body_of(station.post("/api/runs", start_body()))["id"];
  ASSERT_FALSE(id.empty());
  ASSERT_TRUE(eventually([&] { return slurp(dir_ / "bg-err.txt").find("waiting for the bench (up to 600 s)") != std::string::npos; },
                         std::chrono::seconds(60)));
  const std::vector<StreamEvent> events = aborted(station, id, followed);
  ASSERT_FALSE(events.empty());
  bool said = false;
  for (const auto& e : events)
    said = said || (e.type == "progress" && e.data.value("doing", "").find("waiting for the bench") != std::string::npos);
  EXPECT_TRUE(said) << "the page was not told whom the run waits for";
  EXPECT_EQ(ldvrig::test::junit_xpath(dir_ / "runs" / id / "junit.xml", "//testcase/error/@type"), "ABORTED");
}

TEST_F(StationApi, AbortEndsTheRunAbortedWithTheBenchAtRestAndSigtermAbortsTheNextThenExits3) {
  ServedStation station(dir_, sim_args());
  ASSERT_GT(station.port, 0) << slurp(dir_ / "bg-err.txt");
  auto followed = follow_events_from_now(station.port, "run_ended");
  const std::string id = body_of(station.post("/api/runs", start_body()))["id"];
  ASSERT_FALSE(id.empty());
  ASSERT_TRUE(eventually(
      [&] {
        const nlohmann::json r = body_of(station.get("/api/runs/" + id));
        return r.contains("phases") && r["phases"].size() >= 4;  // into speed linearity: the belt moves
      },
      std::chrono::seconds(120)));
  const std::vector<StreamEvent> events = aborted(station, id, followed);
  ASSERT_FALSE(events.empty());
  EXPECT_THAT(events.back().data["why"].get<std::string>(), HasSubstr("aborted from the station"));
  EXPECT_LT(std::abs(events.back().data["bench_at_end"]["belt_mps"].get<double>()), 0.005);
  const nlohmann::json record = body_of(station.get("/api/runs/" + id));
  EXPECT_EQ(record["outcome"], "ABORTED");
  EXPECT_EQ(record["bench_at_end"]["tilt_velocity_rad_s"], 0.0);
  EXPECT_EQ(station.post("/api/runs/" + id + "/abort", "{}")->status, 409);  // no longer in progress
  EXPECT_EQ(body_of(station.get("/api/runs?limit=1"))[0]["outcome"], "ABORTED");

  // The abort was for that run only: the next one runs, until SIGTERM ends it as ABORTED and the server with exit 3.
  const std::string next = body_of(station.post("/api/runs", start_body()))["id"];
  ASSERT_FALSE(next.empty());
  ASSERT_TRUE(eventually(
      [&] {
        const nlohmann::json r = body_of(station.get("/api/runs/" + next));
        return r.contains("phases") && r["phases"].size() >= 3;
      },
      std::chrono::seconds(120)));
  EXPECT_EQ(station.stop(), 3) << slurp(dir_ / "bg-err.txt");
  const nlohmann::json last = json_at(dir_ / "runs" / next / "record.json");
  EXPECT_EQ(last["outcome"], "ABORTED");
  EXPECT_THAT(last["ended_because"].get<std::string>(), HasSubstr("SIGTERM"));
  EXPECT_EQ(ldvrig::test::junit_xpath(dir_ / "runs" / next / "junit.xml", "//testcase[@name='outcome']/error/@type"), "ABORTED");
  EXPECT_LT(std::abs(last["bench_at_end"]["belt_mps"].get<double>()), 0.005);
  EXPECT_THAT(slurp(dir_ / "bg-out.txt"), HasSubstr("stopped by SIGTERM"));
}

TEST_F(StationApi, FiftyClientsFollowTheEventStreamAtOnceAndOnesThatLeaveMidRunDoNotStopIt) {
  ServedStation station(dir_, sim_args());
  ASSERT_GT(station.port, 0) << slurp(dir_ / "bg-err.txt");
  std::vector<std::future<std::vector<StreamEvent>>> clients;
  for (int i = 0; i < 50; ++i)  // ten leave after a few events, mid-run
    clients.push_back(std::async(std::launch::async, [&, i] { return follow_events(station.port, "run_ended", i < 10 ? 8 : 100000); }));
  ASSERT_TRUE(eventually([&] { return body_of(station.get("/api/station")).value("event_clients", 0) == 50; }, std::chrono::seconds(60)));
  const std::uint64_t first_seq = 1;  // run_started: the server's first event
  const std::string id = body_of(station.post("/api/runs", start_body()))["id"];
  ASSERT_FALSE(id.empty());
  std::set<std::vector<std::uint64_t>> sequences;  // what those that stayed saw after run_started
  for (int i = 0; i < 50; ++i) {
    const std::vector<StreamEvent> events = clients[static_cast<std::size_t>(i)].get();
    if (i < 10) {
      EXPECT_EQ(events.size(), 8u);
      continue;
    }
    ASSERT_FALSE(events.empty());
    ASSERT_EQ(events.back().type, "run_ended") << "client " << i;
    EXPECT_EQ(events.back().data["outcome"], "PASS");
    std::vector<std::uint64_t> seqs;  // every event from the run's start, as numbered by the server
    for (const StreamEvent& e : events)
      if (e.type != "state" && e.data["seq"].get<std::uint64_t>() >= first_seq) seqs.push_back(e.data["seq"]);
    EXPECT_EQ(seqs.front(), first_seq) << "client " << i;
    sequences.insert(seqs);
  }
  EXPECT_EQ(sequences.size(), 1u);  // forty clients, one story
  for (const auto& seqs : sequences) EXPECT_EQ(seqs.size(), seqs.back()) << "from 1 to " << seqs.back() << ", none missing";
  EXPECT_EQ(body_of(station.get("/api/runs/" + id))["outcome"], "PASS");
  EXPECT_EQ(station.stop(), 3);
}

}  // namespace
}  // namespace ldvrig::test
