# The device library for a Cortex-M4F, as a firmware builds it (-Os), and its tests as an MPS2
# AN386 program for QEMU (semihosting for output and the exit code). Configured with the toolchain
# file beside this one:
#   cmake -S firmware_iface/device/target -B build/cortex-m4f -DCMAKE_TOOLCHAIN_FILE=firmware_iface/device/target/cortex-m4f.cmake
#   cmake --build build/cortex-m4f
# tests/CMakeLists.txt does so, and holds the size to docs/firmware.md's budget.
cmake_minimum_required(VERSION 3.25)
project(ldvd_cortex_m4f LANGUAGES C)
include(${CMAKE_CURRENT_LIST_DIR}/../ldvd.cmake)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

# -mno-unaligned-access: GCC would otherwise merge byte reads into halfword and word loads at odd
# addresses, which ARMv7-M allows but a firmware may trap (CCR.UNALIGN_TRP, as startup.c does) and
# ARMv6-M always faults on.
set(LDVD_TARGET_FLAGS -Os -ffunction-sections -fdata-sections -mno-unaligned-access)
# -fcallgraph-info=su writes each object's call graph with its frames' sizes: target/stack_depth.py
# reads them for recursion and the deepest stack.
add_library(ldvd STATIC ${LDVD_SOURCES})
target_include_directories(ldvd PUBLIC ${LDVD_DIR}/include)
target_compile_options(ldvd PRIVATE ${LDVD_TARGET_FLAGS} -fcallgraph-info=su ${LDVD_LIBRARY_FLAGS})

add_library(state_probe OBJECT state_probe.c)
target_link_libraries(state_probe PRIVATE ldvd)

ldvd_test_sources(ldvd_tests)
add_executable(ldvd_tests.elf ${ldvd_tests} startup.c bytewise_memory.c)
set_source_files_properties(bytewise_memory.c PROPERTIES COMPILE_OPTIONS -fno-tree-loop-distribute-patterns)
target_include_directories(ldvd_tests.elf PRIVATE ${LDVD_DIR}/tests ${CMAKE_CURRENT_BINARY_DIR})
target_compile_options(ldvd_tests.elf PRIVATE ${LDVD_TARGET_FLAGS} ${LDVD_WARNINGS})
target_link_options(ldvd_tests.elf PRIVATE -nostartfiles --specs=nano.specs --specs=rdimon.specs
  -T${CMAKE_CURRENT_LIST_DIR}/mps2_an386.ld -Wl,--gc-sections -Wl,-Map=ldvd_tests.map)
target_link_libraries(ldvd_tests.elf PRIVATE ldvd)
set_target_properties(ldvd_tests.elf PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/mps2_an386.ld)
