// The station server's parts below HTTP: the board of the run and its events, the request's
// checks, who may ask, and the files of the runs folder.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <future>

#include "ldvrig/rig/station/access_policy.hpp"
#include "ldvrig/rig/station/run_board.hpp"
#include "ldvrig/rig/station/run_request.hpp"
#include "ldvrig/rig/station/runs_folder.hpp"

namespace ldvrig::rig {
namespace {

using ::testing::HasSubstr;

TEST(RunBoard, TheStateIsWhatTheEventsMadeItAndAClientFallingBehindIsToldToResync) {
  RunBoard board(4);
  EXPECT_TRUE(board.snapshot().state["run"].is_null());
  board.publish({{"type", "run_started"}, {"id", "fat-X-1"}, {"serial", "X"}});
  board.publish({{"type", "phase_started"}, {"name", "identify"}});
  board.publish({{"type", "measurement"}, {"name", "protocol_major"}, {"value", 1.0}, {"outcome", "PASS"}});
  board.publish({{"type", "phase_ended"}, {"name", "identify"}, {"outcome", "PASS"}});
  board.publish({{"type", "phase_ended"}, {"name", "zero_speed"}, {"outcome", "SKIP"}, {"error", "not in the plan"}});
  EXPECT_TRUE(board.running());
  board.publish({{"type", "run_ended"}, {"outcome", "FAIL"}, {"failed", {"dtheta1_deg"}}});
  const RunBoard::Snapshot s = board.snapshot();
  EXPECT_EQ(s.seq, 6u);
  EXPECT_FALSE(s.state["running"].get<bool>());
  const nlohmann::json& run = s.state["run"];
  EXPECT_EQ(run["outcome"], "FAIL");
  ASSERT_EQ(run["phases"].size(), 2u);
  EXPECT_EQ(run["phases"][0]["outcome"], "PASS");
  EXPECT_EQ(run["phases"][1]["outcome"], "SKIP");
  EXPECT_EQ(run["measurements"][0]["name"], "protocol_major");
  // Four events kept: from seq 2 on, 3..6 are there; from 1 on, 2 is gone.
  const auto recent = board.events_after(2, std::chrono::milliseconds(0));
  ASSERT_TRUE(recent);
  ASSERT_EQ(recent->size(), 4u);
  EXPECT_EQ((*recent)[0]["seq"], 3);
  EXPECT_FALSE(board.events_after(1, std::chrono::milliseconds(0)));
  // A waiting client is woken by the next event, and for good by close().
  auto waiting = std::async(std::launch::async, [&] { return board.events_after(6, std::chrono::seconds(30)); });
  board.publish({{"type", "run_started"}, {"id", "fat-X-2"}});
  ASSERT_EQ(waiting.get()->size(), 1u);
  auto closing = std::async(std::launch::async, [&] { return board.events_after(7, std::chrono::seconds(30)); });
  board.close();
  EXPECT_TRUE(closing.get()->empty());
}

TEST(RunRequest, IsCheckedAsTheCommandLineChecksItsOptions) {
  const RunRequest r = parse_run_request(R"({"procedure": "checkout", "serial": "LDV-0042", "operator": "Zoë Ürün", "calib": "fat-LDV-0042-1"})");
  EXPECT_EQ(r.procedure, "checkout");
  EXPECT_EQ(r.serial, "LDV-0042");
  EXPECT_EQ(r.operator_name, "Zoë Ürün");
  EXPECT_EQ(r.calib, "fat-LDV-0042-1");
  EXPECT_EQ(operator_problem(std::string(64, 'a')), "");
  EXPECT_NE(operator_problem(std::string(65, 'a')), "");
  EXPECT_EQ(operator_problem("\xc3\xa9" + std::string(63, 'a')), "");  // 64 characters, 65 bytes
  EXPECT_NE(operator_problem("\xc3"), "");
  EXPECT_EQ(serial_problem("ABCDEFGHIJKLMNOP"), "");
  EXPECT_NE(serial_problem("ABCDEFGHIJKLMNOPQ"), "");
  try {
    parse_run_request(R"({"procedure": "fat", "serial": "A", "opertor": "B"})");
    FAIL();
  } catch (const BadRequest& e) {
    EXPECT_EQ(e.field(), "opertor");
    EXPECT_THAT(e.what(), HasSubstr("did you mean operator?"));
  }
}

TEST(AccessPolicy, LoopbackWantsItsOwnHostAndEveryPostItsOwnOriginAndAJsonBody) {
  const AccessPolicy p("", true, 8080);
  const auto get = [](const std::string& host) { return AccessRequest{"GET", "/api/runs", host, "", "", "", ""}; };
  EXPECT_FALSE(p.check(get("127.0.0.1:8080")));
  EXPECT_FALSE(p.check(get("localhost:8080")));
  EXPECT_FALSE(p.check(get("[::1]:8080")));
  EXPECT_TRUE(p.check(get("127.0.0.1:8081")));
  EXPECT_TRUE(p.check(get("attacker.example:8080")));
  EXPECT_TRUE(p.check(get("")));
  AccessRequest post{"POST", "/api/runs", "127.0.0.1:8080", "http://127.0.0.1:8080", "", "", "application/json"};
  EXPECT_FALSE(p.check(post));
  post.content_type = "application/json; charset=utf-8";
  EXPECT_FALSE(p.check(post));
  post.content_type = "text/plain";
  EXPECT_EQ(p.check(post)->status, 403);
  post.content_type = "application/json";
  post.origin = "http://localhost:8080";  // the page was loaded as 127.0.0.1: another origin
  EXPECT_EQ(p.check(post)->status, 403);
  post.origin = "null";
  EXPECT_EQ(p.check(post)->status, 403);
}

TEST(AccessPolicy, ATokenIsComparedWholeFromTheHeaderOrTheCookie) {
  const AccessPolicy p("0123456789abcdef", false, 80);
  AccessRequest r{"GET", "/api/station", "station3:80", "", "", "", ""};
  EXPECT_EQ(p.check(r)->status, 401);
  r.authorization = "Bearer 0123456789abcdef";
  EXPECT_FALSE(p.check(r));
  r.authorization = "Bearer 0123456789abcde";  // a prefix is not the token
  EXPECT_EQ(p.check(r)->status, 401);
  r.authorization = "Basic 0123456789abcdef";
  EXPECT_EQ(p.check(r)->status, 401);
  r.authorization = "";
  r.cookie = "a=b; ldvrig_token=0123456789abcdef; c=d";
  EXPECT_FALSE(p.check(r));
  r.cookie = "not_ldvrig_token=0123456789abcdef";
  EXPECT_EQ(p.check(r)->status, 401);
  EXPECT_FALSE(p.check({"GET", "/", "station3:80", "", "", "", ""}));  // the page that asks for it
}

TEST(TokenFile, MustBeTheOwnersAloneAndLongEnough) {
  const std::string file = testing::TempDir() + "/ldvrig-token-" + std::to_string(getpid());
  std::ofstream(file) << "  0123456789abcdef0123  \nsecond line\n";
  chmod(file.c_str(), 0600);
  EXPECT_EQ(read_token_file(file), "0123456789abcdef0123");
  chmod(file.c_str(), 0640);
  EXPECT_THROW(read_token_file(file), std::runtime_error);
  std::ofstream(file) << "short\n";
  chmod(file.c_str(), 0600);
  EXPECT_THROW(read_token_file(file), std::runtime_error);
  std::remove(file.c_str());
}

TEST(RunsFolder, ServesOnlyRegularFilesInsideTheRunsOwnFolder) {
  const auto dir = std::filesystem::path(testing::TempDir()) / ("ldvrig-runs-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "runs" / "fat-A-1" / "sub");
  std::ofstream(dir / "runs" / "fat-A-1" / "sub" / "f.csv") << "x";
  std::ofstream(dir / "runs" / "fat-A-1" / "report.html") << "x";
  std::ofstream(dir / "runs" / "fat-B-1.txt") << "x";
  std::filesystem::create_symlink("sub/f.csv", dir / "runs" / "fat-A-1" / "inner-link.csv");  // a link that stays inside
  EXPECT_TRUE(run_file(dir / "runs", "fat-A-1", "report.html"));
  EXPECT_TRUE(run_file(dir / "runs", "fat-A-1", "sub/f.csv"));
  EXPECT_TRUE(run_file(dir / "runs", "fat-A-1", "inner-link.csv"));
  for (const char* rel : {"", "sub", "sub/", "../fat-B-1.txt", "sub/../report.html", "./report.html", "sub//f.csv", "sub\\f.csv"})
    EXPECT_FALSE(run_file(dir / "runs", "fat-A-1", rel)) << rel;
  for (const char* id : {"..", ".", "", "fat-A-1/sub", "fat A"}) EXPECT_FALSE(run_file(dir / "runs", id, "report.html")) << id;
  EXPECT_EQ(content_type_of("a/report.html"), "text/html; charset=utf-8");
  EXPECT_EQ(content_type_of("a/ldv-frames.csv"), "text/csv; charset=utf-8");
  EXPECT_EQ(content_type_of("a/x.bin"), "application/octet-stream");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ldvrig::rig
