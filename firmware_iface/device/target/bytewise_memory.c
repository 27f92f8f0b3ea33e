/* memcpy, memmove and memset a byte at a time, for the test runner: newlib's for ARMv7-M read and
 * write words at unaligned addresses, which the run makes a fault (startup.c) so that the library's
 * own accesses are held to alignment. The library itself calls none of them. Built with
 * -fno-tree-loop-distribute-patterns: GCC would turn these loops back into calls to themselves. */
#include <stddef.h>

void *memcpy(void *restrict to, const void *restrict from, size_t n);
void *memmove(void *to, const void *from, size_t n);
void *memset(void *to, int value, size_t n);

void *memcpy(void *restrict to, const void *restrict from, size_t n) {
  unsigned char *d = to;
  const unsigned char *s = from;
  for (size_t i = 0; i < n; ++i) d[i] = s[i];
  return to;
}

void *memmove(void *to, const void *from, size_t n) {
  unsigned char *d = to;
  const unsigned char *s = from;
  if (d < s) {
    for (size_t i = 0; i < n; ++i) d[i] = s[i];
  } else {
    for (size_t i = n; i > 0; --i) d[i - 1] = s[i - 1];
  }
  return to;
}

void *memset(void *to, int value, size_t n) {
  unsigned char *d = to;
  for (size_t i = 0; i < n; ++i) d[i] = (unsigned char)value;
  return to;
}
