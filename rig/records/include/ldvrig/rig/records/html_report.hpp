#pragma once
// A self-contained HTML report of a test record (no network, no files beside it): the verdict
// first, the DUT, station and software, the measurement table, and the plots as inline SVG:
// probe outputs per pose, the fit against the truth, residuals, speed linearity, the dynamic
// check over time.
#include <filesystem>

#include <nlohmann/json.hpp>

namespace ldvrig::rig {

void write_html_report(const nlohmann::json& record, const std::filesystem::path& file);

}  // namespace ldvrig::rig
