#pragma once
// The mapping file of `ldvrig import matlab` (TOML, docs/drive-format.md): which variables of
// which MAT files are the IMU's, the GNSS's and the reference's columns, and in what units.
// Every key checked as ldvrig's TOML files are (an unknown one is an error naming the nearest).
#include <filesystem>

#include "ldvrig/nav/importers/matlab_columns.hpp"

namespace ldvrig::rig {

nav::MatlabMapping read_matlab_mapping(const std::filesystem::path& file);

}  // namespace ldvrig::rig
