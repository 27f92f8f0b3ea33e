#pragma once
// Helpers shared by the nav tests.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace ldvrig::test {

// A fresh folder under the system temp dir, removed when the test ends.
class TempDir {
 public:
  TempDir() {
    // In SetUpTestSuite there is no current test, only the suite.
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    const auto* suite = ::testing::UnitTest::GetInstance()->current_test_suite();
    const std::string name = test ? std::string(test->test_suite_name()) + "-" + test->name()
                                  : std::string(suite ? suite->name() : "suite");
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / ("ldvrig-" + name + "-" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// The drive folder from, copied to to with each CSV file's data rows passed through row(file
// name, line): the line to write, or nullopt to leave it out. Headers and other files are copied.
inline void copy_drive_rows(const std::filesystem::path& from, const std::filesystem::path& to,
                            const std::function<std::optional<std::string>(const std::string&, const std::string&)>& row) {
  for (const auto& e : std::filesystem::directory_iterator(from)) {
    if (e.path().extension() != ".csv") {
      std::filesystem::copy_file(e.path(), to / e.path().filename());
      continue;
    }
    std::ifstream in(e.path());
    std::ofstream out(to / e.path().filename());
    std::string line;
    std::getline(in, line);
    out << line << '\n';
    while (std::getline(in, line))
      if (const std::optional<std::string> kept = row(e.path().filename().string(), line)) out << *kept << '\n';
  }
}

// Every CSV file's time column moved by offset_s (a logger's clock: a GPS week's seconds).
inline void copy_with_clock_moved(const std::filesystem::path& from, const std::filesystem::path& to, double offset_s) {
  copy_drive_rows(from, to, [offset_s](const std::string&, const std::string& line) -> std::optional<std::string> {
    const std::size_t comma = line.find(',');
    char t[32];
    std::snprintf(t, sizeof t, "%.6f", std::stod(line.substr(0, comma)) + offset_s);
    return t + line.substr(comma);
  });
}

}  // namespace ldvrig::test
