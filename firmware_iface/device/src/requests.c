#include <stdatomic.h>

#include "ldvd/descriptors.h"
#include "ldvd/device.h"

#include "device_internal.h"

#define GET_DESCRIPTOR 0x06u
#define REQUEST_TYPE_STANDARD_IN 0x80u

/* A reply of `size` bytes the host asked for whole (wLength is the table's), with room for it. */
static int reply_fits(const ldvd_setup *s, uint16_t capacity, uint32_t size) {
  return s->value == 0u && s->index == 0u && s->length == size && capacity >= size;
}

static uint16_t smaller(uint16_t a, uint16_t b) { return a < b ? a : b; }

/* GET_DESCRIPTOR: up to wLength bytes of the descriptor, as USB 2.0 section 9.4.3 asks. */
static int32_t get_descriptor(const ldvd_device *dev, const ldvd_setup *s, uint8_t *data, uint16_t capacity) {
  const uint16_t room = smaller(s->length, capacity);
  const uint8_t type = (uint8_t)(s->value >> 8), index = (uint8_t)(s->value & 0xFFu);
  const uint8_t *table = 0;
  uint16_t size = 0u;
  if (type == 0x01u && index == 0u) {
    table = ldvd_device_descriptor;
    size = LDVD_DEVICE_DESCRIPTOR_SIZE;
  } else if (type == 0x02u && index == 0u) {
    table = ldvd_configuration_descriptor;
    size = LDVD_CONFIGURATION_DESCRIPTOR_SIZE;
  } else if (type == 0x03u) {
    switch (index) {
      case 0u: return room < 4u ? LDVD_STALL : ldvd_language_descriptor(data, room);
      case 1u: return ldvd_string_descriptor(dev->identity->manufacturer, data, room);
      case 2u: return ldvd_string_descriptor(dev->identity->product, data, room);
      case 3u: return ldvd_string_descriptor(dev->identity->serial, data, room);
      default: return LDVD_STALL;
    }
  } else {
    return LDVD_STALL;
  }
  const uint16_t n = smaller(room, size);
  for (uint16_t i = 0u; i < n; ++i) data[i] = table[i];
  return n;
}

static int32_t vendor_in(ldvd_device *dev, const ldvd_setup *s, uint8_t *data, uint16_t capacity) {
  switch (s->request) {
    case LDVD_IDENTIFY:
      if (!reply_fits(s, capacity, LDVD_IDENTITY_SIZE)) return LDVD_STALL;
      ldvd_encode_identity(dev->identity, data);
      return (int32_t)LDVD_IDENTITY_SIZE;
    case LDVD_GET_STATUS: {
      if (!reply_fits(s, capacity, LDVD_STATUS_SIZE)) return LDVD_STALL;
      const ldvd_status status = ldvd_get_status(dev);
      ldvd_encode_status(&status, data);
      return (int32_t)LDVD_STATUS_SIZE;
    }
    default: return LDVD_STALL;
  }
}

static int32_t vendor_out(ldvd_device *dev, const ldvd_setup *s) {
  if (s->length != 0u) return LDVD_STALL; /* no request of the page carries data */
  const int streaming = atomic_load_explicit(&dev->streaming, memory_order_relaxed) != 0u;
  switch (s->request) {
    case LDVD_START_STREAM:
      if (s->value != 0u || s->index != 0u) return LDVD_STALL;
      if (!streaming) {
        /* The measurement context starts the new stream from sequence 0 at its next call; until it
         * has, ldvd_poll sends nothing (no frame of the last stream after this request). */
        dev->start_generation += 1u;
        atomic_store_explicit(&dev->requested_generation, dev->start_generation, memory_order_release);
        atomic_store_explicit(&dev->streaming, 1u, memory_order_release);
      }
      return 0;
    case LDVD_STOP_STREAM:
      if (s->value != 0u || s->index != 0u) return LDVD_STALL;
      atomic_store_explicit(&dev->streaming, 0u, memory_order_release);
      return 0;
    case LDVD_SET_RATE: {
      const uint32_t hz = (uint32_t)s->value | ((uint32_t)s->index << 16);
      if (streaming || hz == 0u || hz > dev->identity->max_rate_hz) return LDVD_STALL;
      if (dev->port.set_rate != 0 && dev->port.set_rate(dev->port.context, hz) != 0) return LDVD_STALL;
      dev->rate_hz = hz;
      return 0;
    }
    case LDVD_SET_TEST_PATTERN:
      if (s->value > 1u || s->index != 0u) return LDVD_STALL;
      atomic_store_explicit(&dev->test_pattern, s->value, memory_order_release);
      return 0;
    default: return LDVD_STALL;
  }
}

int32_t ldvd_control(ldvd_device *dev, const ldvd_setup *setup, uint8_t *data, uint16_t capacity) {
  switch (setup->request_type) {
    case REQUEST_TYPE_STANDARD_IN:
      return setup->request == GET_DESCRIPTOR ? get_descriptor(dev, setup, data, capacity) : LDVD_STALL;
    case LDVD_REQUEST_TYPE_IN: return vendor_in(dev, setup, data, capacity);
    case LDVD_REQUEST_TYPE_OUT: return vendor_out(dev, setup);
    default: return LDVD_STALL;
  }
}
