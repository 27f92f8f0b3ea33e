#ifndef LDVD_LITTLE_ENDIAN_H
#define LDVD_LITTLE_ENDIAN_H
/* Every multi-byte field of PROTOCOL.md is little-endian: written a byte at a time, so that
 * neither the target's byte order nor its alignment matters. */
#include <stdint.h>

static inline void ldvd_put_u16(uint8_t *p, uint16_t v) {
  p[0] = (uint8_t)(v & 0xFFu);
  p[1] = (uint8_t)(v >> 8);
}

static inline void ldvd_put_u32(uint8_t *p, uint32_t v) {
  p[0] = (uint8_t)(v & 0xFFu);
  p[1] = (uint8_t)((v >> 8) & 0xFFu);
  p[2] = (uint8_t)((v >> 16) & 0xFFu);
  p[3] = (uint8_t)(v >> 24);
}

static inline uint32_t ldvd_get_u32(const uint8_t *p) {
  return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

/* A float's IEEE 754 bits (reading another member of a union is defined in C11). */
static inline void ldvd_put_f32(uint8_t *p, float v) {
  union {
    float f;
    uint32_t u;
  } bits;
  bits.f = v;
  ldvd_put_u32(p, bits.u);
}

#endif
