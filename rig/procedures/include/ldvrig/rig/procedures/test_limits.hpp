#pragma once
// The limits of a procedure, from a versioned TOML file (fixtures/limits/): per measurement its
// unit, low and high (either may be left open), a marginal band, and what it means. Loaded with
// its SHA-256, which every record carries.
#include <filesystem>
#include <map>
#include <string>

#include "ldvrig/rig/outcome.hpp"

namespace ldvrig::rig {

struct TestLimits {
  std::filesystem::path file;
  std::string name, version, sha256;
  std::map<std::string, Limit> limits;

  static TestLimits load(const std::filesystem::path& file);  // errors name the file and the key
  const Limit& at(const std::string& measurement) const;      // throws ConfigError naming the file
};

// SHA-256 of a file's bytes, lower-case hex.
std::string sha256_of_file(const std::filesystem::path& file);

}  // namespace ldvrig::rig
