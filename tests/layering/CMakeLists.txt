# The house's rules bite: a target that uses what its layer may not use does not build. Each probe is
# a library outside the normal build with one offending file; its test builds it and expects the
# compiler or the linker to refuse it, naming what was reached for.
add_library(layering_probe_bench_includes_records STATIC EXCLUDE_FROM_ALL bench_includes_records.cpp)
target_link_libraries(layering_probe_bench_includes_records PRIVATE ldvrig_bench)

add_library(layering_probe_records_call_modbus STATIC EXCLUDE_FROM_ALL records_call_modbus.cpp)
target_link_libraries(layering_probe_records_call_modbus PUBLIC ldvrig_records)
ldvrig_layer_check(layering_probe_records_call_modbus EXCLUDE_FROM_ALL)

add_test(NAME Layering.BenchCannotIncludeRecords
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layering_probe_bench_includes_records)
set_tests_properties(Layering.BenchCannotIncludeRecords PROPERTIES
  PASS_REGULAR_EXPRESSION "ldvrig/rig/records/result_store.hpp.*(No such file|not found)")

add_test(NAME Layering.RecordsCannotLinkModbus
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layering_probe_records_call_modbus_layer_check)
set_tests_properties(Layering.RecordsCannotLinkModbus PROPERTIES
  PASS_REGULAR_EXPRESSION "(undefined reference to|undefined symbol:) .?modbus_new_tcp")

# Both run the build tool in the build tree: one at a time, and never beside another build there.
set_tests_properties(Layering.BenchCannotIncludeRecords Layering.RecordsCannotLinkModbus PROPERTIES
  RESOURCE_LOCK build_tree TIMEOUT 300)
