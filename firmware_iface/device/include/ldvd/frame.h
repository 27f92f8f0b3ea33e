#ifndef LDVD_FRAME_H
#define LDVD_FRAME_H
/* The stream's 32-byte frame (PROTOCOL.md, "Frame"): sync word, version, sequence number, the
 * device's microsecond timestamp, each probe's Doppler count and signal quality, flags, the
 * frequency resolution, and the CRC-32 of bytes 0-27. Reentrant, no state. */
#include <stdint.h>

#include "ldvd/protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One measurement of the optics: what the firmware's signal processing gives the library. */
typedef struct ldvd_measurement {
  int32_t doppler1; /* probe 1's Doppler frequency, counts of the resolution; the sign is the direction */
  int32_t doppler2; /* probe 2's */
  uint8_t quality1; /* 0 none .. 255 best */
  uint8_t quality2;
  uint16_t flags; /* LDVD_FLAG_SIGNAL_LOST_1 .. LDVD_FLAG_OVER_TEMPERATURE; other bits are cleared */
} ldvd_measurement;

/* Writes frame `sequence` of measurement m, made at timestamp_us, into out[0..31]. With test_pattern,
 * the counts are sequence and -sequence (modulo 2^32) and the flag LDVD_FLAG_TEST_PATTERN is set,
 * whatever m holds. */
void ldvd_encode_frame(uint8_t out[LDVD_FRAME_SIZE], uint32_t sequence, uint32_t timestamp_us,
                       const ldvd_measurement *m, uint16_t resolution_mhz, int test_pattern);

#ifdef __cplusplus
}
#endif

#endif
