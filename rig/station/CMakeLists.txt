# station: the station server of `ldvrig serve` (the operator's page and the JSON API), on cpp-httplib.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# The page is one HTML file built into the program (no external assets, nothing to install beside it).
set(station_page ${CMAKE_CURRENT_SOURCE_DIR}/page/station.html)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${station_page})
file(READ ${station_page} STATION_PAGE)
configure_file(src/station_page.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/station_page.cpp @ONLY)

add_library(ldvrig_station
  src/access_policy.cpp
  src/run_board.cpp
  src/run_request.cpp
  src/runs_folder.cpp
  src/station_server.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/station_page.cpp
)
target_include_directories(ldvrig_station PUBLIC include PRIVATE src)
target_link_libraries(ldvrig_station PUBLIC ldvrig_procedures ldvrig_records ldvrig_bench ldvrig_rig_files nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::HTTPLIB Threads::Threads)
ldvrig_layer_check(ldvrig_station)
