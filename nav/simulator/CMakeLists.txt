# simulator: a drive simulated from a scenario (route, vehicle, road, IMU, LDV and DGPS with their errors).
add_library(ldvrig_nav_simulator
  src/continuous_imu.cpp
  src/drive_simulator.cpp
  src/inverse_mechanization.cpp
  src/road_roughness.cpp
  src/route.cpp
  src/scenario.cpp
  src/sensor_models.cpp
  src/vehicle_motion.cpp
)
target_include_directories(ldvrig_nav_simulator PUBLIC include)
target_link_libraries(ldvrig_nav_simulator
  PUBLIC ldvrig_nav_earth ldvrig_nav_drive_files ldvrig_nav_inertial ldvrig_nav_velocity_sensors)
ldvrig_layer_check(ldvrig_nav_simulator)
