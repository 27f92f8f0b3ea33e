#pragma once
// Register maps are data (TOML files under fixtures/maps/), not code: per quantity its address
// (PDU, 0-based, whatever the file's addressing), type, word order, scale and offset to SI and
// access; per status register its named bits. Loading validates everything and names the file
// and the key of any error, so that a user adapts a map, not code.
#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>

namespace ldvrig::rig {

// A register map or station configuration that cannot be used; the message names file and key.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class RegisterType { kU16, kI16, kU32, kI32, kF32 };
enum class WordOrder { kHighFirst, kLowFirst };  // ABCD, CDAB

struct Quantity {
  std::string name;
  int address = 0;  // PDU address, 0-based
  RegisterType type = RegisterType::kU16;
  WordOrder word_order = WordOrder::kHighFirst;
  double scale = 1.0;   // SI = raw * scale + offset
  double offset = 0.0;
  bool writable = false;
  int words() const { return type == RegisterType::kU16 || type == RegisterType::kI16 ? 1 : 2; }
};

class RegisterMap {
 public:
  static RegisterMap load(const std::filesystem::path& file);

  const std::string& device_name() const { return device_name_; }
  const Quantity& quantity(const std::string& name) const;  // throws ConfigError naming the map
  // Bit number of a named bit of a register, e.g. bit("status", "fault").
  int bit(const std::string& register_name, const std::string& bit_name) const;
  const std::map<std::string, Quantity>& quantities() const { return quantities_; }
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  std::string device_name_;
  std::map<std::string, Quantity> quantities_;
  std::map<std::string, std::map<std::string, int>> bits_;
};

}  // namespace ldvrig::rig
