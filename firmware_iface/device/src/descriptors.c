#include "ldvd/descriptors.h"

#include "ldvd/protocol.h"

const uint8_t ldvd_device_descriptor[LDVD_DEVICE_DESCRIPTOR_SIZE] = {
    18u, 0x01u,                                               /* bLength, DEVICE */
    0x00u, 0x02u,                                             /* bcdUSB 2.00 */
    0x00u, 0x00u, 0x00u,                                      /* class per interface */
    64u,                                                      /* bMaxPacketSize0 */
    (uint8_t)(LDVD_VENDOR_ID & 0xFFu), (uint8_t)(LDVD_VENDOR_ID >> 8),
    (uint8_t)(LDVD_PRODUCT_ID & 0xFFu), (uint8_t)(LDVD_PRODUCT_ID >> 8),
    0x00u, 0x01u,                                             /* bcdDevice 1.00 */
    1u, 2u, 3u,                                               /* iManufacturer, iProduct, iSerialNumber */
    1u,                                                       /* one configuration */
};

const uint8_t ldvd_configuration_descriptor[LDVD_CONFIGURATION_DESCRIPTOR_SIZE] = {
    9u, 0x02u, LDVD_CONFIGURATION_DESCRIPTOR_SIZE, 0x00u,     /* CONFIGURATION, wTotalLength */
    1u, 1u, 0u,                                               /* one interface, bConfigurationValue 1, no string */
    0x80u, 50u,                                               /* bus powered, 100 mA (2 mA units) */
    9u, 0x04u, 0u, 0u, 1u, 0xFFu, 0x00u, 0x00u, 0u,           /* INTERFACE 0, one endpoint, vendor class */
    7u, 0x05u, LDVD_STREAM_ENDPOINT, 0x02u,                   /* ENDPOINT 0x81, bulk */
    (uint8_t)(LDVD_PACKET_SIZE & 0xFFu), (uint8_t)(LDVD_PACKET_SIZE >> 8), 0u,
};

uint16_t ldvd_language_descriptor(uint8_t *out, uint16_t capacity) {
  if (capacity < 4u) return 0u;
  out[0] = 4u;
  out[1] = 0x03u;
  out[2] = (uint8_t)(LDVD_LANGUAGE_US_ENGLISH & 0xFFu);
  out[3] = (uint8_t)(LDVD_LANGUAGE_US_ENGLISH >> 8);
  return 4u;
}

uint16_t ldvd_string_descriptor(const char *ascii, uint8_t *out, uint16_t capacity) {
  uint16_t characters = 0u;
  while (characters < 126u && ascii[characters] != '\0') ++characters;
  const uint16_t length = (uint16_t)(2u + 2u * characters);
  uint16_t n = 0u;
  for (uint16_t i = 0u; i < length && n < capacity; ++i, ++n) {
    if (i == 0u) out[n] = (uint8_t)length;
    else if (i == 1u) out[n] = 0x03u;
    else if (i % 2u == 0u) out[n] = (uint8_t)ascii[(i - 2u) / 2u];
    else out[n] = 0u;
  }
  return n;
}
