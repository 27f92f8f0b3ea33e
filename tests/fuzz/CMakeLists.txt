# libFuzzer targets (clang only): cmake --preset fuzz && cmake --build --preset fuzz;
# scripts/fuzz.sh MINUTES runs each that long. Each also has a short run inside the test suite.
# New inputs go to the build tree's corpus (the first folder); the seed corpora (the repository's
# own files) are only read.
function(add_fuzz_target name source library runs max_len corpus)
  add_executable(${name} ${source})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${library})
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${name}-corpus)
  add_test(NAME Fuzz.${name}ShortRun COMMAND ${name} -runs=${runs} -max_len=${max_len} ${CMAKE_CURRENT_BINARY_DIR}/${name}-corpus ${corpus} ${ARGN})
  set_tests_properties(Fuzz.${name}ShortRun PROPERTIES TIMEOUT 300 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1")
endfunction()

add_fuzz_target(fuzz_drive_reader drive_reader_fuzz.cpp ldvrig_nav_drive_files 100000 4096 ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
add_fuzz_target(fuzz_importers importer_fuzz.cpp ldvrig_nav_importers 10000 4096 ${CMAKE_CURRENT_SOURCE_DIR}/import_corpus)
add_fuzz_target(fuzz_frame_decoder frame_decoder_fuzz.cpp ldvrig_firmware_codec 200000 2048 ${CMAKE_CURRENT_SOURCE_DIR}/frame_corpus)

# One target per kind of input file, all from file_loader_fuzz.cpp (LDVRIG_FUZZ_LOADER picks the
# loader), each seeded with the repository's files of its kind.
set(fixtures ${CMAKE_SOURCE_DIR}/fixtures)
function(add_loader_fuzz name loader library corpus)
  add_fuzz_target(${name} file_loader_fuzz.cpp ${library} 20000 8192 ${corpus} ${ARGN})
  target_compile_definitions(${name} PRIVATE LDVRIG_FUZZ_LOADER=${loader} LDVRIG_FIXTURE_MAPS_DIR="${fixtures}/maps")
  target_link_libraries(${name} PRIVATE ldvrig_rig_files)
endfunction()
add_loader_fuzz(fuzz_station_file 1 ldvrig_bench ${fixtures}/stations)
add_loader_fuzz(fuzz_register_map 2 ldvrig_registers ${fixtures}/maps)
add_loader_fuzz(fuzz_limits_file 3 ldvrig_procedures ${fixtures}/limits)
add_loader_fuzz(fuzz_plan_file 4 ldvrig_procedures ${fixtures}/plans)
add_loader_fuzz(fuzz_sim_bench_file 5 ldvrig_fixtures ${fixtures}/sim-bench ${CMAKE_CURRENT_SOURCE_DIR}/sim_bench_regressions)
add_loader_fuzz(fuzz_calib_json 6 ldvrig_nav_files ${CMAKE_CURRENT_SOURCE_DIR}/json_corpus)
add_loader_fuzz(fuzz_drive_json 7 ldvrig_nav_files ${CMAKE_CURRENT_SOURCE_DIR}/json_corpus)
