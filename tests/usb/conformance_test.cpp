// The conformance suite against the emulated LDV (the device library on the host port): the device
// conforms, and each mutant, a device that breaks one rule of PROTOCOL.md, fails exactly that
// rule's check and no other; every rule has its mutant, so no check is one that cannot fail.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <fstream>
#include <set>
#include <string>

#include "ldvrig/conformance/conformance.hpp"
#include "ldvrig/firmware_iface/ldv_device.hpp"
#include "ldvrig/fixtures/emulated_ldv.hpp"
#include "ldvrig/fixtures/ldv_mutant.hpp"

namespace {

using namespace ldvrig;
using conformance::Verdict;

conformance::ConformanceReport run_against(std::optional<std::string> mutant, std::uint8_t protocol_minor = 0) {
  fixtures::LdvDut dut;
  dut.protocol_minor = protocol_minor;
  dut.fifo_frames = 1U << 14;  // full in 0.33 s at 50 kHz: the drop check waits no longer
  dut.mutant = std::move(mutant);
  fixtures::EmulatedLdv ldv(dut, [](double) { return nav::BenchPose{1.0, 0.0, 0.0}; });
  firmware_iface::UsbContext usb;
  firmware_iface::LdvDevice device(usb);
  conformance::ConformanceOptions options;
  options.drop_bound_s = 3.0;
  return conformance::run_conformance(device.handle(), options);
}

std::set<std::string> with(const conformance::ConformanceReport& r, Verdict v) {
  std::set<std::string> ids;
  for (const auto& x : r.results)
    if (x.verdict == v) ids.emplace(x.rule->id);
  return ids;
}

std::string details(const conformance::ConformanceReport& r) {
  std::string out = r.stopped_because.empty() ? "" : "stopped: " + r.stopped_because + "\n";
  for (const auto& x : r.results)
    if (x.verdict != Verdict::kPass) out += std::string(x.rule->id) + ": " + x.detail + "\n";
  return out;
}

TEST(Conformance, EveryRuleHasAMutantAndEveryMutantARule) {
  std::set<std::string> rules, mutants;
  for (const auto& r : conformance::rules()) rules.emplace(r.id);
  for (std::string_view m : fixtures::ldv_mutant_names()) mutants.emplace(m);
  EXPECT_EQ(rules, mutants);
  EXPECT_EQ(rules.size(), conformance::rules().size()) << "a rule's id twice";
}

TEST(Conformance, TheEmulatedLdvConformsToEveryRule) {
  const auto r = run_against(std::nullopt);
  EXPECT_TRUE(r.conforms()) << details(r);
  EXPECT_EQ(with(r, Verdict::kPass).size(), conformance::rules().size());
}

// PROTOCOL.md section 4: a newer minor version adds only what an older host may ignore.
TEST(Conformance, ADeviceOfANewerMinorVersionConforms) {
  const auto r = run_against(std::nullopt, 3);
  EXPECT_TRUE(r.conforms()) << details(r);
}

TEST(Conformance, AnUnknownMutantIsRefusedNamingTheKnownOnes) {
  EXPECT_THAT([] { fixtures::LdvMutant("crcc", 50000); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("one per conformance rule: device-descriptor")));
}

class MutantLdv : public ::testing::TestWithParam<std::string> {};

TEST_P(MutantLdv, FailsExactlyItsRulesCheck) {
  const auto r = run_against(GetParam());
  EXPECT_EQ(with(r, Verdict::kFail), std::set<std::string>{GetParam()}) << details(r);
  EXPECT_TRUE(with(r, Verdict::kNotRun).empty()) << details(r);
  for (const auto& x : r.results)
    if (x.rule->id == GetParam()) {
      EXPECT_FALSE(x.detail.empty());
    }
}

std::vector<std::string> mutant_names() {
  std::vector<std::string> names;
  for (std::string_view m : fixtures::ldv_mutant_names()) names.emplace_back(m);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Conformance, MutantLdv, ::testing::ValuesIn(mutant_names()), [](const auto& p) {
  std::string name;
  for (char c : p.param) name += c == '-' ? '_' : c;
  return name;
});

}  // namespace

namespace {

// docs/firmware.md's table of the rules is the suite's: the same ids, sections and statements, in order.
TEST(Conformance, TheDocsTableIsTheSuitesRules) {
  std::ifstream doc(LDVRIG_DOCS_DIR "/firmware.md");
  ASSERT_TRUE(doc) << LDVRIG_DOCS_DIR "/firmware.md";
  std::vector<std::array<std::string, 3>> rows;
  bool inside = false;
  for (std::string line; std::getline(doc, line);) {
    if (line.starts_with("## ")) inside = line.starts_with("## Conformance");
    if (!inside || !line.starts_with("| `")) continue;
    const auto id_end = line.find("` | ");
    const auto section_end = line.find(" | ", id_end + 4);
    ASSERT_NE(section_end, std::string::npos) << line;
    ASSERT_TRUE(line.ends_with(" |")) << line;
    rows.push_back({line.substr(3, id_end - 3), line.substr(id_end + 4, section_end - id_end - 4),
                    line.substr(section_end + 3, line.size() - section_end - 5)});
  }
  const auto rules = ldvrig::conformance::rules();
  ASSERT_EQ(rows.size(), rules.size());
  for (std::size_t i = 0; i < rules.size(); ++i) {
    EXPECT_EQ(rows[i][0], rules[i].id);
    EXPECT_EQ(rows[i][1], rules[i].section) << rules[i].id;
    EXPECT_EQ(rows[i][2], rules[i].statement) << rules[i].id;
  }
}

}  // namespace
