#pragma once
// Both stores return a run's sync targets in one column, joined with U+001F (the unit separator,
// which no database name holds): string_agg/group_concat(target, chr(31)).
#include <string>
#include <vector>

namespace ldvrig::rig {

inline std::vector<std::string> split_joined(const std::string& joined) {
  std::vector<std::string> out;
  for (std::size_t start = 0; start < joined.size();) {
    const std::size_t end = std::min(joined.find('\x1f', start), joined.size());
    out.push_back(joined.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

}  // namespace ldvrig::rig
