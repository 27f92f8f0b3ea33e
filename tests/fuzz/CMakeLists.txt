# libFuzzer targets (clang only): cmake --preset fuzz && cmake --build --preset fuzz.
# Each also has a short run inside the test suite. New inputs go to the build tree's corpus (the
# first folder); the repository's seed corpus is only read.
function(add_fuzz_target name source library corpus runs max_len)
  add_executable(${name} ${source})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${library})
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${corpus})
  add_test(NAME Fuzz.${name}ShortRun
    COMMAND ${name} -runs=${runs} -max_len=${max_len} ${CMAKE_CURRENT_BINARY_DIR}/${corpus} ${CMAKE_CURRENT_SOURCE_DIR}/${corpus})
  set_tests_properties(Fuzz.${name}ShortRun PROPERTIES TIMEOUT 300 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1")
endfunction()

add_fuzz_target(fuzz_drive_reader drive_reader_fuzz.cpp ldvrig_nav corpus 100000 4096)
add_fuzz_target(fuzz_frame_decoder frame_decoder_fuzz.cpp ldvrig_firmware_codec frame_corpus 200000 2048)
