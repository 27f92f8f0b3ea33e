#pragma once
// Reading and writing JSON files with errors that name the file and the key.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace ldvrig::rig {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

nlohmann::json read_json_file(const std::filesystem::path& path);
// Written to a temporary beside it and renamed, so a reader never sees half a file.
void write_json_file(const std::filesystem::path& path, const nlohmann::json& j);

// A required number at a key path like "truth.ldv.dtheta1_deg"; throws InputError naming both.
double require_number(const nlohmann::json& j, const std::string& key_path, const std::filesystem::path& file);
// The same, or fallback where the key is absent (but an error where it is there and not a number).
double number_or(const nlohmann::json& j, const std::string& key_path, double fallback, const std::filesystem::path& file);

// Version, commit and dirty flag of this build, for every output.
nlohmann::json software_json();

}  // namespace ldvrig::rig
