#include "ldvrig/rig/station_config.hpp"

#include <numbers>

#include "ldvrig/rig/toml_file.hpp"

namespace ldvrig::rig {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

class Reader {
 public:
  Reader(const toml::table& t, const std::filesystem::path& f) : t_(t), f_(f) {}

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

  DeviceConfig device(const std::string& section) const {
    if (!at(section).as_table()) fail(section, "missing section");
    DeviceConfig d;
    LinkConfig& l = d.link;
    l.device_name = section;
    const std::string transport = text(section + ".transport");
    if (transport == "tcp") {
      l.transport = LinkConfig::Transport::kTcp;
      l.host = text(section + ".host");
      l.port = integer(section + ".port");
      if (l.port < 1 || l.port > 65535) fail(section + ".port", "must be 1..65535");
    } else if (transport == "rtu") {
      l.transport = LinkConfig::Transport::kRtu;
      l.serial_port = text(section + ".serial_port");
      l.baud = integer(section + ".baud", 115200);
      const std::string parity = text(section + ".parity", "N");
      if (parity != "N" && parity != "E" && parity != "O") fail(section + ".parity", "must be \"N\", \"E\" or \"O\"");
      l.parity = parity[0];
    } else {
      fail(section + ".transport", "must be \"tcp\" or \"rtu\"");
    }
    l.unit_id = integer(section + ".unit_id", 1);
    if (l.unit_id < 1 || l.unit_id > 247) fail(section + ".unit_id", "must be 1..247");
    l.response_timeout_s = positive(section + ".response_timeout_s", 0.2);
    l.byte_timeout_s = positive(section + ".byte_timeout_s", 0.05);
    l.retries = integer(section + ".retries", 2);
    if (l.retries < 0 || l.retries > 10) fail(section + ".retries", "must be 0..10");
    d.watchdog_s = number(section + ".watchdog_s", 1.0);
    if (!(d.watchdog_s >= 0.0 && d.watchdog_s <= 60.0)) fail(section + ".watchdog_s", "must be 0 (off) .. 60 s");
    d.map = f_.parent_path() / text(section + ".map");
    if (!std::filesystem::exists(d.map)) fail(section + ".map", "no such file: " + d.map.string());
    return d;
  }

 private:
  const toml::table& t_;
  const std::filesystem::path& f_;
};

}  // namespace

StationConfig StationConfig::load(const std::filesystem::path& file) {
  const toml::table t = parse_toml_file(file);
  const Reader r(t, file);
  StationConfig c;
  c.file = file;
  c.id = r.text("station.id");
  c.stage = r.device("stage");
  c.belt = r.device("belt");
  const double vmax = r.positive("limits.axis_max_speed_deg_s") * kDeg;
  const double amax = r.positive("limits.axis_max_acceleration_deg_s2") * kDeg;
  const auto axis = [&](const std::string& key) {
    const auto [lo, hi] = r.range(key);
    return AxisLimits{lo * kDeg, hi * kDeg, vmax, amax, file.string() + ": " + key};
  };
  c.tilt = axis("limits.tilt_deg");
  c.rotation = axis("limits.rotation_deg");
  c.belt_limits = {r.positive("limits.belt_max_speed_mps"), file.string() + ": limits.belt_max_speed_mps"};
  return c;
}

}  // namespace ldvrig::rig
