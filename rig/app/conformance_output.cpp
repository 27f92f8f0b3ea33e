#include "conformance_output.hpp"

#include <fmt/format.h>

namespace ldvrig::app {

namespace {

using conformance::Verdict;

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::kPass: return "PASS";
    case Verdict::kFail: return "FAIL";
    case Verdict::kNotRun: return "NOT RUN";
  }
  return "?";
}

std::size_t count(const conformance::ConformanceReport& r, Verdict v) {
  std::size_t n = 0;
  for (const auto& x : r.results) n += x.verdict == v ? 1 : 0;
  return n;
}

}  // namespace

int conformance_exit_code(const conformance::ConformanceReport& r) {
  if (r.any_failed()) return 1;
  return r.conforms() ? 0 : 2;
}

nlohmann::json conformance_json(const conformance::ConformanceReport& r, const std::string& device) {
  nlohmann::json rules = nlohmann::json::array();
  for (const auto& x : r.results)
    rules.push_back({{"rule", x.rule->id}, {"section", x.rule->section}, {"statement", x.rule->statement},
                     {"verdict", verdict_name(x.verdict)}, {"detail", x.detail}});
  nlohmann::json j{{"device", device},
                   {"protocol", "firmware_iface/PROTOCOL.md 1.0"},
                   {"conforms", r.conforms()},
                   {"passed", count(r, Verdict::kPass)},
                   {"failed", count(r, Verdict::kFail)},
                   {"not_run", count(r, Verdict::kNotRun)},
                   {"seconds", r.seconds},
                   {"rules", rules}};
  if (!r.stopped_because.empty()) j["stopped_because"] = r.stopped_because;
  return j;
}

std::string conformance_table(const conformance::ConformanceReport& r, const std::string& device) {
  std::string out = fmt::format("{:<26} {:<4} {:<8} {}\n", "rule", "sec.", "verdict", "what was seen");
  for (const auto& x : r.results)
    out += fmt::format("{:<26} {:<4} {:<8} {}\n", x.rule->id, x.rule->section, verdict_name(x.verdict),
                       x.verdict == Verdict::kPass ? std::string(x.rule->statement) : x.detail);
  if (!r.stopped_because.empty()) out += "the suite stopped: " + r.stopped_because + "\n";
  const std::size_t total = r.results.size();
  if (r.conforms()) {
    out += fmt::format("{}: conforms to PROTOCOL.md 1.0 ({} of {} rules, {:.1f} s)\n", device, total, total, r.seconds);
  } else if (r.any_failed()) {
    std::string broken;
    for (const auto& x : r.results)
      if (x.verdict == Verdict::kFail) broken += (broken.empty() ? "" : ", ") + std::string(x.rule->id);
    out += fmt::format("{}: does NOT conform to PROTOCOL.md 1.0: {} of {} rules broken ({}); {} not run ({:.1f} s)\n", device,
                       count(r, Verdict::kFail), total, broken, count(r, Verdict::kNotRun), r.seconds);
  } else {
    out += fmt::format("{}: not judged: {} of {} rules could not be run ({:.1f} s)\n", device, count(r, Verdict::kNotRun), total, r.seconds);
  }
  return out;
}

}  // namespace ldvrig::app
