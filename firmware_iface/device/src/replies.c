#include "ldvd/replies.h"

#include "little_endian.h"

/* The characters of text up to max + 1 (enough to tell "too long"), or max + 1 when a character
 * is not printable ASCII. */
static uint32_t printable_length(const char *text, uint32_t max) {
  uint32_t n = 0u;
  while (n <= max && text[n] != '\0') {
    const unsigned char c = (unsigned char)text[n];
    if (c < 0x20u || c > 0x7Eu) return max + 1u;
    ++n;
  }
  return n;
}

/* An ASCII field of `size` bytes, NUL-padded. */
static void put_text(uint8_t *p, const char *text, uint32_t size) {
  uint32_t i = 0u;
  for (; i < size && text[i] != '\0'; ++i) p[i] = (uint8_t)text[i];
  for (; i < size; ++i) p[i] = 0u;
}

int ldvd_identity_valid(const ldvd_identity *id) {
  if (id == 0 || id->manufacturer == 0 || id->product == 0 || id->serial == 0 || id->firmware_version == 0) return 0;
  const uint32_t serial = printable_length(id->serial, LDVD_SERIAL_MAX);
  if (serial == 0u || serial > LDVD_SERIAL_MAX) return 0;
  if (printable_length(id->firmware_version, LDVD_FIRMWARE_VERSION_MAX) > LDVD_FIRMWARE_VERSION_MAX) return 0;
  if (printable_length(id->manufacturer, 126u) > 126u || printable_length(id->product, 126u) > 126u) return 0;
  return id->max_rate_hz >= 1u && id->resolution_mhz >= 1u;
}

void ldvd_encode_identity(const ldvd_identity *id, uint8_t out[LDVD_IDENTITY_SIZE]) {
  out[0] = (uint8_t)LDVD_PROTOCOL_MAJOR;
  out[1] = (uint8_t)LDVD_PROTOCOL_MINOR;
  ldvd_put_u16(out + 2, id->hardware_revision);
  put_text(out + 4, id->serial, LDVD_SERIAL_MAX);
  put_text(out + 20, id->firmware_version, LDVD_FIRMWARE_VERSION_MAX);
  ldvd_put_f32(out + 36, id->wavelength_nm);
  ldvd_put_f32(out + 40, id->design_inclination_deg);
  ldvd_put_f32(out + 44, id->factory_dtheta1_deg);
  ldvd_put_f32(out + 48, id->factory_dtheta2_deg);
  ldvd_put_f32(out + 52, id->factory_scale);
  ldvd_put_u32(out + 56, id->max_rate_hz);
  ldvd_put_u32(out + 60, id->resolution_mhz);
}

void ldvd_encode_status(const ldvd_status *s, uint8_t out[LDVD_STATUS_SIZE]) {
  ldvd_put_u32(out + 0, s->frames_sent);
  ldvd_put_u32(out + 4, s->frames_dropped);
  ldvd_put_u32(out + 8, s->rate_hz);
  ldvd_put_u16(out + 12, s->flags);
  ldvd_put_u16(out + 14, (uint16_t)s->temperature_centi_c);
  ldvd_put_u32(out + 16, s->uptime_ms);
  for (uint32_t i = 20u; i < LDVD_STATUS_SIZE; ++i) out[i] = 0u;
}
