#include <stdatomic.h>

#include "ldvd/fifo.h"

int ldvd_fifo_init(ldvd_fifo *f, uint8_t *memory, uint32_t capacity) {
  if (memory == 0 || capacity < LDVD_FRAMES_PER_PACKET || (capacity & (capacity - 1u)) != 0u) return -1;
  f->frames = memory;
  f->capacity = capacity;
  atomic_init(&f->head, 0u);
  atomic_init(&f->tail, 0u);
  return 0;
}

uint8_t *ldvd_fifo_slot(ldvd_fifo *f) {
  const uint32_t head = atomic_load_explicit(&f->head, memory_order_relaxed);
  const uint32_t tail = atomic_load_explicit(&f->tail, memory_order_acquire);
  if (head - tail >= f->capacity) return 0;
  return f->frames + (head & (f->capacity - 1u)) * LDVD_FRAME_SIZE;
}

void ldvd_fifo_commit(ldvd_fifo *f) {
  const uint32_t head = atomic_load_explicit(&f->head, memory_order_relaxed);
  atomic_store_explicit(&f->head, head + 1u, memory_order_release);
}

uint32_t ldvd_fifo_written(ldvd_fifo *f) {
  return atomic_load_explicit(&f->head, memory_order_acquire);
}

uint32_t ldvd_fifo_count(ldvd_fifo *f) {
  const uint32_t head = atomic_load_explicit(&f->head, memory_order_acquire);
  const uint32_t tail = atomic_load_explicit(&f->tail, memory_order_relaxed);
  return head - tail;
}

const uint8_t *ldvd_fifo_frame(ldvd_fifo *f, uint32_t i) {
  const uint32_t tail = atomic_load_explicit(&f->tail, memory_order_relaxed);
  return f->frames + ((tail + i) & (f->capacity - 1u)) * LDVD_FRAME_SIZE;
}

void ldvd_fifo_take(ldvd_fifo *f, uint32_t n) {
  const uint32_t tail = atomic_load_explicit(&f->tail, memory_order_relaxed);
  atomic_store_explicit(&f->tail, tail + n, memory_order_release);
}

void ldvd_fifo_drop_before(ldvd_fifo *f, uint32_t written) {
  const uint32_t tail = atomic_load_explicit(&f->tail, memory_order_relaxed);
  /* Only forwards: `written` is at most the head, and the tail may already be past it. */
  const uint32_t ahead = written - tail;
  if (ahead != 0u && ahead < 0x80000000u) atomic_store_explicit(&f->tail, written, memory_order_release);
}
