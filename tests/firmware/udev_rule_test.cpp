// The udev rule that ships with ldvrig names the device that PROTOCOL.md and the host driver name.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <string>

#include "ldvrig/firmware_iface/protocol.hpp"

namespace fw = ldvrig::firmware_iface;

TEST(LdvUdevRule, MatchesTheProtocolsVendorAndProduct) {
  std::ifstream in(LDVRIG_UDEV_RULE);
  ASSERT_TRUE(in) << LDVRIG_UDEV_RULE;
  int rules = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    ++rules;
    EXPECT_NE(line.find(fmt::format("ATTR{{idVendor}}==\"{:04x}\"", fw::kVendorId)), std::string::npos) << line;
    EXPECT_NE(line.find(fmt::format("ATTR{{idProduct}}==\"{:04x}\"", fw::kProductId)), std::string::npos) << line;
    EXPECT_NE(line.find("TAG+=\"uaccess\""), std::string::npos) << line;
    EXPECT_NE(line.find("MODE=\"0660\""), std::string::npos) << line;  // never world-writable
  }
  EXPECT_EQ(rules, 1);
}
