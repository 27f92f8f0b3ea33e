#include "fake_port.h"

static uint8_t fifo_memory[256u * LDVD_FRAME_SIZE];

const ldvd_identity fake_identity = {
    "ldvrig", "ldvrig test LDV", "LDV-TEST-0001", "2.3.4", 7u, 532.0f, 70.0f, 0.25f, -0.5f, 0.001f, 50000u, 1000u,
};

static int write_packet(void *context, const uint8_t *bytes, uint16_t length) {
  fake_port *p = (fake_port *)context;
  if (p->refuse_writes || p->packets >= FAKE_PORT_PACKETS) return 1;
  for (uint16_t i = 0u; i < length; ++i) p->bytes[p->packets][i] = bytes[i];
  p->lengths[p->packets] = length;
  p->packets += 1u;
  return 0;
}

static uint32_t clock_now(void *context) { return ((fake_port *)context)->now_us; }

static int set_rate(void *context, uint32_t hz) {
  fake_port *p = (fake_port *)context;
  if (p->refuse_rate) return 1;
  p->rate_set = hz;
  return 0;
}

void fake_device(ldvd_device *dev, fake_port *port, uint32_t fifo_frames) {
  fake_port fresh = {0};
  *port = fresh;
  port->now_us = 1000u;
  ldvd_config config = {0};
  config.identity = &fake_identity;
  config.port.context = port;
  config.port.bulk_in_write = write_packet;
  config.port.micros = clock_now;
  config.port.set_rate = set_rate;
  config.fifo_memory = fifo_memory;
  config.fifo_frames = fifo_frames;
  (void)ldvd_init(dev, &config);
}

void fake_deliver(ldvd_device *dev) {
  ldvd_bulk_in_done(dev);
  ldvd_poll(dev);
}

static void out_request(ldvd_device *dev, uint8_t request) {
  const ldvd_setup setup = {LDVD_REQUEST_TYPE_OUT, request, 0u, 0u, 0u};
  (void)ldvd_control(dev, &setup, 0, 0u);
}

void fake_start(ldvd_device *dev) { out_request(dev, LDVD_START_STREAM); }
void fake_stop(ldvd_device *dev) { out_request(dev, LDVD_STOP_STREAM); }

void fake_measure(ldvd_device *dev, const fake_port *port, int32_t a) {
  ldvd_measurement m = {a, -a, 200u, 190u, 0u};
  ldvd_on_measurement(dev, &m, port->now_us);
}

uint32_t fake_sequence(const fake_port *port, uint32_t p, uint32_t i) {
  const uint8_t *f = port->bytes[p] + i * LDVD_FRAME_SIZE + 4;
  return (uint32_t)f[0] | ((uint32_t)f[1] << 8) | ((uint32_t)f[2] << 16) | ((uint32_t)f[3] << 24);
}
