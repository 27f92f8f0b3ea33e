#pragma once
// `ldv conformance`'s answer: a table of the rules (section, verdict, what was seen) and a verdict
// line, or the same as JSON; and its exit code (0 conforms, 1 a rule broken, 2 a rule not run).
#include <string>

#include <nlohmann/json.hpp>

#include "ldvrig/conformance/conformance.hpp"

namespace ldvrig::app {

nlohmann::json conformance_json(const conformance::ConformanceReport& r, const std::string& device);
std::string conformance_table(const conformance::ConformanceReport& r, const std::string& device);
int conformance_exit_code(const conformance::ConformanceReport& r);

}  // namespace ldvrig::app
