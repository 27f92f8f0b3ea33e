# libFuzzer targets (clang only): cmake --preset fuzz && cmake --build --preset fuzz.
add_executable(fuzz_drive_reader drive_reader_fuzz.cpp)
target_link_options(fuzz_drive_reader PRIVATE -fsanitize=fuzzer)
target_link_libraries(fuzz_drive_reader PRIVATE ldvrig_nav)
# A short run inside the test suite. New inputs go to the build tree's corpus (the first folder);
# the repository's seed corpus is only read.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus)
add_test(NAME Fuzz.DriveReaderShortRun
  COMMAND fuzz_drive_reader -runs=100000 -max_len=4096 ${CMAKE_CURRENT_BINARY_DIR}/corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set_tests_properties(Fuzz.DriveReaderShortRun PROPERTIES TIMEOUT 300 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1")

add_executable(fuzz_frame_decoder frame_decoder_fuzz.cpp)
target_link_options(fuzz_frame_decoder PRIVATE -fsanitize=fuzzer)
target_link_libraries(fuzz_frame_decoder PRIVATE ldvrig_firmware_codec)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/frame_corpus)
add_test(NAME Fuzz.FrameDecoderShortRun
  COMMAND fuzz_frame_decoder -runs=200000 -max_len=2048 ${CMAKE_CURRENT_BINARY_DIR}/frame_corpus ${CMAKE_CURRENT_SOURCE_DIR}/frame_corpus)
set_tests_properties(Fuzz.FrameDecoderShortRun PROPERTIES TIMEOUT 300 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1")
