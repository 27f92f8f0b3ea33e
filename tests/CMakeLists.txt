find_package(GTest REQUIRED)
include(GoogleTest)

# Under the sanitizers the tests' own code (GoogleTest's macros, mostly) is compiled at -O1, which
# halves its compile time; the code under test keeps the preset's -O2.
if(LDVRIG_SANITIZE)
  add_compile_options(-O1)
endif()

add_executable(nav_tests
  nav/alignment_test.cpp
  nav/bench_fit_test.cpp
  nav/calibration_consistency_test.cpp
  nav/coning_sculling_test.cpp
  nav/continuous_imu_test.cpp
  nav/correlated_dgps_test.cpp
  nav/csv_reader_test.cpp
  nav/drive_clock_test.cpp
  nav/earth_test.cpp
  nav/ins_error_model_test.cpp
  nav/imu_gaps_test.cpp
  nav/importers_test.cpp
  nav/insmech_test.cpp
  nav/integrated_navigation_test.cpp
  nav/ldv_calibration_test.cpp
  nav/ldv_installation_test.cpp
  nav/ldv_model_test.cpp
  nav/lever_arms_test.cpp
  nav/odometer_model_test.cpp
  nav/rotation_test.cpp
  nav/paper_route_test.cpp
  nav/read_ahead_test.cpp
  nav/scenario_test.cpp
  nav/static_period_test.cpp
  nav/time_tags_test.cpp
  nav/sensor_models_test.cpp
  nav/simulator_floor_test.cpp
)
target_link_libraries(nav_tests PRIVATE ldvrig_nav_importers ldvrig_nav_bench_fit ldvrig_nav_simulator ldvrig_nav_velocity_aided GTest::gmock GTest::gtest_main)
target_compile_definitions(nav_tests PRIVATE LDVRIG_DOCS_DIR="${CMAKE_SOURCE_DIR}/docs")
# The sanitizers' build leaves out the nav tests that only repeat the same arithmetic at length
# (many seeds of a drive; ten minutes at a thousand sub-steps a second; two-hour drives): 10 to 130 s each under
# ASan, where the shorter nav tests run the same code. They run in the release preset.
set(NAV_TESTS_RELEASE_ONLY "")
if(LDVRIG_SANITIZE)
  set(NAV_TESTS_RELEASE_ONLY "-CalibrationConsistency.*:ConingSculling.*AtTenHertz*:ContinuousImu.IncrementsConvergeWithTheirSubSteps:SimulatorFloor.*:IntegratedNavigation.TenMinuteOutages*")
endif()
gtest_discover_tests(nav_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 TEST_FILTER "${NAV_TESTS_RELEASE_ONLY}")

add_executable(rig_tests rig/bench_session_test.cpp rig/belt_test.cpp rig/modbus_link_test.cpp rig/register_map_test.cpp rig/stage_test.cpp
  rig/station_config_test.cpp rig/watchdog_bound_test.cpp rig/fault_injection_test.cpp rig/independent_client_test.cpp rig/rtu_late_reply_test.cpp
  rig/shared_line_test.cpp rig/watchdog_line_test.cpp rig/station_check_test.cpp rig/per_axis_test.cpp rig/interlock_test.cpp rig/bench_queue_test.cpp)
target_link_libraries(rig_tests PRIVATE ldvrig_bench ldvrig_fixtures GTest::gmock GTest::gtest_main)
# A process that queues for a bench, for the queue's tests across processes.
add_executable(bench_queue_helper rig/bench_queue_helper.cpp)
target_link_libraries(bench_queue_helper PRIVATE ldvrig_bench)
add_dependencies(rig_tests bench_queue_helper)
target_compile_definitions(rig_tests PRIVATE LDVRIG_MAPS_DIR="${CMAKE_SOURCE_DIR}/fixtures/maps" LDVRIG_DOCS_DIR="${CMAKE_SOURCE_DIR}/docs"
  LDVRIG_BENCH_QUEUE_HELPER="$<TARGET_FILE:bench_queue_helper>")
gtest_discover_tests(rig_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# Synthetic FAT runs of a fleet of stations (tests/support), and the tool that writes them.
add_library(ldvrig_synthetic_fleet STATIC support/synthetic_fleet.cpp)
target_include_directories(ldvrig_synthetic_fleet PUBLIC support)
target_link_libraries(ldvrig_synthetic_fleet PUBLIC ldvrig_records PRIVATE fmt::fmt)
add_executable(make_fleet support/make_fleet_main.cpp)
target_link_libraries(make_fleet PRIVATE ldvrig_synthetic_fleet CLI11::CLI11)

add_executable(records_tests rig/records_test.cpp rig/fleet_stats_test.cpp rig/junit_test.cpp)
pkg_check_modules(TEST_SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)  # to write a database of an older schema
target_link_libraries(records_tests PRIVATE ldvrig_records ldvrig_rig_files ldvrig_synthetic_fleet fmt::fmt GTest::gmock GTest::gtest_main
  PkgConfig::TEST_SQLITE3)
target_compile_definitions(records_tests PRIVATE LDVRIG_JUNIT_SCHEMAS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/junit-schemas")
gtest_discover_tests(records_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# A test run's record, outcome and store, without a bench (the UNSET rule).
add_executable(procedures_tests rig/test_run_test.cpp)
target_link_libraries(procedures_tests PRIVATE ldvrig_procedures GTest::gmock GTest::gtest_main)
gtest_discover_tests(procedures_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# Against a real PostgreSQL: the throw-away cluster of scripts/with-postgres.sh, started and
# stopped around these tests by CTest's fixture (its socket folder is short: a socket's path has
# at most 107 bytes).
string(MD5 LDVRIG_BUILD_HASH "${CMAKE_BINARY_DIR}")
string(SUBSTRING "${LDVRIG_BUILD_HASH}" 0 10 LDVRIG_BUILD_HASH)
set(LDVRIG_TEST_PGHOST "/tmp/ldvrig-pg-${LDVRIG_BUILD_HASH}")
add_test(NAME Postgres.ClusterStart COMMAND ${CMAKE_SOURCE_DIR}/scripts/with-postgres.sh fresh ${LDVRIG_TEST_PGHOST})
add_test(NAME Postgres.ClusterDestroy COMMAND ${CMAKE_SOURCE_DIR}/scripts/with-postgres.sh destroy ${LDVRIG_TEST_PGHOST})
set_tests_properties(Postgres.ClusterStart PROPERTIES FIXTURES_SETUP postgres TIMEOUT 120)
set_tests_properties(Postgres.ClusterDestroy PROPERTIES FIXTURES_CLEANUP postgres TIMEOUT 120)
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET libpq)
add_executable(postgres_tests rig/postgres_store_test.cpp rig/postgres_cli_test.cpp rig/postgres_load_test.cpp)
target_link_libraries(postgres_tests PRIVATE ldvrig_synthetic_fleet PkgConfig::LIBPQ GTest::gmock GTest::gtest_main)
target_compile_definitions(postgres_tests PRIVATE LDVRIG_BINARY="$<TARGET_FILE:ldvrig>" LDVRIG_TEST_PLANS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/rig/plans"
  LDVRIG_WITH_POSTGRES="${CMAKE_SOURCE_DIR}/scripts/with-postgres.sh" LDVRIG_DOCS_DIR="${CMAKE_SOURCE_DIR}/docs")
add_dependencies(postgres_tests ldvrig)
gtest_discover_tests(postgres_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED postgres
  ENVIRONMENT "LDVRIG_TEST_PGHOST=${LDVRIG_TEST_PGHOST}")

add_executable(cli_tests rig/cli_test.cpp rig/procedure_test.cpp rig/bad_inputs_test.cpp
  rig/full_disk_test.cpp rig/fleet_report_page_test.cpp rig/drive_format_doc_test.cpp rig/calibration_file_test.cpp rig/import_cli_test.cpp rig/real_drive_test.cpp
  rig/interlock_cli_test.cpp rig/odometer_cli_test.cpp)
target_link_libraries(cli_tests PRIVATE ldvrig_procedures ldvrig_nav_files ldvrig_fixtures GTest::gmock GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE LDVRIG_BINARY="$<TARGET_FILE:ldvrig>" LDVRIG_TEST_PLANS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/rig/plans"
  LDVRIG_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" LDVRIG_MAKE_FLEET="$<TARGET_FILE:make_fleet>"
  LDVRIG_PAGE_CHECK="${CMAKE_CURRENT_SOURCE_DIR}/browser/page_check.py" LDVRIG_DOCS_DIR="${CMAKE_SOURCE_DIR}/docs"
  LDVRIG_JUNIT_SCHEMAS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/junit-schemas")
add_dependencies(cli_tests ldvrig make_fleet)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The station server (ldvrig serve --sim) over HTTP on loopback, as another tool drives it.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_executable(station_tests station/station_api_test.cpp station/station_parts_test.cpp)
target_link_libraries(station_tests PRIVATE ldvrig_station PkgConfig::HTTPLIB GTest::gmock GTest::gtest_main)
target_compile_definitions(station_tests PRIVATE LDVRIG_BINARY="$<TARGET_FILE:ldvrig>" LDVRIG_TEST_PLANS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/rig/plans"
  LDVRIG_DOCS_DIR="${CMAKE_SOURCE_DIR}/docs" LDVRIG_JUNIT_SCHEMAS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/junit-schemas")
add_dependencies(station_tests ldvrig)
gtest_discover_tests(station_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
# The station page in headless Chromium, as an operator uses it (tests/browser/station_page_test.py):
# in the release preset only (90 s; the sanitizers' build runs the server's code in StationApi).
if(NOT LDVRIG_SANITIZE AND NOT LDVRIG_FUZZ)
  add_test(NAME StationPage.AnOperatorRunsToPassAbortsSeesAFailAfterARestartIsAskedAgainAfterIdleAndCannotStartWithTheGuardOpen
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser/station_page_test.py $<TARGET_FILE:ldvrig>
            ${CMAKE_CURRENT_SOURCE_DIR}/rig/plans/fat-quick.toml ${CMAKE_CURRENT_BINARY_DIR}/station-page)
  set_tests_properties(StationPage.AnOperatorRunsToPassAbortsSeesAFailAfterARestartIsAskedAgainAfterIdleAndCannotStartWithTheGuardOpen PROPERTIES TIMEOUT 600)
  # The Kingston drive's figures (scripts/real-drive.sh, beside INS_mech.py) within coarse bounds:
  # release only (the same code runs under the sanitizers in the nav and CLI tests).
  add_test(NAME KingstonDrive.TheFiguresOfTheRealDriveScriptHoldTheirCoarseBounds
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/real_drive/kingston_figures_test.py $<TARGET_FILE:ldvrig>
            ${CMAKE_CURRENT_BINARY_DIR}/real-drive)
  set_tests_properties(KingstonDrive.TheFiguresOfTheRealDriveScriptHoldTheirCoarseBounds PROPERTIES TIMEOUT 600)
endif()

# The installed program and its data, from a fresh prefix (tests/install/install_test.sh).
add_test(NAME Install.TheInstalledProgramFindsItsDataUnderItsPrefix COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(Install.TheInstalledProgramFindsItsDataUnderItsPrefix PROPERTIES TIMEOUT 300)

if(LDVRIG_FUZZ)
  add_subdirectory(fuzz)
endif()
if(LDVRIG_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

add_executable(firmware_tests firmware/clock_sync_test.cpp firmware/frame_codec_test.cpp firmware/protocol_doc_test.cpp firmware/udev_rule_test.cpp)
target_link_libraries(firmware_tests PRIVATE ldvrig_firmware_host ldvrig_ldv_device fmt::fmt GTest::gmock GTest::gtest_main)
target_compile_definitions(firmware_tests PRIVATE LDVRIG_UDEV_RULE="${CMAKE_SOURCE_DIR}/firmware_iface/udev/70-ldvrig-ldv.rules"
  LDVRIG_PROTOCOL_MD="${CMAKE_SOURCE_DIR}/firmware_iface/PROTOCOL.md")
gtest_discover_tests(firmware_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# The USB side, through the real libusb code path under umockdev: every test runs under
# umockdev-wrapper (its preload emulates /dev and /sys).
find_program(UMOCKDEV_WRAPPER umockdev-wrapper REQUIRED)
add_executable(usb_tests usb/ldv_usb_test.cpp)
target_link_libraries(usb_tests PRIVATE ldvrig_firmware_host ldvrig_emulated_ldv GTest::gmock GTest::gtest_main)
set_target_properties(usb_tests PROPERTIES CROSSCOMPILING_EMULATOR "${UMOCKDEV_WRAPPER}")
gtest_discover_tests(usb_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 240)

# Captures as `ldv capture` makes them, some beside a CPU hog of their own (one spinning thread per
# core): run alone, so that the load they make for themselves does not starve the tests beside them.
add_executable(usb_capture_tests usb/ldv_capture_test.cpp)
target_link_libraries(usb_capture_tests PRIVATE ldvrig_procedures ldvrig_emulated_ldv GTest::gmock GTest::gtest_main)
set_target_properties(usb_capture_tests PROPERTIES CROSSCOMPILING_EMULATOR "${UMOCKDEV_WRAPPER}")
gtest_discover_tests(usb_capture_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
# PROTOCOL.md's conformance suite against the emulated LDV and each of its mutants (a device that
# breaks one rule): about 4.5 s a run, 24 runs; in the release preset only (the sanitizers' build
# runs the same suite's code in the CLI test of a conforming device).
if(NOT LDVRIG_SANITIZE AND NOT LDVRIG_FUZZ)
  add_executable(conformance_tests usb/conformance_test.cpp)
  target_link_libraries(conformance_tests PRIVATE ldvrig_ldv_conformance ldvrig_emulated_ldv GTest::gmock GTest::gtest_main)
  target_compile_definitions(conformance_tests PRIVATE LDVRIG_DOCS_DIR="${CMAKE_SOURCE_DIR}/docs")
  set_target_properties(conformance_tests PROPERTIES CROSSCOMPILING_EMULATOR "${UMOCKDEV_WRAPPER}")
  gtest_discover_tests(conformance_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
endif()
add_subdirectory(layering)

# docs/ci.md's simulated pipeline, its commands run as the page gives them (tests/ci/ci_doc_test.py):
# a FAT of the quick plan and the conformance suite, so in the release preset only.
if(NOT LDVRIG_SANITIZE AND NOT LDVRIG_FUZZ)
  add_test(NAME CiDoc.TheSimulatedPipelineRunsAsWritten
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/ci/ci_doc_test.py $<TARGET_FILE:ldvrig> ${CMAKE_SOURCE_DIR}/docs/ci.md
            ${CMAKE_CURRENT_SOURCE_DIR}/rig/plans/fat-quick.toml ${CMAKE_CURRENT_SOURCE_DIR}/junit-schemas ${CMAKE_CURRENT_BINARY_DIR}/ci-doc-job)
  set_tests_properties(CiDoc.TheSimulatedPipelineRunsAsWritten PROPERTIES TIMEOUT 300)
endif()

# The LDV's side of PROTOCOL.md as firmware ships it (firmware_iface/device): its tests on the host
# in every preset (under the sanitizers in asan); in the release preset also built for a Cortex-M4F
# as a firmware builds it, held to docs/firmware.md's budget, and its tests run on QEMU's MPS2
# AN386 (one preset is enough: the target's build does not change with the host's preset). A
# test fails on its exit code, a failed check or fault in its output, or no test run.
add_test(NAME DeviceLibrary.HostTests COMMAND ldv_device_tests)
set_tests_properties(DeviceLibrary.HostTests PROPERTIES TIMEOUT 60 FAIL_REGULAR_EXPRESSION "FAIL|FAULT|(^|\n)0 passed")
if(NOT LDVRIG_SANITIZE AND NOT LDVRIG_FUZZ)
  set(LDVD_TARGET_DIR ${CMAKE_SOURCE_DIR}/firmware_iface/device/target)
  set(LDVD_TARGET_BUILD ${CMAKE_BINARY_DIR}/cortex-m4f)
  add_test(NAME DeviceLibrary.CortexM4FBuild COMMAND sh -c
    "cmake -S ${LDVD_TARGET_DIR} -B ${LDVD_TARGET_BUILD} -G Ninja -DCMAKE_TOOLCHAIN_FILE=${LDVD_TARGET_DIR}/cortex-m4f.cmake -DCMAKE_BUILD_TYPE= >/dev/null && cmake --build ${LDVD_TARGET_BUILD}")
  add_test(NAME DeviceLibrary.CortexM4FWithinItsBudget COMMAND ${LDVD_TARGET_DIR}/check_target.py ${LDVD_TARGET_BUILD} ${CMAKE_SOURCE_DIR}/docs/firmware.md)
  add_test(NAME DeviceLibrary.CortexM4FBudgetCheckBites COMMAND ${LDVD_TARGET_DIR}/check_target_test.py ${LDVD_TARGET_BUILD} ${CMAKE_SOURCE_DIR}/docs/firmware.md)
  add_test(NAME DeviceLibrary.CortexM4FTestsUnderQemu COMMAND ${LDVD_TARGET_DIR}/run_qemu.sh ${LDVD_TARGET_BUILD}/ldvd_tests.elf 60)
  set_tests_properties(DeviceLibrary.CortexM4FBuild PROPERTIES FIXTURES_SETUP cortex_m4f TIMEOUT 300)
  set_tests_properties(DeviceLibrary.CortexM4FWithinItsBudget DeviceLibrary.CortexM4FBudgetCheckBites
    PROPERTIES FIXTURES_REQUIRED cortex_m4f TIMEOUT 60)
  set_tests_properties(DeviceLibrary.CortexM4FTestsUnderQemu PROPERTIES FIXTURES_REQUIRED cortex_m4f TIMEOUT 90
    FAIL_REGULAR_EXPRESSION "FAIL|FAULT|(^|\n)0 passed")
endif()
