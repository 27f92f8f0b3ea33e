// PROTOCOL.md's tables against both sides of the cable: the vendor requests, the identity, the
// status and the frame, row by row as the page gives them (offset, size, type), read from the page
// and held against the device library (firmware_iface/device) and the host's codec. A row the test
// does not know fails it, so that the page, the device and the host cannot drift apart.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "ldvd/device.h"
#include "ldvd/frame.h"
#include "ldvd/replies.h"
#include "ldvrig/firmware_iface/frame_codec.hpp"
#include "ldvrig/firmware_iface/protocol.hpp"

namespace {

using namespace ldvrig::firmware_iface;

struct Row {
  std::vector<std::string> cells;
};

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// The rows of the first table after the heading that starts with `heading`.
std::vector<Row> table_after(const std::string& heading) {
  std::ifstream page(LDVRIG_PROTOCOL_MD);
  EXPECT_TRUE(page) << LDVRIG_PROTOCOL_MD;
  std::vector<Row> rows;
  bool found = false, in_table = false;
  for (std::string line; std::getline(page, line);) {
    if (!found) {
      found = line.starts_with(heading);
      continue;
    }
    if (!line.starts_with("|")) {
      if (in_table) break;
      continue;
    }
    in_table = true;
    Row r;
    std::size_t at = 1;
    for (std::size_t next; (next = line.find('|', at)) != std::string::npos; at = next + 1) r.cells.push_back(trim(line.substr(at, next - at)));
    if (r.cells.empty() || r.cells[0].starts_with("---") || r.cells[0] == "offset" || r.cells[0] == "bRequest") continue;
    rows.push_back(r);
  }
  EXPECT_FALSE(rows.empty()) << "no table after " << heading;
  return rows;
}

std::uint64_t le(const std::uint8_t* p, std::size_t size) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < size; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

std::uint32_t bits_of(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

// Each row of a layout table: its field known by the start of its text, and its bytes as expected.
struct Field {
  std::string starts;
  std::uint64_t value;  // little-endian number of the row's size; ASCII fields: their first 8 bytes
};

void expect_layout(const std::string& heading, const std::uint8_t* bytes, std::size_t size, const std::vector<Field>& fields) {
  std::size_t covered = 0;
  for (const Row& r : table_after(heading)) {
    ASSERT_EQ(r.cells.size(), 4u) << heading;
    const std::size_t offset = std::stoul(r.cells[0]), n = std::stoul(r.cells[1]);
    const std::string& field = r.cells[3];
    ASSERT_LE(offset + n, size) << field;
    EXPECT_EQ(offset, covered) << "a gap or overlap before " << field;
    covered = offset + n;
    const Field* known = nullptr;
    for (const Field& f : fields)
      if (field.starts_with(f.starts)) known = &f;
    ASSERT_NE(known, nullptr) << heading << ": a row the test does not know: " << field;
    EXPECT_EQ(le(bytes + offset, std::min<std::size_t>(n, 8)), known->value) << heading << ": " << field << " at " << offset;
  }
  EXPECT_EQ(covered, size) << heading;
}

const ldvd_identity kIdentity = {"maker", "product", "LDV-DOC-01", "3.2.1", 0x0A0B, 532.5f, 70.25f, 0.125f, -0.25f, 0.0625f, 40000u, 250u};

TEST(ProtocolDoc, TheVendorRequestTableIsWhatTheDeviceAndTheHostDo) {
  const std::map<std::string, std::uint8_t> device{{"IDENTIFY", LDVD_IDENTIFY},       {"START_STREAM", LDVD_START_STREAM},
                                                   {"STOP_STREAM", LDVD_STOP_STREAM}, {"SET_RATE", LDVD_SET_RATE},
                                                   {"GET_STATUS", LDVD_GET_STATUS},   {"SET_TEST_PATTERN", LDVD_SET_TEST_PATTERN}};
  const std::map<std::string, Request> host{{"IDENTIFY", Request::kIdentify},      {"START_STREAM", Request::kStartStream},
                                            {"STOP_STREAM", Request::kStopStream}, {"SET_RATE", Request::kSetRate},
                                            {"GET_STATUS", Request::kGetStatus},   {"SET_TEST_PATTERN", Request::kSetTestPattern}};
  const auto rows = table_after("## 2. Vendor requests");
  ASSERT_EQ(rows.size(), device.size());
  static std::uint8_t fifo[64 * LDVD_FRAME_SIZE];
  for (const Row& r : rows) {
    ASSERT_EQ(r.cells.size(), 6u);
    const std::string& name = r.cells[1];
    ASSERT_TRUE(device.contains(name)) << name;
    const auto code = static_cast<std::uint8_t>(std::stoul(r.cells[0], nullptr, 16));
    EXPECT_EQ(device.at(name), code) << name;
    EXPECT_EQ(static_cast<std::uint8_t>(host.at(name)), code) << name;
    const auto type = static_cast<std::uint8_t>(std::stoul(r.cells[2], nullptr, 16));
    // The device answers the row as the page writes it: an IN row with the bytes the data column gives.
    ldvd_device dev{};
    ldvd_config config{};
    config.identity = &kIdentity;
    config.port.bulk_in_write = [](void*, const std::uint8_t*, std::uint16_t) { return 0; };
    config.port.micros = [](void*) { return 0u; };
    config.fifo_memory = fifo;
    config.fifo_frames = 64;
    ASSERT_EQ(ldvd_init(&dev, &config), LDVD_OK);
    std::uint8_t data[64];
    const std::uint16_t length = type == kRequestTypeIn ? static_cast<std::uint16_t>(std::stoul(r.cells[5])) : 0;
    const std::uint16_t value = name == "SET_RATE" ? 1000 : name == "SET_TEST_PATTERN" ? 1 : 0;
    const ldvd_setup setup{type, code, value, 0, length};
    EXPECT_EQ(ldvd_control(&dev, &setup, data, sizeof data), static_cast<std::int32_t>(length)) << name;
    const ldvd_setup reversed{static_cast<std::uint8_t>(type ^ 0x80U), code, value, 0, length};
    EXPECT_EQ(ldvd_control(&dev, &reversed, data, sizeof data), LDVD_STALL) << name << " the other way";
  }
}

TEST(ProtocolDoc, TheIdentityTableIsTheDevicesAndTheHostsIdentity) {
  std::uint8_t b[LDVD_IDENTITY_SIZE];
  ldvd_encode_identity(&kIdentity, b);
  const std::vector<Field> fields{
      {"protocol major", 1}, {"protocol minor", 0}, {"hardware revision", 0x0A0B},
      {"serial number", le(reinterpret_cast<const std::uint8_t*>("LDV-DOC-"), 8)},
      {"firmware version", le(reinterpret_cast<const std::uint8_t*>("3.2.1\0\0\0"), 8)},
      {"laser wavelength", bits_of(532.5f)}, {"design inclination", bits_of(70.25f)},
      {"factory calibration: dtheta_1", bits_of(0.125f)}, {"factory calibration: dtheta_2", bits_of(-0.25f)},
      {"factory calibration: scale", bits_of(0.0625f)}, {"highest output rate", 40000}, {"Doppler frequency resolution", 250},
  };
  expect_layout("### Identity", b, sizeof b, fields);
  const Identity host = Identity::decode(b);
  EXPECT_EQ(host.serial, "LDV-DOC-01");
  EXPECT_EQ(host.firmware_version, "3.2.1");
  EXPECT_EQ(host.max_rate_hz, 40000u);
  EXPECT_EQ(host.frequency_lsb_mhz, 250u);
  EXPECT_FLOAT_EQ(host.factory_dtheta2_deg, -0.25f);
}

TEST(ProtocolDoc, TheStatusTableIsTheDevicesAndTheHostsStatus) {
  const ldvd_status s{123456, 789, 20000, LDVD_STATUS_STREAMING | LDVD_STATUS_TEST_PATTERN, -1234, 98765};
  std::uint8_t b[LDVD_STATUS_SIZE];
  ldvd_encode_status(&s, b);
  const std::vector<Field> fields{{"frames sent", 123456}, {"frames dropped", 789}, {"output rate", 20000}, {"flags", 3},
                                  {"temperature", static_cast<std::uint16_t>(-1234)}, {"uptime", 98765}, {"reserved", 0}};
  expect_layout("### Status", b, sizeof b, fields);
  const DeviceStatus host = DeviceStatus::decode(b);
  EXPECT_TRUE(host.streaming && host.test_pattern);
  EXPECT_DOUBLE_EQ(host.temperature_c, -12.34);
}

TEST(ProtocolDoc, TheFrameTableIsTheDevicesFrameAndTheHostsAlike) {
  const ldvd_measurement m{-5000000, 4999000, 201, 202, LDVD_FLAG_SATURATED_1 | LDVD_FLAG_OVER_TEMPERATURE};
  std::uint8_t b[LDVD_FRAME_SIZE];
  ldvd_encode_frame(b, 0x01020304, 0xA0B0C0D0, &m, 1000, 0);
  const std::vector<Field> fields{
      {"sync", 0xA55A}, {"protocol major", 1}, {"protocol minor", 0}, {"sequence number", 0x01020304},
      {"device timestamp", 0xA0B0C0D0}, {"probe 1 Doppler", static_cast<std::uint32_t>(-5000000)}, {"probe 2 Doppler", 4999000},
      {"probe 1 signal quality", 201}, {"probe 2 signal quality", 202}, {"flags", LDVD_FLAG_SATURATED_1 | LDVD_FLAG_OVER_TEMPERATURE},
      {"frequency resolution", 1000}, {"reserved", 0}, {"CRC-32 of bytes 0-27", le(b + 28, 4)},
  };
  expect_layout("### Frame", b, sizeof b, fields);
  // The host's encoder makes the same 32 bytes, and its CRC is the device's.
  Frame f;
  f.sequence = 0x01020304;
  f.device_time_us = 0xA0B0C0D0;
  f.doppler1 = m.doppler1;
  f.doppler2 = m.doppler2;
  f.quality1 = 201;
  f.quality2 = 202;
  f.flags = m.flags;
  const auto host = encode_frame(f);
  EXPECT_TRUE(std::equal(host.begin(), host.end(), b));
  EXPECT_EQ(crc32_of({b, 28}), le(b + 28, 4));
}

}  // namespace
