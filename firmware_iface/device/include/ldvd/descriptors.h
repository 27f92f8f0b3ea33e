#ifndef LDVD_DESCRIPTORS_H
#define LDVD_DESCRIPTORS_H
/* The USB descriptors of PROTOCOL.md section 1: the device (1209:0001, high speed, EP0 of 64
 * bytes, strings 1-3), its one configuration (bus powered, 100 mA) with interface 0 (vendor class)
 * and the bulk IN endpoint 0x81 of 512 bytes. For a USB stack that asks for them (TinyUSB's
 * tud_descriptor_*_cb, a vendor HAL's tables); ldvd_control serves them too. */
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define LDVD_DEVICE_DESCRIPTOR_SIZE 18u
#define LDVD_CONFIGURATION_DESCRIPTOR_SIZE 25u /* configuration, interface, endpoint */
#define LDVD_LANGUAGE_US_ENGLISH 0x0409u

extern const uint8_t ldvd_device_descriptor[LDVD_DEVICE_DESCRIPTOR_SIZE];
extern const uint8_t ldvd_configuration_descriptor[LDVD_CONFIGURATION_DESCRIPTOR_SIZE];

/* String descriptor 0 (the languages: US English only) into out; returns its length, 4, or 0 when
 * capacity is below 4. */
uint16_t ldvd_language_descriptor(uint8_t *out, uint16_t capacity);

/* The string descriptor (UTF-16LE) of ASCII text (at most 126 characters) into out, cut to
 * capacity; returns the bytes written. */
uint16_t ldvd_string_descriptor(const char *ascii, uint8_t *out, uint16_t capacity);

#ifdef __cplusplus
}
#endif

#endif
