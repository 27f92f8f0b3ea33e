#pragma once
// The throw-away PostgreSQL cluster that the tests run against (scripts/with-postgres.sh, started
// by CTest's fixture or by the script around the test binary): LDVRIG_TEST_PGHOST is its socket
// folder; ldvrig_admin its superuser. Each test makes a database of its own, and its own roles.
#include <libpq-fe.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace ldvrig::test {

// A fresh folder for the test that is running: /tmp/PREFIX-PID-TEST.
inline std::filesystem::path scratch_for_this_test(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::temp_directory_path() / (prefix + "-" + std::to_string(getpid()) + "-" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string pg_host() {
  const char* host = std::getenv("LDVRIG_TEST_PGHOST");
  if (host == nullptr || *host == '\0')
    throw std::runtime_error("LDVRIG_TEST_PGHOST is not set: run these tests by ctest, or under scripts/with-postgres.sh");
  return host;
}

// postgresql://USER[:PASSWORD]@/DB?host=SOCKET_FOLDER
inline std::string pg_uri(const std::string& db, const std::string& user = "ldvrig_admin", const std::string& password = "",
                          const std::string& host = pg_host()) {
  return "postgresql://" + user + (password.empty() ? "" : ":" + password) + "@/" + db + "?host=" + host;
}

// Plain libpq, for what the tests do beside ldvrig: make databases and roles, try what a role may not.
class Sql {
 public:
  explicit Sql(const std::string& uri) : conn_(PQconnectdb(uri.c_str())) {
    if (PQstatus(conn_) != CONNECTION_OK) throw std::runtime_error(uri + ": " + PQerrorMessage(conn_));
    PQsetNoticeProcessor(conn_, [](void*, const char*) {}, nullptr);
  }
  ~Sql() { PQfinish(conn_); }
  Sql(const Sql&) = delete;
  Sql& operator=(const Sql&) = delete;

  // The rows of a statement, each a vector of text; throws with the server's message.
  std::vector<std::vector<std::string>> rows(const std::string& sql) {
    std::unique_ptr<PGresult, decltype(&PQclear)> r(PQexec(conn_, sql.c_str()), &PQclear);
    const ExecStatusType s = PQresultStatus(r.get());
    if (s != PGRES_COMMAND_OK && s != PGRES_TUPLES_OK) throw std::runtime_error(PQresultErrorMessage(r.get()));
    std::vector<std::vector<std::string>> out;
    for (int i = 0; i < PQntuples(r.get()); ++i) {
      out.emplace_back();
      for (int c = 0; c < PQnfields(r.get()); ++c) out.back().push_back(PQgetvalue(r.get(), i, c));
    }
    return out;
  }
  std::string value(const std::string& sql) { return rows(sql).at(0).at(0); }
  // The server's error for a statement that must fail; "" if it did not.
  std::string error_of(const std::string& sql) {
    try {
      rows(sql);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  }

 private:
  PGconn* conn_;
};

// A fresh database for the test that is running (a second one with a suffix), dropped at the end.
class TestDatabase {
 public:
  explicit TestDatabase(const std::string& suffix = "") {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    name_ = "t_" + std::to_string(getpid()) + "_";
    for (char c : std::string(info->test_suite_name()) + "_" + info->name()) name_ += static_cast<char>(std::isalnum(c) ? std::tolower(c) : '_');
    name_ = name_.substr(0, 56) + suffix;
    Sql admin(pg_uri("postgres"));
    admin.rows("DROP DATABASE IF EXISTS " + name_);
    admin.rows("CREATE DATABASE " + name_);
  }
  ~TestDatabase() {
    try {
      Sql admin(pg_uri("postgres"));
      admin.rows("DROP DATABASE IF EXISTS " + name_ + " WITH (FORCE)");
    } catch (...) {  // the cluster is thrown away after the tests anyway
    }
  }
  const std::string& name() const { return name_; }
  std::string uri(const std::string& user = "ldvrig_admin", const std::string& password = "") const { return pg_uri(name_, user, password); }

 private:
  std::string name_;
};

// A login role that is a station (member of ldvrig_station), with a password; the cluster's roles
// are shared by every test's database, so the name is the test's own.
inline std::string make_station_role(Sql& admin, const std::string& name, const std::string& password) {
  admin.rows("DROP ROLE IF EXISTS " + name);
  admin.rows("CREATE ROLE " + name + " LOGIN PASSWORD '" + password + "' IN ROLE ldvrig_station");
  return name;
}

}  // namespace ldvrig::test
