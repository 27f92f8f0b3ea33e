/* The bytes PROTOCOL.md gives: the CRC's check value, the frame's, the identity's and the status's
 * layouts offset by offset, the descriptors of section 1. */
#include "ldvd/crc32.h"
#include "ldvd/descriptors.h"
#include "ldvd/frame.h"
#include "ldvd/replies.h"
#include "tests.h"

static uint32_t u32_at(const uint8_t *p) {
  return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}
static uint32_t u16_at(const uint8_t *p) { return (uint32_t)p[0] | ((uint32_t)p[1] << 8); }

void test_crc_check_value(void) {
  const uint8_t digits[9] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  CHECK_EQ(ldvd_crc32(digits, 9u), 0xCBF43926u);
  CHECK_EQ(ldvd_crc32(digits, 0u), 0u);
  const uint8_t zero = 0u;
  CHECK_EQ(ldvd_crc32(&zero, 1u), 0xD202EF8Du);
}

void test_frame_layout(void) {
  uint8_t f[LDVD_FRAME_SIZE];
  const ldvd_measurement m = {-123456, 654321, 201u, 17u, LDVD_FLAG_SIGNAL_LOST_2 | LDVD_FLAG_OVER_TEMPERATURE};
  ldvd_encode_frame(f, 0x01020304u, 0xFFFFFFF0u, &m, 1000u, 0);
  CHECK_EQ(f[0], 0x5Au);
  CHECK_EQ(f[1], 0xA5u);
  CHECK_EQ(f[2], 1u);
  CHECK_EQ(f[3], 0u);
  CHECK_EQ(u32_at(f + 4), 0x01020304u);
  CHECK_EQ(f[4], 0x04u); /* little-endian */
  CHECK_EQ(u32_at(f + 8), 0xFFFFFFF0u);
  CHECK_EQ(u32_at(f + 12), (uint32_t)-123456);
  CHECK_EQ(u32_at(f + 16), 654321u);
  CHECK_EQ(f[20], 201u);
  CHECK_EQ(f[21], 17u);
  CHECK_EQ(u16_at(f + 22), LDVD_FLAG_SIGNAL_LOST_2 | LDVD_FLAG_OVER_TEMPERATURE);
  CHECK_EQ(u16_at(f + 24), 1000u);
  CHECK_EQ(u16_at(f + 26), 0u);
  CHECK_EQ(u32_at(f + 28), ldvd_crc32(f, 28u));
}

void test_frame_flags_the_page_does_not_define_are_zero(void) {
  uint8_t f[LDVD_FRAME_SIZE];
  const ldvd_measurement m = {1, 2, 3u, 4u, 0xFFFFu};
  ldvd_encode_frame(f, 0u, 0u, &m, 1u, 0);
  /* The test-pattern flag is the library's to set, and bits 6-15 are reserved. */
  CHECK_EQ(u16_at(f + 22), 0x001Fu);
}

void test_frame_test_pattern(void) {
  uint8_t f[LDVD_FRAME_SIZE];
  const ldvd_measurement m = {999, 999, 5u, 6u, LDVD_FLAG_SATURATED_1};
  ldvd_encode_frame(f, 7u, 0u, &m, 1000u, 1);
  CHECK_EQ(u32_at(f + 12), 7u);
  CHECK_EQ(u32_at(f + 16), (uint32_t)-7);
  CHECK_EQ(u16_at(f + 22), LDVD_FLAG_SATURATED_1 | LDVD_FLAG_TEST_PATTERN);
  /* The counts wrap as the sequence does: no overflow at 2^31. */
  ldvd_encode_frame(f, 0x80000000u, 0u, &m, 1000u, 1);
  CHECK_EQ(u32_at(f + 12), 0x80000000u);
  CHECK_EQ(u32_at(f + 16), 0x80000000u);
}

void test_identity_layout(void) {
  uint8_t id[LDVD_IDENTITY_SIZE];
  ldvd_encode_identity(&fake_identity, id);
  CHECK_EQ(id[0], 1u);
  CHECK_EQ(id[1], 0u);
  CHECK_EQ(u16_at(id + 2), 7u);
  CHECK(id[4] == 'L' && id[16] == '1' && id[17] == 0u && id[19] == 0u); /* "LDV-TEST-0001", NUL-padded */
  CHECK(id[20] == '2' && id[24] == '4' && id[25] == 0u && id[35] == 0u);
  CHECK_EQ(u32_at(id + 36), 0x44050000u); /* 532.0f */
  CHECK_EQ(u32_at(id + 40), 0x428C0000u); /* 70.0f */
  CHECK_EQ(u32_at(id + 44), 0x3E800000u); /* 0.25f */
  CHECK_EQ(u32_at(id + 48), 0xBF000000u); /* -0.5f */
  CHECK_EQ(u32_at(id + 56), 50000u);
  CHECK_EQ(u32_at(id + 60), 1000u);
}

void test_identity_validity(void) {
  CHECK(ldvd_identity_valid(&fake_identity));
  ldvd_identity id = fake_identity;
  id.serial = "";
  CHECK(!ldvd_identity_valid(&id));
  id.serial = "LDV-0123456789ABC"; /* 17 characters */
  CHECK(!ldvd_identity_valid(&id));
  id.serial = "LDV-0123456789AB";  /* 16 */
  CHECK(ldvd_identity_valid(&id));
  id.serial = "LDV\t1";
  CHECK(!ldvd_identity_valid(&id));
  id = fake_identity;
  id.firmware_version = "1.2.3-with-a-long-tail";
  CHECK(!ldvd_identity_valid(&id));
  id = fake_identity;
  id.max_rate_hz = 0u;
  CHECK(!ldvd_identity_valid(&id));
  id = fake_identity;
  id.resolution_mhz = 0u;
  CHECK(!ldvd_identity_valid(&id));
  id = fake_identity;
  id.product = 0;
  CHECK(!ldvd_identity_valid(&id));
}

void test_status_layout(void) {
  uint8_t s[LDVD_STATUS_SIZE];
  for (uint32_t i = 0u; i < LDVD_STATUS_SIZE; ++i) s[i] = 0xEEu;
  const ldvd_status status = {100u, 3u, 2000u, LDVD_STATUS_STREAMING | LDVD_STATUS_TEST_PATTERN, -1250, 86400000u};
  ldvd_encode_status(&status, s);
  CHECK_EQ(u32_at(s + 0), 100u);
  CHECK_EQ(u32_at(s + 4), 3u);
  CHECK_EQ(u32_at(s + 8), 2000u);
  CHECK_EQ(u16_at(s + 12), 3u);
  CHECK_EQ(u16_at(s + 14), 0x10000u - 1250u);
  CHECK_EQ(u32_at(s + 16), 86400000u);
  for (uint32_t i = 20u; i < LDVD_STATUS_SIZE; ++i) CHECK_EQ(s[i], 0u);
}

void test_descriptors(void) {
  const uint8_t *d = ldvd_device_descriptor;
  CHECK_EQ(d[0], 18u);
  CHECK_EQ(d[1], 1u);
  CHECK_EQ(u16_at(d + 2), 0x0200u);
  CHECK_EQ(d[4], 0u);
  CHECK_EQ(d[7], 64u);
  CHECK_EQ(u16_at(d + 8), 0x1209u);
  CHECK_EQ(u16_at(d + 10), 0x0001u);
  CHECK(d[14] == 1u && d[15] == 2u && d[16] == 3u && d[17] == 1u);
  const uint8_t *c = ldvd_configuration_descriptor;
  CHECK_EQ(u16_at(c + 2), LDVD_CONFIGURATION_DESCRIPTOR_SIZE);
  CHECK(c[4] == 1u && c[5] == 1u && c[7] == 0x80u && c[8] == 50u);
  CHECK(c[9] == 9u && c[10] == 4u && c[12] == 0u && c[13] == 1u && c[14] == 0xFFu);
  CHECK(c[18] == 7u && c[19] == 5u && c[20] == 0x81u && c[21] == 2u);
  CHECK_EQ(u16_at(c + 22), 512u);
}

void test_string_descriptor(void) {
  uint8_t s[40];
  CHECK_EQ(ldvd_string_descriptor("LDV-7", s, 40u), 12u);
  CHECK(s[0] == 12u && s[1] == 3u && s[2] == 'L' && s[3] == 0u && s[10] == '7' && s[11] == 0u);
  CHECK_EQ(ldvd_string_descriptor("LDV-7", s, 5u), 5u); /* cut to what the host asked for */
  CHECK_EQ(ldvd_language_descriptor(s, 40u), 4u);
  CHECK(s[0] == 4u && s[1] == 3u && u16_at(s + 2) == 0x0409u);
  CHECK_EQ(ldvd_language_descriptor(s, 3u), 0u);
}
