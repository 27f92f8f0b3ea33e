#include "ldvrig/rig/registers/register_map.hpp"

#include "ldvrig/rig/files/toml_file.hpp"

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

Flag parse_flag(const toml::node& node, const std::filesystem::path& f, const std::string& key) {
  Flag flag;
  if (const auto n = node.value<int64_t>()) {
    if (*n < 0 || *n > 15) fail(f, key, "must be a bit number 0..15");
    flag.lsb = static_cast<int>(*n);
    return flag;
  }
  const toml::table* t = node.as_table();
  if (t == nullptr) fail(f, key, "must be a bit number 0..15 or a field { lsb = .., width = .., value = .. }");
  const auto lsb = (*t)["lsb"].value<int64_t>(), width = (*t)["width"].value<int64_t>(), value = (*t)["value"].value<int64_t>();
  if (!lsb || *lsb < 0 || *lsb > 15) fail(f, key + ".lsb", "must be a bit number 0..15");
  if (!width || *width < 1 || *lsb + *width > 16) fail(f, key + ".width", "must be 1.." + std::to_string(16 - *lsb) + " bits");
  if (!value || *value < 0 || *value >= (int64_t{1} << *width))
    fail(f, key + ".value", "must fit in " + std::to_string(*width) + " bits");
  flag.lsb = static_cast<int>(*lsb);
  flag.width = static_cast<int>(*width);
  flag.value = static_cast<unsigned>(*value);
  return flag;
}

// The sections keyed by a register's quantity name ([bits.status], [fault_codes.fault_code]): each
// must name a quantity of this map and be a table of what the section holds.
template <class PerRegister>
void for_each_register_table(const toml::table& t, const char* section, const char* holds,
                             const std::map<std::string, Quantity>& quantities, const std::filesystem::path& file,
                             PerRegister per_register) {
  const toml::table* tables = t[section].as_table();
  if (tables == nullptr) return;
  for (const auto& [reg, node] : *tables) {
    const std::string name(reg.str()), key = std::string(section) + "." + name;
    if (!quantities.contains(name)) fail(file, key, "names no quantity of this map");
    const toml::table* table = node.as_table();
    if (table == nullptr) fail(file, key, std::string("must be ") + holds);
    per_register(name, key, *table);
  }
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
  // Present but not an integer ("6", 6.0) is an error too, not the default.
  const auto write_node = t["device"]["write_function"];
  const std::optional<int64_t> write_function = write_node ? write_node.value_exact<int64_t>() : std::optional<int64_t>(16);
  if (write_function != 6 && write_function != 16)
    fail(file, "device.write_function", "must be 16 (write multiple registers) or 6 (write single register)");
  m.write_function_ = static_cast<int>(*write_function);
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
    if (v["mask"]) {
      const auto mask = v["mask"].value<int64_t>();
      if (!mask || *mask <= 0 || *mask > 0xFFFF || x.type != RegisterType::kU16)
        fail(file, key + ".mask", "must be 1..0xFFFF, on a u16 quantity");
      x.mask = static_cast<std::uint16_t>(*mask);
    }
    const std::string access = v["access"].value_or<std::string>("r");
    if (access != "r" && access != "rw") fail(file, key + ".access", "must be \"r\" or \"rw\"");
    x.writable = access == "rw";
    m.quantities_[x.name] = x;
  }
  for_each_register_table(t, "bits", "a table of flags", m.quantities_, file,
                          [&](const std::string& reg, const std::string& key, const toml::table& flags) {
                            for (const auto& [flag_name, flag_node] : flags)
                              m.flags_[reg][std::string(flag_name.str())] =
                                  parse_flag(flag_node, file, key + "." + std::string(flag_name.str()));
                          });
  for_each_register_table(t, "fault_codes", "a table of \"code\" = \"meaning\"", m.quantities_, file,
                          [&](const std::string& reg, const std::string& key, const toml::table& codes) {
                            for (const auto& [code, text] : codes) {
                              const std::string code_key = key + "." + std::string(code.str());
                              int n = -1;
                              try {
                                n = std::stoi(std::string(code.str()));
                              } catch (const std::exception&) {
                              }
                              if (n < 0 || n > 65535) fail(file, code_key, "the key must be a code 0..65535");
                              const auto meaning = text.value<std::string>();
                              if (!meaning) fail(file, code_key, "must be a string saying what the code means");
                              m.fault_texts_[reg][n] = *meaning;
                            }
                          });
  return m;
}

const Quantity& RegisterMap::quantity(const std::string& name) const {
  const auto it = quantities_.find(name);
  if (it == quantities_.end()) throw ConfigError(file_.string() + ": no quantity '" + name + "' in this map");
  return it->second;
}

const Flag& RegisterMap::flag(const std::string& register_name, const std::string& flag_name) const {
  if (!has_flag(register_name, flag_name))
    throw ConfigError(file_.string() + ": no flag '" + flag_name + "' of '" + register_name + "' in this map");
  return flags_.at(register_name).at(flag_name);
}

bool RegisterMap::has_flag(const std::string& register_name, const std::string& flag_name) const {
  const auto r = flags_.find(register_name);
  return r != flags_.end() && r->second.contains(flag_name);
}

std::string RegisterMap::fault_text(const std::string& register_name, int code) const {
  const auto r = fault_texts_.find(register_name);
  if (r != fault_texts_.end()) {
    const auto c = r->second.find(code);
    if (c != r->second.end()) return "code " + std::to_string(code) + ", " + c->second;
  }
  return "code " + std::to_string(code);
}

}  // namespace ldvrig::rig
