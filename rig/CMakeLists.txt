# rig: the bench (later issues) and the ldvrig command.
add_library(ldvrig_rig
  src/drive_metadata.cpp
  src/json_file.cpp
  src/modbus_link.cpp
  src/nav_outputs.cpp
  src/progress_bar.cpp
  src/register_codec.cpp
  src/register_map.cpp
)
target_include_directories(ldvrig_rig PUBLIC include ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(ldvrig_rig PUBLIC ldvrig_nav nlohmann_json::nlohmann_json fmt::fmt PRIVATE tomlplusplus::tomlplusplus PkgConfig::LIBMODBUS)

add_executable(ldvrig
  app/calibrate_command.cpp
  app/main.cpp
  app/nav_commands.cpp
  app/paper_command.cpp
  app/sim_drive_command.cpp
)
target_link_libraries(ldvrig PRIVATE ldvrig_rig CLI11::CLI11)
