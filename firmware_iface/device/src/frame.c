#include "ldvd/frame.h"

#include "ldvd/crc32.h"
#include "little_endian.h"

void ldvd_encode_frame(uint8_t out[LDVD_FRAME_SIZE], uint32_t sequence, uint32_t timestamp_us,
                       const ldvd_measurement *m, uint16_t resolution_mhz, int test_pattern) {
  /* The counts as their two's-complement bits: int32 to uint32 is defined modulo 2^32. */
  uint32_t count1 = (uint32_t)m->doppler1, count2 = (uint32_t)m->doppler2;
  uint16_t flags = (uint16_t)(m->flags & (LDVD_FLAGS_DEFINED & ~LDVD_FLAG_TEST_PATTERN));
  if (test_pattern) {
    count1 = sequence;
    count2 = 0u - sequence;
    flags = (uint16_t)(flags | LDVD_FLAG_TEST_PATTERN);
  }
  out[0] = 0x5Au;
  out[1] = 0xA5u;
  out[2] = (uint8_t)LDVD_PROTOCOL_MAJOR;
  out[3] = (uint8_t)LDVD_PROTOCOL_MINOR;
  ldvd_put_u32(out + 4, sequence);
  ldvd_put_u32(out + 8, timestamp_us);
  ldvd_put_u32(out + 12, count1);
  ldvd_put_u32(out + 16, count2);
  out[20] = m->quality1;
  out[21] = m->quality2;
  ldvd_put_u16(out + 22, flags);
  ldvd_put_u16(out + 24, resolution_mhz);
  out[26] = 0u;
  out[27] = 0u;
  ldvd_put_u32(out + 28, ldvd_crc32(out, 28u));
}
