#include "ldvrig/rig/station/runs_folder.hpp"

#include <algorithm>
#include <map>
#include <sstream>
#include <vector>

namespace ldvrig::rig {

namespace {

bool is_safe_component(const std::string& c) {
  if (c.empty() || c == "." || c == "..") return false;
  return std::none_of(c.begin(), c.end(), [](char ch) { return ch == '\\' || ch == '\0' || static_cast<unsigned char>(ch) < 0x20; });
}

// True when `inner` is `outer` or below it (both canonical).
bool is_within(const std::filesystem::path& inner, const std::filesystem::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i)
    if (i == inner.end() || *i != *o) return false;
  return true;
}

}  // namespace

bool is_run_id(const std::string& id) {
  if (id.empty() || id.size() > 200 || id == "." || id == "..") return false;
  return std::all_of(id.begin(), id.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.';
  });
}

std::optional<std::filesystem::path> run_file(const std::filesystem::path& runs_dir, const std::string& run_id,
                                              const std::string& relative) {
  if (!is_run_id(run_id)) return std::nullopt;
  std::filesystem::path path = runs_dir / run_id;
  std::stringstream parts(relative);
  std::string part;
  int count = 0;
  while (std::getline(parts, part, '/')) {
    if (!is_safe_component(part)) return std::nullopt;
    path /= part;
    ++count;
  }
  if (count == 0 || relative.back() == '/') return std::nullopt;
  std::error_code ec;
  const std::filesystem::path folder = std::filesystem::canonical(runs_dir / run_id, ec);
  if (ec) return std::nullopt;
  const std::filesystem::path runs = std::filesystem::canonical(runs_dir, ec);
  if (ec || !is_within(folder, runs)) return std::nullopt;  // the run's folder itself a link out
  const std::filesystem::path file = std::filesystem::canonical(path, ec);
  if (ec || !is_within(file, folder) || !std::filesystem::is_regular_file(file, ec)) return std::nullopt;
  return file;
}

std::string content_type_of(const std::filesystem::path& file) {
  static const std::map<std::string, std::string> kTypes{
      {".html", "text/html; charset=utf-8"}, {".json", "application/json"}, {".csv", "text/csv; charset=utf-8"},
      {".png", "image/png"}, {".svg", "image/svg+xml"}, {".txt", "text/plain; charset=utf-8"}, {".toml", "text/plain; charset=utf-8"}};
  const auto it = kTypes.find(file.extension().string());
  return it == kTypes.end() ? "application/octet-stream" : it->second;
}

}  // namespace ldvrig::rig
