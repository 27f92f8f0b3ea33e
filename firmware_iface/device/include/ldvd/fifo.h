#ifndef LDVD_FIFO_H
#define LDVD_FIFO_H
/* The device's buffer of frames made and not yet sent: a ring in memory the integrator gives, one
 * producer (the measurement's context) and one consumer (the USB context), lock-free: each index is
 * written by one side only, with release and acquire ordering (stdatomic.h is the compiler's header,
 * not libc's; 32-bit loads and stores are lock-free on every Cortex-M). When it is full the newest
 * frame is not written: the caller counts it as dropped. */
#include <stdint.h>

#include "ldvd/atomic.h"

#include "ldvd/protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ldvd_fifo {
  uint8_t *frames;       /* capacity * LDVD_FRAME_SIZE bytes */
  uint32_t capacity;     /* frames, a power of two */
  ldvd_atomic_u32 head; /* frames written since the start, modulo 2^32: the producer's */
  ldvd_atomic_u32 tail; /* frames taken: the consumer's */
} ldvd_fifo;

/* 0, or -1 when capacity is not a power of two of at least LDVD_FRAMES_PER_PACKET. */
int ldvd_fifo_init(ldvd_fifo *f, uint8_t *memory, uint32_t capacity);

/* Producer: the slot of the next frame, or 0 (null) when the ring is full; then commit it. */
uint8_t *ldvd_fifo_slot(ldvd_fifo *f);
void ldvd_fifo_commit(ldvd_fifo *f);
uint32_t ldvd_fifo_written(ldvd_fifo *f); /* the head: frames written so far */

/* Consumer: how many frames wait, the i-th of them, and take n of them (n <= count). */
uint32_t ldvd_fifo_count(ldvd_fifo *f);
const uint8_t *ldvd_fifo_frame(ldvd_fifo *f, uint32_t i);
void ldvd_fifo_take(ldvd_fifo *f, uint32_t n);
/* Consumer: drop every frame before position `written` (a value ldvd_fifo_written gave). */
void ldvd_fifo_drop_before(ldvd_fifo *f, uint32_t written);

#ifdef __cplusplus
}
#endif

#endif
