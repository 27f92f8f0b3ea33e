# files: reading and writing the rig's files (TOML, JSON, versioned files, SHA-256).
find_package(OpenSSL REQUIRED)
add_library(ldvrig_rig_files src/json_file.cpp src/json_known_keys.cpp src/nearest_name.cpp src/sha256_file.cpp src/streamed_file.cpp src/toml_file.cpp src/utf8.cpp src/versioned_file.cpp src/whole_file.cpp)
target_include_directories(ldvrig_rig_files PUBLIC include PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(ldvrig_rig_files PUBLIC tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json PRIVATE OpenSSL::Crypto fmt::fmt)
ldvrig_layer_check(ldvrig_rig_files)
