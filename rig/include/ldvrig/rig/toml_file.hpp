#pragma once
// Parsing a TOML file, with a syntax error reported as ConfigError "file:line: what".
#include <filesystem>

#include <toml++/toml.h>

namespace ldvrig::rig {

toml::table parse_toml_file(const std::filesystem::path& file);

}  // namespace ldvrig::rig
