#ifndef LDVD_TESTS_CHECK_H
#define LDVD_TESTS_CHECK_H
/* A test harness small enough for a Cortex-M under QEMU and plain C: a test is a function, a
 * failed CHECK ends it naming the file, line and expression; the runner prints a line per test and
 * "N passed, M failed". */
#include <stdint.h>

void ldvd_check_failed(const char *file, int line, const char *expression, uint32_t left, uint32_t right);
int ldvd_check_failures_in_test(void);

#define CHECK(condition)                                                     \
  do {                                                                       \
    if (!(condition)) {                                                      \
      ldvd_check_failed(__FILE__, __LINE__, #condition, 0u, 0u);             \
      return;                                                                \
    }                                                                        \
  } while (0)

/* Two unsigned 32-bit values that must be equal: both are printed when they are not. */
#define CHECK_EQ(left, right)                                                               \
  do {                                                                                      \
    const uint32_t check_left_ = (uint32_t)(left), check_right_ = (uint32_t)(right);        \
    if (check_left_ != check_right_) {                                                      \
      ldvd_check_failed(__FILE__, __LINE__, #left " == " #right, check_left_, check_right_); \
      return;                                                                               \
    }                                                                                       \
  } while (0)

typedef struct ldvd_test {
  const char *name;
  void (*run)(void);
} ldvd_test;

#endif
