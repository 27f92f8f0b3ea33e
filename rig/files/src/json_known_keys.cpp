#include "ldvrig/rig/files/json_known_keys.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "ldvrig/rig/files/json_file.hpp"
#include "ldvrig/rig/files/nearest_name.hpp"

namespace ldvrig::rig {

namespace {

std::string joined(const std::string& prefix, const std::string& key) { return prefix.empty() ? key : prefix + "." + key; }

bool listed(const std::vector<std::string>& known, const std::string& path) {
  return std::find(known.begin(), known.end(), path) != known.end();
}

bool extended(const std::vector<std::string>& known, const std::string& path) {
  return std::any_of(known.begin(), known.end(), [&](const std::string& k) { return k.starts_with(path + "."); });
}

// The names known directly under prefix ("" for the top level).
std::vector<std::string> names_under(const std::vector<std::string>& known, const std::string& prefix) {
  std::vector<std::string> names;
  for (const std::string& k : known) {
    if (!prefix.empty() && !k.starts_with(prefix + ".")) continue;
    const std::string rest = prefix.empty() ? k : k.substr(prefix.size() + 1);
    const std::string name = rest.substr(0, rest.find('.'));
    if (name != "*" && std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  return names;
}

void check(const nlohmann::json& object, const std::string& prefix, const std::vector<std::string>& known,
           const std::filesystem::path& file) {
  for (const auto& [key, value] : object.items()) {
    const std::string path = joined(prefix, key);
    if (listed(known, path + ".*")) continue;
    if (!listed(known, path) && !extended(known, path)) {
      const std::vector<std::string> names = names_under(known, prefix);
      std::string help;
      if (const auto best = nearest_name(key, names)) help = "; did you mean " + *best + "?";
      else help = fmt::format(" (known here: {})", fmt::join(names, ", "));
      throw InputError(fmt::format("{}: key '{}': unknown key{}", file.string(), path, help));
    }
    // An object whose keys are listed is checked in turn; its type is its reader's to check.
    if (value.is_object() && extended(known, path)) check(value, path, known, file);
  }
}

}  // namespace

void refuse_unknown_json_keys(const nlohmann::json& j, const std::vector<std::string>& known, const std::filesystem::path& file) {
  if (j.is_object()) check(j, "", known, file);
}

}  // namespace ldvrig::rig
