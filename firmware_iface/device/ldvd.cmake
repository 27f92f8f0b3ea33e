# The device library's sources and flags, for the host build (CMakeLists.txt beside this file) and
# the Cortex-M one (target/) alike. C11, warnings as errors, freestanding: the library includes
# only stdint.h, stddef.h and stdatomic.h (the compiler's, not libc's).
set(LDVD_DIR ${CMAKE_CURRENT_LIST_DIR})
set(LDVD_SOURCES
  ${LDVD_DIR}/src/crc32.c
  ${LDVD_DIR}/src/descriptors.c
  ${LDVD_DIR}/src/device.c
  ${LDVD_DIR}/src/fifo.c
  ${LDVD_DIR}/src/frame.c
  ${LDVD_DIR}/src/replies.c
  ${LDVD_DIR}/src/requests.c
  ${LDVD_DIR}/src/stream.c
)
set(LDVD_WARNINGS -Wall -Wextra -Wconversion -Wsign-conversion -pedantic -Wshadow -Wstrict-prototypes
  -Wmissing-prototypes -Wcast-qual -Wvla -Wundef -Werror)
set(LDVD_LIBRARY_FLAGS -ffreestanding ${LDVD_WARNINGS})
include(${LDVD_DIR}/tests/tests.cmake)
