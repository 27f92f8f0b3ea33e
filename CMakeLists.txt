cmake_minimum_required(VERSION 3.25)
project(ldvrig VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(LDVRIG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LDVRIG_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(LDVRIG_BENCHMARKS "Build the Google Benchmark programs" ON)

# Warnings are errors, in every target of ours.
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports -Wrestrict inside libstdc++ for ordinary std::string concatenation at -O2 and
  # above (GCC bug 105651, fixed in 13); the warning is off there, and on for every other compiler.
  add_compile_options(-Wno-restrict)
endif()

if(LDVRIG_FUZZ)
  # Coverage for libFuzzer in every library the targets link; the fuzz targets add the driver.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The asan preset (CMakePresets.json) compiles with -g1 (line tables: a sanitizer's report still
# gives file and line) rather than -g, which took a fifth of its build time; tests/CMakeLists.txt
# compiles the tests' own code at -O1 there.
if(LDVRIG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBMODBUS REQUIRED IMPORTED_TARGET libmodbus)
find_package(Threads REQUIRED)

include(cmake/version.cmake)
include(cmake/layers.cmake)
include(cmake/package.cmake)

add_subdirectory(base)
add_subdirectory(nav)
add_subdirectory(firmware_iface)
add_subdirectory(fixtures)
add_subdirectory(rig)

enable_testing()
add_subdirectory(tests)
