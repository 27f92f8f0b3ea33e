#include "ldvrig/rig/procedures/test_limits.hpp"

#include "ldvrig/rig/files/sha256_file.hpp"
#include "ldvrig/rig/files/toml_file.hpp"

namespace ldvrig::rig {

TestLimits TestLimits::load(const std::filesystem::path& file) {
  const TomlReader r(file);
  TestLimits l;
  l.read_identity(r, "limits");
  l.sha256 = sha256_of_file(file);
  const toml::table* ms = r.table()["measurements"].as_table();
  if (ms == nullptr || ms->empty()) r.fail("measurements", "missing: a limits file lists its measurements");
  for (const auto& [k, node] : *ms) {
    const std::string key = "measurements." + std::string(k.str());
    if (!node.as_table()) r.fail(key, "must be a table");
    Limit limit;
    limit.name = std::string(k.str());
    limit.unit = r.text(key + ".unit");
    limit.description = r.text(key + ".description", "");
    if (r.at(key + ".low")) limit.low = r.number(key + ".low");
    if (r.at(key + ".high")) limit.high = r.number(key + ".high");
    if (limit.low && limit.high && !(*limit.low <= *limit.high)) r.fail(key, "low must not exceed high");
    if (r.at(key + ".marginal")) {
      const auto [lo, hi] = r.range(key + ".marginal");
      if ((limit.low && lo < *limit.low) || (limit.high && hi > *limit.high)) r.fail(key + ".marginal", "must lie inside [low, high]");
      limit.marginal_low = lo;
      limit.marginal_high = hi;
    }
    l.limits[limit.name] = limit;
  }
  return l;
}

const Limit& TestLimits::at(const std::string& m) const {
  const auto it = limits.find(m);
  if (it == limits.end()) throw ConfigError(file.string() + ": no limits for measurement '" + m + "'");
  return it->second;
}

}  // namespace ldvrig::rig
