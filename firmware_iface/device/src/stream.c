#include <stdatomic.h>

#include "ldvd/device.h"

#include "device_internal.h"

/* The measurement context takes up a START it has not seen yet: the new stream begins at sequence
 * 0 and at this point of the buffer (what is before it is the last stream's, and is dropped). */
static void take_up_start(ldvd_device *dev) {
  const uint32_t requested = atomic_load_explicit(&dev->requested_generation, memory_order_acquire);
  if (requested == dev->producer_generation) return;
  dev->producer_generation = requested;
  dev->sequence = 0u;
  atomic_store_explicit(&dev->restart_at, ldvd_fifo_written(&dev->fifo), memory_order_relaxed);
  atomic_store_explicit(&dev->applied_generation, requested, memory_order_release);
}

static void count_dropped(ldvd_device *dev, uint32_t n) {
  const uint32_t dropped = atomic_load_explicit(&dev->frames_dropped, memory_order_relaxed);
  atomic_store_explicit(&dev->frames_dropped, dropped + n, memory_order_release);
}

void ldvd_on_measurement(ldvd_device *dev, const ldvd_measurement *m, uint32_t timestamp_us) {
  take_up_start(dev);
  if (atomic_load_explicit(&dev->streaming, memory_order_acquire) == 0u) return;
  const uint32_t sequence = dev->sequence;
  dev->sequence = sequence + 1u;
  uint8_t *slot = ldvd_fifo_slot(&dev->fifo);
  if (slot == 0) {
    count_dropped(dev, 1u);
    return;
  }
  const int pattern = atomic_load_explicit(&dev->test_pattern, memory_order_relaxed) != 0u;
  ldvd_encode_frame(slot, sequence, timestamp_us, m, dev->identity->resolution_mhz, pattern);
  ldvd_fifo_commit(&dev->fifo);
}

void ldvd_on_measurement_lost(ldvd_device *dev, uint32_t count) {
  take_up_start(dev);
  if (atomic_load_explicit(&dev->streaming, memory_order_acquire) == 0u || count == 0u) return;
  dev->sequence += count;
  count_dropped(dev, count);
}

/* Queues the first n frames waiting (n <= 16) as one packet; `ends` says it is the short packet. */
static void queue_packet(ldvd_device *dev, uint32_t n, int ends) {
  for (uint32_t i = 0u; i < n; ++i) {
    const uint8_t *frame = ldvd_fifo_frame(&dev->fifo, i);
    for (uint32_t b = 0u; b < LDVD_FRAME_SIZE; ++b) dev->packet[i * LDVD_FRAME_SIZE + b] = frame[b];
  }
  if (dev->port.bulk_in_write(dev->port.context, dev->packet, (uint16_t)(n * LDVD_FRAME_SIZE)) != 0) return;
  dev->packet_frames = n;
  dev->in_flight = 1u;
  if (ends) dev->transfer_open = 0u;
}

void ldvd_poll(ldvd_device *dev) {
  ldvdi_tick(dev);
  if (dev->in_flight) return;
  /* The count first: a frame of a new stream in it makes its restart point visible too. */
  uint32_t waiting = ldvd_fifo_count(&dev->fifo);
  const uint32_t applied = atomic_load_explicit(&dev->applied_generation, memory_order_acquire);
  if (applied != dev->start_generation) return; /* a START the measurement context has not taken up */
  if (dev->consumer_generation != applied) {
    /* Once per START: what the buffer holds of the last stream goes. */
    dev->consumer_generation = applied;
    ldvd_fifo_drop_before(&dev->fifo, atomic_load_explicit(&dev->restart_at, memory_order_relaxed));
    waiting = ldvd_fifo_count(&dev->fifo);
  }
  if (!dev->transfer_open) {
    /* A transfer opens when a frame is found waiting for it: its deadline counts from now, so that a
     * backlog (frames made long ago, the host back to reading) goes out in full packets. */
    if (waiting == 0u) return;
    dev->transfer_open = 1u;
    dev->transfer_first_us = dev->last_micros;
  }
  const int due = dev->last_micros - dev->transfer_first_us >= dev->flush_after_us;
  if (due) {
    /* The short packet: what waits, up to 15 frames, or a zero-length packet. */
    queue_packet(dev, waiting < LDVD_FRAMES_PER_PACKET ? waiting : LDVD_FRAMES_PER_PACKET - 1u, 1);
  } else if (waiting >= LDVD_FRAMES_PER_PACKET) {
    queue_packet(dev, LDVD_FRAMES_PER_PACKET, 0);
  }
}

void ldvd_bulk_in_done(ldvd_device *dev) {
  if (!dev->in_flight) return;
  ldvd_fifo_take(&dev->fifo, dev->packet_frames);
  dev->frames_sent += dev->packet_frames;
  dev->packet_frames = 0u;
  dev->in_flight = 0u;
}
