#ifndef LDVD_TESTS_FAKE_PORT_H
#define LDVD_TESTS_FAKE_PORT_H
/* A port for the tests: a clock they set, and a bulk endpoint that keeps the packets written to it
 * until the test says each is done. */
#include <stdint.h>

#include "ldvd/device.h"

#define FAKE_PORT_PACKETS 64u

typedef struct fake_port {
  uint32_t now_us;
  uint32_t packets;                         /* written so far */
  uint16_t lengths[FAKE_PORT_PACKETS];      /* of each */
  uint8_t bytes[FAKE_PORT_PACKETS][LDVD_PACKET_SIZE];
  int refuse_writes;                        /* the stack is busy: bulk_in_write fails */
  uint32_t rate_set;                        /* the last set_rate */
  int refuse_rate;
} fake_port;

/* A device on a fresh fake port with a buffer of fifo_frames (at most 256) and the test identity. */
void fake_device(ldvd_device *dev, fake_port *port, uint32_t fifo_frames);
extern const ldvd_identity fake_identity;

/* The host takes the packet in flight, if any (ldvd_bulk_in_done), and the device polls again. */
void fake_deliver(ldvd_device *dev);
/* Starts the stream over ldvd_control as the host would. */
void fake_start(ldvd_device *dev);
void fake_stop(ldvd_device *dev);
/* A measurement whose counts are a and -a, at the port's clock. */
void fake_measure(ldvd_device *dev, const fake_port *port, int32_t a);
/* The sequence number of frame i of packet p. */
uint32_t fake_sequence(const fake_port *port, uint32_t p, uint32_t i);

#endif
