#include "ldvrig/rig/files/json_file.hpp"

#include <cmath>
#include <fstream>

#include "ldvrig/rig/files/whole_file.hpp"
#include "ldvrig/version.hpp"

namespace ldvrig::rig {

nlohmann::json read_json_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path.string() + ": not valid JSON: " + e.what());
  }
}

void write_json_file(const std::filesystem::path& path, const nlohmann::json& j) {
  const std::string text = j.dump(2) + "\n";  // before the file: a value that cannot be written leaves none
  write_file_whole(path, [&](std::FILE* f) { std::fwrite(text.data(), 1, text.size(), f); });
}

namespace {
const nlohmann::json* find(const nlohmann::json& j, const std::string& key_path) {
  const nlohmann::json* node = &j;
  std::size_t start = 0;
  while (start <= key_path.size()) {
    const std::size_t dot = key_path.find('.', start);
    const std::string key = key_path.substr(start, dot - start);
    if (!node->is_object() || !node->contains(key)) return nullptr;
    node = &(*node)[key];
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return node;
}

double as_number(const nlohmann::json& v, const std::string& key_path, const std::filesystem::path& file) {
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    throw InputError(file.string() + ": key '" + key_path + "' must be a finite number, found " + v.dump());
  return v.get<double>();
}
}  // namespace

double require_number(const nlohmann::json& j, const std::string& key_path, const std::filesystem::path& file) {
  const nlohmann::json* v = find(j, key_path);
  if (v == nullptr) throw InputError(file.string() + ": missing key '" + key_path + "'");
  return as_number(*v, key_path, file);
}

double number_or(const nlohmann::json& j, const std::string& key_path, double fallback, const std::filesystem::path& file) {
  const nlohmann::json* v = find(j, key_path);
  return v == nullptr ? fallback : as_number(*v, key_path, file);
}

nlohmann::json software_json() {
  return {{"name", "ldvrig"}, {"version", kVersion}, {"commit", kGitCommit}, {"dirty", kGitDirty}};
}

}  // namespace ldvrig::rig
