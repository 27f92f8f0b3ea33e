#pragma once
// Helpers shared by the nav tests.
#include <filesystem>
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

}  // namespace ldvrig::test
