# inertial: strapdown mechanization, static alignment, pure INS, its error model, runs over a drive.
add_library(ldvrig_nav_inertial
  src/alignment.cpp
  src/chi_square.cpp
  src/coning_sculling.cpp
  src/error_tracker.cpp
  src/imu_gaps.cpp
  src/ins_error_model.cpp
  src/insmech.cpp
  src/navigation_run.cpp
  src/pure_ins.cpp
)
target_include_directories(ldvrig_nav_inertial PUBLIC include)
target_link_libraries(ldvrig_nav_inertial PUBLIC ldvrig_nav_earth ldvrig_nav_drive_files)
ldvrig_layer_check(ldvrig_nav_inertial)
