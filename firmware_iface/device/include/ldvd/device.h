#ifndef LDVD_DEVICE_H
#define LDVD_DEVICE_H
/* The LDV's side of PROTOCOL.md: the vendor requests (a STALL wherever the page says), the stream
 * (frames into the device's buffer, whole frames per 512-byte packet, the short packet that ends a
 * transfer), the buffer's drop counter and GET_STATUS. No heap, no OS, no libc: the integrator
 * gives the memory (a ldvd_device and the buffer's frames) and a port of three calls on its USB
 * stack. docs/firmware.md says how, and from which context each call may come.
 *
 * Two contexts: the measurement's (ldvd_on_measurement, ldvd_on_measurement_lost: one producer, e.g. the
 * signal processor's interrupt) and the USB one (ldvd_control, ldvd_poll, ldvd_bulk_in_done,
 * ldvd_bus_reset, ldvd_set_temperature: never two of them at once, e.g. all from the USB
 * interrupt or all from the main loop). Either may preempt the other. */
#include <stdint.h>

#include "ldvd/atomic.h"

#include "ldvd/fifo.h"
#include "ldvd/frame.h"
#include "ldvd/protocol.h"
#include "ldvd/replies.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What the firmware does for the library, on its USB stack and its clock. */
typedef struct ldvd_port {
  void *context; /* given back to each call */
  /* Queue `length` bytes (0 to 512; below 512 a short packet, 0 a zero-length one) on bulk IN 0x81.
   * Called only while the endpoint is idle; the bytes stay valid until the firmware calls
   * ldvd_bulk_in_done. Returns 0 when queued; anything else and the library tries again at the next
   * ldvd_poll. */
  int (*bulk_in_write)(void *context, const uint8_t *bytes, uint16_t length);
  /* The device's free-running microsecond clock (it wraps at 2^32): the one the measurements'
   * timestamps are on. */
  uint32_t (*micros)(void *context);
  /* SET_RATE: pace the measurements at hz from now on (the stream is stopped). Returns 0 to accept;
   * anything else refuses, and the request is answered with a STALL. May be null: the firmware then
   * reads ldvd_rate_hz before it starts its measurements. */
  int (*set_rate)(void *context, uint32_t hz);
} ldvd_port;

typedef struct ldvd_config {
  const ldvd_identity *identity; /* read for as long as the device runs */
  ldvd_port port;
  uint8_t *fifo_memory; /* fifo_frames * 32 bytes, 4-byte aligned or not */
  uint32_t fifo_frames; /* a power of two, at least 16 */
  /* How old a transfer's first frame may get before the short packet that ends it is queued, us:
   * 1 to 10000 (0 means 5000). ldvd_poll must then come at least every (10000 - flush_after_us) us
   * for PROTOCOL.md's 10 ms to hold. */
  uint32_t flush_after_us;
  uint32_t initial_rate_hz; /* 1 to identity->max_rate_hz (0 means 1000, or the maximum if lower) */
} ldvd_config;

/* A control request's setup packet. */
typedef struct ldvd_setup {
  uint8_t request_type; /* bmRequestType */
  uint8_t request;      /* bRequest */
  uint16_t value, index, length;
} ldvd_setup;

#define LDVD_STALL (-1)

#define LDVD_OK 0
#define LDVD_BAD_IDENTITY (-1)
#define LDVD_BAD_PORT (-2)
#define LDVD_BAD_FIFO (-3)
#define LDVD_BAD_TIMING (-4)

/* The device's state: the integrator's memory, the library's to read and write (use the calls). */
typedef struct ldvd_device {
  const ldvd_identity *identity;
  ldvd_port port;
  ldvd_fifo fifo;
  uint32_t flush_after_us;
  /* The USB context's. */
  uint8_t packet[LDVD_PACKET_SIZE]; /* the packet in flight */
  uint32_t packet_frames;           /* frames in it */
  uint8_t in_flight, transfer_open;
  uint32_t transfer_first_us; /* when the open transfer's first frame was found waiting (the port's clock) */
  uint32_t frames_sent, rate_hz, start_generation, consumer_generation;
  uint32_t last_micros, uptime_ms, uptime_rest_us;
  int16_t temperature_centi_c;
  /* Written by the USB context, read by the measurement's. */
  ldvd_atomic_u32 streaming, test_pattern, requested_generation;
  /* Written by the measurement's, read by the USB context. */
  ldvd_atomic_u32 frames_dropped, applied_generation, restart_at;
  /* The measurement context's. */
  uint32_t sequence, producer_generation;
} ldvd_device;

/* LDVD_OK, or which part of the configuration is wrong (LDVD_BAD_*); nothing is running then. */
int ldvd_init(ldvd_device *dev, const ldvd_config *config);

/* USB context: a control request on endpoint 0 (the vendor requests; the standard GET_DESCRIPTOR
 * too, for a stack that does not serve descriptors itself). data has room for capacity bytes: for
 * an IN request the reply is written there (64 bytes are enough). Returns the reply's length (0 for
 * an OUT request) or LDVD_STALL: the firmware then stalls endpoint 0. */
int32_t ldvd_control(ldvd_device *dev, const ldvd_setup *setup, uint8_t *data, uint16_t capacity);

/* USB context: queues the next packet when the endpoint is idle and one is due. Call it often: at
 * least every (10000 - flush_after_us) us, and after ldvd_bulk_in_done. */
void ldvd_poll(ldvd_device *dev);
/* USB context: the packet given to bulk_in_write has gone to the host. */
void ldvd_bulk_in_done(ldvd_device *dev);
/* USB context: a bus reset or a disconnect: the stream stops, the packet in flight is forgotten. */
void ldvd_bus_reset(ldvd_device *dev);
/* USB context: the temperature GET_STATUS reports, 0.01 deg C. */
void ldvd_set_temperature(ldvd_device *dev, int16_t centi_c);
/* Any context: the output rate (SET_RATE's, else the initial one). */
uint32_t ldvd_rate_hz(const ldvd_device *dev);
/* USB context: what GET_STATUS would answer now. */
ldvd_status ldvd_get_status(ldvd_device *dev);

/* Measurement context: one measurement, made at timestamp_us (the port's clock), once per output
 * period. While the host streams it becomes the next frame; when the buffer is full it is dropped
 * and counted, and its sequence number is skipped. */
void ldvd_on_measurement(ldvd_device *dev, const ldvd_measurement *m, uint32_t timestamp_us);
/* Measurement context: `count` output periods passed without a measurement (the signal processor
 * overran): counted as dropped and their sequence numbers skipped, so that the host sees the gap. */
void ldvd_on_measurement_lost(ldvd_device *dev, uint32_t count);

#ifdef __cplusplus
}
#endif

#endif
