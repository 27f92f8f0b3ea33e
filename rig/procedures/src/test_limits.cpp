#include "ldvrig/rig/test_limits.hpp"

#include <openssl/evp.h>

#include <fstream>
#include <memory>
#include <vector>

#include "ldvrig/rig/toml_file.hpp"

namespace ldvrig::rig {

std::string sha256_of_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file.string() + ": cannot read");
  std::unique_ptr<EVP_MD_CTX, void (*)(EVP_MD_CTX*)> ctx(EVP_MD_CTX_new(), &EVP_MD_CTX_free);
  EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr);
  std::vector<char> buf(1 << 16);
  while (in.read(buf.data(), static_cast<std::streamsize>(buf.size())) || in.gcount() > 0)
    EVP_DigestUpdate(ctx.get(), buf.data(), static_cast<std::size_t>(in.gcount()));
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  EVP_DigestFinal_ex(ctx.get(), digest, &n);
  std::string hex;
  char two[3];
  for (unsigned int i = 0; i < n; ++i) {
    std::snprintf(two, sizeof two, "%02x", digest[i]);
    hex += two;
  }
  return hex;
}

TestLimits TestLimits::load(const std::filesystem::path& file) {
  const toml::table t = parse_toml_file(file);
  const TomlReader r(t, file);
  TestLimits l;
  l.file = file;
  l.name = r.text("limits.name");
  l.version = r.text("limits.version");
  l.sha256 = sha256_of_file(file);
  const toml::table* ms = t["measurements"].as_table();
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
