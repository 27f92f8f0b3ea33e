# rig: the bench and the ldvrig command.

# Register maps and their codec: the contract of the bench's Modbus devices, shared with the
# simulated devices of fixtures/ (as firmware_iface's frame codec is shared with the emulated LDV).
add_library(ldvrig_registers src/register_codec.cpp src/register_map.cpp src/toml_file.cpp)
target_include_directories(ldvrig_registers PUBLIC include)
target_link_libraries(ldvrig_registers PUBLIC tomlplusplus::tomlplusplus)

find_package(OpenSSL REQUIRED)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)

add_library(ldvrig_rig
  src/drive_metadata.cpp
  src/bench_session.cpp
  src/belt.cpp
  src/bench_acquisition.cpp
  src/bench_plan_file.cpp
  src/heartbeat.cpp
  src/html_report.cpp
  src/interrupt.cpp
  src/json_file.cpp
  src/ldv_capture.cpp
  src/ldv_identity_json.cpp
  src/outcome.cpp
  src/procedures.cpp
  src/sqlite_result_store.cpp
  src/test_limits.cpp
  src/test_run.cpp
  src/mapped_device.cpp
  src/modbus_link.cpp
  src/nav_outputs.cpp
  src/progress_bar.cpp
  src/stage.cpp
  src/station_config.cpp
  src/svg_chart.cpp
)
target_include_directories(ldvrig_rig PUBLIC include ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(ldvrig_rig PUBLIC ldvrig_nav ldvrig_registers ldvrig_firmware_host nlohmann_json::nlohmann_json fmt::fmt PRIVATE PkgConfig::LIBMODBUS tomlplusplus::tomlplusplus PkgConfig::SQLITE3 OpenSSL::Crypto)

add_executable(ldvrig
  app/bench_commands.cpp
  app/calibrate_command.cpp
  app/ldv_commands.cpp
  app/main.cpp
  app/nav_commands.cpp
  app/paper_command.cpp
  app/plan_command.cpp
  app/procedure_commands.cpp
  app/results_command.cpp
  app/sim_bench_command.cpp
  app/sim_drive_command.cpp
  app/simulated_bench.cpp
  app/simulated_ldv_bench.cpp
)
target_link_libraries(ldvrig PRIVATE ldvrig_rig ldvrig_fixtures ldvrig_emulated_ldv CLI11::CLI11)
