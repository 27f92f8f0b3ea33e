#ifndef LDVD_CRC32_H
#define LDVD_CRC32_H
/* CRC-32/ISO-HDLC (Ethernet's, zlib's): polynomial 0x04C11DB7 reflected, initial value and final
 * XOR 0xFFFFFFFF; the CRC of the ASCII bytes "123456789" is 0xCBF43926. A nibble table (64 bytes of
 * flash): two lookups a byte. Reentrant, no state. */
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

uint32_t ldvd_crc32(const uint8_t *bytes, size_t length);

#ifdef __cplusplus
}
#endif

#endif
