# The LDV's side of PROTOCOL.md as a freestanding C library (README.md), and its tests on the host.
# target/ builds both for a Cortex-M4F and runs the tests under QEMU (tests/CMakeLists.txt calls it).
include(ldvd.cmake)

add_library(ldvrig_ldv_device STATIC ${LDVD_SOURCES})
target_include_directories(ldvrig_ldv_device PUBLIC include)
set_target_properties(ldvrig_ldv_device PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(ldvrig_ldv_device PRIVATE ${LDVD_LIBRARY_FLAGS})

ldvd_test_sources(ldvd_tests)
add_executable(ldv_device_tests ${ldvd_tests})
target_include_directories(ldv_device_tests PRIVATE tests ${CMAKE_CURRENT_BINARY_DIR})
set_target_properties(ldv_device_tests PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(ldv_device_tests PRIVATE ${LDVD_WARNINGS})
target_link_libraries(ldv_device_tests PRIVATE ldvrig_ldv_device)
