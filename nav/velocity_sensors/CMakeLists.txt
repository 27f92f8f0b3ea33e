# velocity_sensors: the 2D LDV's model and its installation on the vehicle; the odometer's.
add_library(ldvrig_nav_velocity_sensors src/ldv_installation.cpp src/ldv_model.cpp src/odometer_model.cpp)
target_include_directories(ldvrig_nav_velocity_sensors PUBLIC include)
target_link_libraries(ldvrig_nav_velocity_sensors PUBLIC ldvrig_nav_earth)
ldvrig_layer_check(ldvrig_nav_velocity_sensors)
