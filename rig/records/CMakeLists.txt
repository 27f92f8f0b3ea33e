# records: the outcome model, the result stores (SQLite, PostgreSQL) and their sync, the HTML
# reports and their SVG charts, the fleet's statistics, the check of a record against its captures.
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET libpq)
add_library(ldvrig_records src/database_name.cpp src/fleet_report.cpp src/fleet_stats.cpp src/html_report.cpp src/junit_of_record.cpp src/junit_report.cpp src/open_result_store.cpp src/outcome.cpp
  src/postgres_result_store.cpp src/record_check.cpp src/result_sync.cpp src/run_id.cpp src/run_summary_json.cpp src/sqlite_result_store.cpp src/svg_chart.cpp src/versioned_label.cpp)
target_include_directories(ldvrig_records PUBLIC include)
target_link_libraries(ldvrig_records PUBLIC nlohmann_json::nlohmann_json PRIVATE ldvrig_rig_files ldvrig_base PkgConfig::SQLITE3 PkgConfig::LIBPQ fmt::fmt)
ldvrig_layer_check(ldvrig_records)
