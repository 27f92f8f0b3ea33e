# velocity_aided: the Kalman calibration of the LDV, dead reckoning, DGPS/INS/LDV navigation.
add_library(ldvrig_nav_velocity_aided src/dead_reckoning.cpp src/integrated_navigation.cpp src/ldv_calibration.cpp src/ldv_track_sensor.cpp
                                      src/odometer_track_sensor.cpp)
target_include_directories(ldvrig_nav_velocity_aided PUBLIC include)
target_link_libraries(ldvrig_nav_velocity_aided PUBLIC ldvrig_nav_inertial ldvrig_nav_velocity_sensors ldvrig_nav_drive_files)
ldvrig_layer_check(ldvrig_nav_velocity_aided)
