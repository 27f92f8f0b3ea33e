find_package(benchmark REQUIRED)
add_executable(nav_benchmarks nav_benchmarks.cpp)
target_link_libraries(nav_benchmarks PRIVATE ldvrig_nav benchmark::benchmark_main)
