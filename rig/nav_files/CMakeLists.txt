# nav_files: the files of the navigation commands (drive.json, calib.json, summaries and error series).
add_library(ldvrig_nav_files src/drive_metadata.cpp src/matlab_mapping_file.cpp src/nav_outputs.cpp)
target_include_directories(ldvrig_nav_files PUBLIC include)
target_link_libraries(ldvrig_nav_files PUBLIC ldvrig_nav_importers ldvrig_nav_inertial ldvrig_nav_simulator ldvrig_nav_velocity_sensors ldvrig_rig_files nlohmann_json::nlohmann_json PRIVATE fmt::fmt)
ldvrig_layer_check(ldvrig_nav_files)
