# importers: recorders' logs read into a drive folder's records (docs/drive-format.md, "Importing").
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
add_library(ldvrig_nav_importers src/checked_import.cpp src/gps_time_line.cpp src/kf_gins_text.cpp src/matlab_columns.cpp src/novatel_ascii.cpp
  src/recorder_frames.cpp src/static_period_finder.cpp src/text_source.cpp)
target_include_directories(ldvrig_nav_importers PUBLIC include)
target_link_libraries(ldvrig_nav_importers PUBLIC ldvrig_nav_drive_files PRIVATE ZLIB::ZLIB PkgConfig::MATIO)
ldvrig_layer_check(ldvrig_nav_importers)
