#ifndef LDVD_ATOMIC_H
#define LDVD_ATOMIC_H
/* The 32-bit atomic of the library's shared state. In C, C11's (stdatomic.h: the compiler's header,
 * not libc's; lock-free on every Cortex-M). A C++ file that includes the library's headers (a host
 * port) sees std::atomic of the same size and alignment; only the library's C code touches them. */
#include <stdint.h>

#ifdef __cplusplus
#include <atomic>
typedef std::atomic<uint_least32_t> ldvd_atomic_u32;
static_assert(sizeof(ldvd_atomic_u32) == sizeof(uint_least32_t) && std::atomic<uint_least32_t>::is_always_lock_free,
              "the library's atomics are plain lock-free words");
#else
#include <stdatomic.h>
typedef atomic_uint_least32_t ldvd_atomic_u32;
_Static_assert(ATOMIC_INT_LOCK_FREE == 2 && sizeof(uint_least32_t) == sizeof(int), "the library's atomics are plain lock-free words");
#endif

#endif
