# rig: the bench, the procedures, the records, and the ldvrig program (app/). A folder per
# concern, a library per folder; the arrows point one way (each folder's README says what it may
# use, and cmake/layers.cmake makes the build refuse anything else):
#
#   files  <-  registers  <-  bench  <-  procedures  ->  records
#     ^                                      |   ^
#     +---------------  nav_files  <---------+   +--  station (the server of ldvrig serve)
#
# The bench knows no procedure and no record; the records know no Modbus; the procedures use both.
add_subdirectory(files)
add_subdirectory(registers)
add_subdirectory(bench)
add_subdirectory(records)
add_subdirectory(nav_files)
add_subdirectory(procedures)
add_subdirectory(station)

add_executable(ldvrig
  app/bench_args.cpp
  app/bench_commands.cpp
  app/bench_wait_option.cpp
  app/bench_who_command.cpp
  app/calibrate_command.cpp
  app/conformance_output.cpp
  app/did_you_mean.cpp
  app/ldv_commands.cpp
  app/hidden_passwords.cpp
  app/import_command.cpp
  app/interlocks_json.cpp
  app/junit_output.cpp
  app/main.cpp
  app/modbus_command.cpp
  app/nav_commands.cpp
  app/navigate_command.cpp
  app/paper_command.cpp
  app/plan_command.cpp
  app/procedure_commands.cpp
  app/procedure_runner.cpp
  app/progress_bar.cpp
  app/results_command.cpp
  app/results_databases.cpp
  app/sim_bench_command.cpp
  app/sim_bench_control.cpp
  app/serve_command.cpp
  app/sim_drive_command.cpp
  app/station_check_command.cpp
  app/station_findings.cpp
  app/simulated_bench.cpp
  app/simulated_ldv_bench.cpp
)
target_link_libraries(ldvrig PRIVATE ldvrig_nav_importers ldvrig_procedures ldvrig_station ldvrig_nav_files ldvrig_nav_velocity_aided ldvrig_fixtures ldvrig_emulated_ldv
  ldvrig_ldv_conformance CLI11::CLI11)
target_include_directories(ldvrig PRIVATE ${CMAKE_BINARY_DIR}/generated)
install(TARGETS ldvrig RUNTIME DESTINATION bin)
