#pragma once
// Every key of a JSON file is one its kind knows, as TomlReader does for TOML: a misspelt optional
// key ("lever_arm" for "lever_arm_m") would otherwise read as absent and change a result silently.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ldvrig::rig {

// `known` lists key paths ("ldv.theta_d_deg"); a path that others extend ("ldv") is an object
// whose keys are checked in turn, and "generator.*" takes anything under generator (what a writer
// records for people, read by nothing). An unknown key throws InputError naming the file and the
// key path, with the nearest known key at its level ("did you mean lever_arm_m?").
void refuse_unknown_json_keys(const nlohmann::json& j, const std::vector<std::string>& known, const std::filesystem::path& file);

}  // namespace ldvrig::rig
