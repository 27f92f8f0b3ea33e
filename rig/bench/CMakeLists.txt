# bench: the Modbus bench (links, mapped devices, stage, belt, heartbeats, station, session).
add_library(ldvrig_bench
  src/belt.cpp
  src/bench_lock.cpp
  src/bench_queue.cpp
  src/bench_session.cpp
  src/certificates.cpp
  src/heartbeat.cpp
  src/interlocks.cpp
  src/interrupt.cpp
  src/mapped_device.cpp
  src/modbus_line.cpp
  src/modbus_link.cpp
  src/quantity_write.cpp
  src/stack_light.cpp
  src/stage.cpp
  src/station_check.cpp
  src/station_config.cpp
  src/station_io_config.cpp
  src/watchdog_bound.cpp
)
target_include_directories(ldvrig_bench PUBLIC include)
target_link_libraries(ldvrig_bench PUBLIC ldvrig_registers ldvrig_rig_files Threads::Threads PRIVATE ldvrig_base PkgConfig::LIBMODBUS fmt::fmt)
ldvrig_layer_check(ldvrig_bench)
