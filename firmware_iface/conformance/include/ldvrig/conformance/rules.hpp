#pragma once
// The rules of PROTOCOL.md that `ldvrig ldv conformance` holds a device to, one row each: its id,
// the page's section, and what the device must do. docs/firmware.md's conformance table is this
// table (a test reads it), and the mutation test breaks each rule alone.
#include <span>
#include <string_view>

namespace ldvrig::conformance {

struct Rule {
  std::string_view id;
  std::string_view section;  // of PROTOCOL.md
  std::string_view statement;
};

std::span<const Rule> rules();
const Rule& rule(std::string_view id);  // throws std::out_of_range for an id not in the table

}  // namespace ldvrig::conformance
