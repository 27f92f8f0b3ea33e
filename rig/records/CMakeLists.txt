# records: the outcome model, the result store (SQLite), the HTML report and its SVG charts, the
# check of a record against its captures.
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
add_library(ldvrig_records src/html_report.cpp src/outcome.cpp src/record_check.cpp src/run_id.cpp src/sqlite_result_store.cpp src/svg_chart.cpp)
target_include_directories(ldvrig_records PUBLIC include)
target_link_libraries(ldvrig_records PUBLIC nlohmann_json::nlohmann_json PRIVATE ldvrig_rig_files PkgConfig::SQLITE3 fmt::fmt)
ldvrig_layer_check(ldvrig_records)
