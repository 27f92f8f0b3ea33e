# nav: the mathematics of ldvrig. Knows no device and no file format beyond its own drive logs,
# which it reads ahead on a thread (read_ahead.hpp); uses Eigen and the standard library only.
add_library(ldvrig_nav
  src/alignment.cpp
  src/bench_fit.cpp
  src/bench_geometry.cpp
  src/bench_planner.cpp
  src/csv_reader.cpp
  src/dead_reckoning.cpp
  src/drive_io.cpp
  src/dynamic_check.cpp
  src/drive_simulator.cpp
  src/earth.cpp
  src/error_tracker.cpp
  src/imu_synthesis.cpp
  src/ins_error_model.cpp
  src/insmech.cpp
  src/integrated_navigation.cpp
  src/ldv_calibration.cpp
  src/ldv_installation.cpp
  src/ldv_model.cpp
  src/navigation_run.cpp
  src/pure_ins.cpp
  src/record_format.cpp
  src/road_roughness.cpp
  src/rotation.cpp
  src/route.cpp
  src/scenario.cpp
  src/sensor_models.cpp
  src/vehicle_motion.cpp
)
target_include_directories(ldvrig_nav PUBLIC include)
target_link_libraries(ldvrig_nav PUBLIC Eigen3::Eigen)
ldvrig_layer_check(ldvrig_nav)
