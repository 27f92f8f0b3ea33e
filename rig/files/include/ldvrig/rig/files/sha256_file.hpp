#pragma once
// The SHA-256 of a file's bytes, by which a record names the limits and the captures it used.
#include <filesystem>
#include <string>

namespace ldvrig::rig {

// Lower-case hex; throws ConfigError if the file cannot be read.
std::string sha256_of_file(const std::filesystem::path& file);

}  // namespace ldvrig::rig
