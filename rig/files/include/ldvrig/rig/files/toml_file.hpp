#pragma once
// Parsing a TOML file, with a syntax error reported as ConfigError "file:line: what", and reading
// its keys with errors that name the file and the key ("station.toml: stage.port: must be 1..65535").
#include <filesystem>
#include <optional>
#include <string>
#include <utility>

#include <toml++/toml.h>

#include "ldvrig/rig/files/config_error.hpp"

namespace ldvrig::rig {

toml::table parse_toml_file(const std::filesystem::path& file);

class TomlReader {
 public:
  explicit TomlReader(const std::filesystem::path& file) : t_(parse_toml_file(file)), f_(file) {}
  const std::filesystem::path& file() const { return f_; }
  const toml::table& table() const { return t_; }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw ConfigError(f_.string() + ": " + key + ": " + what);
  }
  toml::node_view<const toml::node> at(const std::string& key) const { return t_.at_path(key); }

  std::string text(const std::string& key, std::optional<std::string> fallback = std::nullopt) const {
    if (!at(key)) {
      if (fallback) return *fallback;
      fail(key, "missing");
    }
    if (auto v = at(key).value<std::string>()) return *v;
    fail(key, "must be a string");
  }
  double number(const std::string& key, std::optional<double> fallback = std::nullopt) const {
    if (!at(key)) {
      if (fallback) return *fallback;
      fail(key, "missing");
    }
    if (auto v = at(key).value<double>()) return *v;
    fail(key, "must be a number");
  }
  double positive(const std::string& key, std::optional<double> fallback = std::nullopt) const {
    const double v = number(key, fallback);
    if (!(v > 0.0)) fail(key, "must be positive");
    return v;
  }
  int integer(const std::string& key, std::optional<int> fallback = std::nullopt) const {
    if (!at(key)) {
      if (fallback) return *fallback;
      fail(key, "missing");
    }
    if (auto v = at(key).value<int64_t>()) return static_cast<int>(*v);
    fail(key, "must be an integer");
  }
  std::pair<double, double> range(const std::string& key) const {
    const toml::array* a = at(key).as_array();
    if (a == nullptr || a->size() != 2 || !(*a)[0].value<double>() || !(*a)[1].value<double>())
      fail(key, "must be [min, max]");
    const double lo = *(*a)[0].value<double>(), hi = *(*a)[1].value<double>();
    if (!(lo < hi)) fail(key, "min must be below max");
    return {lo, hi};
  }

 private:
  toml::table t_;
  std::filesystem::path f_;
};

}  // namespace ldvrig::rig
