#include "ldvrig/rig/register_map.hpp"

#include "ldvrig/rig/toml_file.hpp"

namespace ldvrig::rig {

namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& key, const std::string& what) {
  throw ConfigError(file.string() + ": " + key + ": " + what);
}

RegisterType parse_type(const std::string& s, const std::filesystem::path& f, const std::string& key) {
  if (s == "u16") return RegisterType::kU16;
  if (s == "i16") return RegisterType::kI16;
  if (s == "u32") return RegisterType::kU32;
  if (s == "i32") return RegisterType::kI32;
  if (s == "f32") return RegisterType::kF32;
  fail(f, key, "unknown type '" + s + "' (u16, i16, u32, i32, f32)");
}

WordOrder parse_order(const std::string& s, const std::filesystem::path& f, const std::string& key) {
  if (s == "high_first") return WordOrder::kHighFirst;
  if (s == "low_first") return WordOrder::kLowFirst;
  fail(f, key, "unknown word order '" + s + "' (high_first = ABCD, low_first = CDAB)");
}

double number(const toml::node_view<const toml::node>& n, double fallback, const std::filesystem::path& f,
              const std::string& key) {
  if (!n) return fallback;
  if (auto v = n.value<double>()) return *v;
  fail(f, key, "must be a number");
}

}  // namespace

RegisterMap RegisterMap::load(const std::filesystem::path& file) {
  const toml::table t = parse_toml_file(file);
  RegisterMap m;
  m.file_ = file;
  const auto name = t["device"]["name"].value<std::string>();
  if (!name) fail(file, "device.name", "missing (a string naming the device)");
  m.device_name_ = *name;
  const std::string addressing = t["device"]["addressing"].value_or<std::string>("");
  if (addressing != "pdu" && addressing != "reference")
    fail(file, "device.addressing", "must be \"pdu\" (0-based addresses) or \"reference\" (4xxxx, 1-based)");
  const WordOrder default_order = parse_order(t["device"]["word_order"].value_or<std::string>("high_first"), file, "device.word_order");

  const toml::table* qs = t["quantities"].as_table();
  if (qs == nullptr || qs->empty()) fail(file, "quantities", "missing: a map needs at least one quantity");
  for (const auto& [k, node] : *qs) {
    const std::string key = "quantities." + std::string(k.str());
    const toml::table* q = node.as_table();
    if (q == nullptr) fail(file, key, "must be a table");
    const toml::node_view<const toml::node> v(q);
    Quantity x;
    x.name = std::string(k.str());
    const auto address = v["address"].value<int64_t>();
    if (!address) fail(file, key + ".address", "missing (an integer register number)");
    const int64_t pdu = addressing == "reference" ? *address - 40001 : *address;
    if (pdu < 0 || pdu > 65535)
      fail(file, key + ".address", std::to_string(*address) + " is outside the " +
                                       (addressing == "reference" ? "4xxxx references 40001..105536" : "PDU addresses 0..65535"));
    x.address = static_cast<int>(pdu);
    x.type = parse_type(v["type"].value_or<std::string>("u16"), file, key + ".type");
    x.word_order = v["word_order"] ? parse_order(v["word_order"].value_or<std::string>(""), file, key + ".word_order") : default_order;
    x.scale = number(v["scale"], 1.0, file, key + ".scale");
    if (x.scale == 0.0) fail(file, key + ".scale", "must not be zero");
    x.offset = number(v["offset"], 0.0, file, key + ".offset");
    const std::string access = v["access"].value_or<std::string>("r");
    if (access != "r" && access != "rw") fail(file, key + ".access", "must be \"r\" or \"rw\"");
    x.writable = access == "rw";
    m.quantities_[x.name] = x;
  }
  if (const toml::table* bits = t["bits"].as_table()) {
    for (const auto& [reg, node] : *bits) {
      const std::string key = "bits." + std::string(reg.str());
      if (!m.quantities_.contains(std::string(reg.str()))) fail(file, key, "names no quantity of this map");
      const toml::table* b = node.as_table();
      if (b == nullptr) fail(file, key, "must be a table of bit numbers");
      for (const auto& [bit_name, bit_node] : *b) {
        const auto n = bit_node.value<int64_t>();
        if (!n || *n < 0 || *n > 15) fail(file, key + "." + std::string(bit_name.str()), "must be a bit number 0..15");
        m.bits_[std::string(reg.str())][std::string(bit_name.str())] = static_cast<int>(*n);
      }
    }
  }
  return m;
}

const Quantity& RegisterMap::quantity(const std::string& name) const {
  const auto it = quantities_.find(name);
  if (it == quantities_.end()) throw ConfigError(file_.string() + ": no quantity '" + name + "' in this map");
  return it->second;
}

int RegisterMap::bit(const std::string& register_name, const std::string& bit_name) const {
  const auto r = bits_.find(register_name);
  if (r == bits_.end() || !r->second.contains(bit_name))
    throw ConfigError(file_.string() + ": no bit '" + bit_name + "' of '" + register_name + "' in this map");
  return r->second.at(bit_name);
}

}  // namespace ldvrig::rig
