#include <stdatomic.h>

#include "ldvd/device.h"

#include "device_internal.h"

int ldvd_init(ldvd_device *dev, const ldvd_config *config) {
  const ldvd_identity *id = config->identity;
  if (!ldvd_identity_valid(id)) return LDVD_BAD_IDENTITY;
  if (config->port.bulk_in_write == 0 || config->port.micros == 0) return LDVD_BAD_PORT;
  const uint32_t flush = config->flush_after_us == 0u ? 5000u : config->flush_after_us;
  if (flush > LDVD_SHORT_PACKET_LIMIT_US) return LDVD_BAD_TIMING;
  uint32_t rate = config->initial_rate_hz;
  if (rate == 0u) rate = id->max_rate_hz < 1000u ? id->max_rate_hz : 1000u;
  if (rate > id->max_rate_hz) return LDVD_BAD_TIMING;
  if (ldvd_fifo_init(&dev->fifo, config->fifo_memory, config->fifo_frames) != 0) return LDVD_BAD_FIFO;
  dev->identity = id;
  dev->port = config->port;
  dev->flush_after_us = flush;
  dev->packet_frames = 0u;
  dev->in_flight = 0u;
  dev->transfer_open = 0u;
  dev->transfer_first_us = 0u;
  dev->frames_sent = 0u;
  dev->rate_hz = rate;
  dev->start_generation = 0u;
  dev->consumer_generation = 0u;
  dev->last_micros = dev->port.micros(dev->port.context);
  dev->uptime_ms = 0u;
  dev->uptime_rest_us = 0u;
  dev->temperature_centi_c = 0;
  atomic_init(&dev->streaming, 0u);
  atomic_init(&dev->test_pattern, 0u);
  atomic_init(&dev->requested_generation, 0u);
  atomic_init(&dev->frames_dropped, 0u);
  atomic_init(&dev->applied_generation, 0u);
  atomic_init(&dev->restart_at, 0u);
  dev->sequence = 0u;
  dev->producer_generation = 0u;
  return LDVD_OK;
}

void ldvdi_tick(ldvd_device *dev) {
  const uint32_t now = dev->port.micros(dev->port.context);
  /* Called more often than every 71 minutes, so one wrap at the most has passed. */
  const uint32_t elapsed = now - dev->last_micros + dev->uptime_rest_us;
  dev->last_micros = now;
  dev->uptime_ms += elapsed / 1000u;
  dev->uptime_rest_us = elapsed % 1000u;
}

void ldvd_bus_reset(ldvd_device *dev) {
  atomic_store_explicit(&dev->streaming, 0u, memory_order_release);
  dev->in_flight = 0u;
  dev->packet_frames = 0u;
  dev->transfer_open = 0u;
}

void ldvd_set_temperature(ldvd_device *dev, int16_t centi_c) { dev->temperature_centi_c = centi_c; }

uint32_t ldvd_rate_hz(const ldvd_device *dev) { return dev->rate_hz; }

ldvd_status ldvd_get_status(ldvd_device *dev) {
  ldvdi_tick(dev);
  ldvd_status s;
  s.frames_sent = dev->frames_sent;
  s.frames_dropped = atomic_load_explicit(&dev->frames_dropped, memory_order_acquire);
  s.rate_hz = dev->rate_hz;
  s.flags = 0u;
  if (atomic_load_explicit(&dev->streaming, memory_order_relaxed) != 0u) s.flags |= LDVD_STATUS_STREAMING;
  if (atomic_load_explicit(&dev->test_pattern, memory_order_relaxed) != 0u) s.flags |= LDVD_STATUS_TEST_PATTERN;
  s.temperature_centi_c = dev->temperature_centi_c;
  s.uptime_ms = dev->uptime_ms;
  return s;
}
