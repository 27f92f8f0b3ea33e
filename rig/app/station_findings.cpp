#include "station_findings.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "ldvrig/firmware_iface/ldv_device.hpp"
#include "ldvrig/rig/bench/bench_session.hpp"
#include "ldvrig/rig/bench/certificates.hpp"
#include "ldvrig/rig/procedures/test_run.hpp"

namespace ldvrig::app {

namespace {

namespace fw = firmware_iface;
using Verdict = rig::StationFinding::Verdict;

rig::StationFinding check_ldv(bool look, const std::optional<std::string>& serial) {
  if (!look) return {"ldv", "identifies", Verdict::kWarn, "not checked (--no-ldv)"};
  try {
    fw::UsbContext usb;
    fw::LdvDevice ldv(usb, serial);
    const fw::Identity& id = ldv.identity();
    return {"ldv", "identifies", Verdict::kOk,
            fmt::format("{}: serial {}, protocol {}.{}, firmware {}, {:g} nm", ldv.describe(), id.serial, id.protocol_major,
                        id.protocol_minor, id.firmware_version, id.wavelength_nm)};
  } catch (const std::exception& e) {
    return {"ldv", "identifies", Verdict::kFail, e.what()};
  }
}

rig::StationFinding check_certificates(const rig::StationConfig& c) {
  if (c.certificates.empty())
    return {"station", "certificates", Verdict::kWarn, "none recorded ([[certificates]]): the FAT's truth has no traceable calibration"};
  const std::vector<rig::Certificate> expired = rig::expired_certificates(c, rig::utc_now());
  std::vector<std::string> all;
  for (const rig::Certificate& x : c.certificates) all.push_back(fmt::format("{} {} due {}", x.instrument, x.id, x.due));
  if (expired.empty()) return {"station", "certificates", Verdict::kOk, fmt::format("{}", fmt::join(all, "; "))};
  std::vector<std::string> late;
  for (const rig::Certificate& x : expired) late.push_back(fmt::format("{} ({} was due {})", x.instrument, x.id, x.due));
  return {"station", "certificates", Verdict::kFail, fmt::format("expired: {}: a FAT refuses this station", fmt::join(late, "; "))};
}

}  // namespace

std::vector<rig::StationFinding> station_findings(const rig::StationConfig& config, bool ldv, const std::optional<std::string>& ldv_serial) {
  std::vector<rig::StationFinding> findings;
  {
    rig::BenchSession session(config, rig::SessionMode::kReadOnly);  // reads only: moves and arms nothing
    findings = rig::check_station(session);
  }
  findings.push_back(check_certificates(config));
  findings.push_back(check_ldv(ldv, ldv_serial));
  return findings;
}

nlohmann::json findings_json(const rig::StationConfig& config, const std::vector<rig::StationFinding>& findings) {
  bool usable = true;
  nlohmann::json checks = nlohmann::json::array();
  for (const auto& f : findings) {
    usable = usable && f.verdict != Verdict::kFail;
    checks.push_back({{"device", f.device}, {"check", f.check}, {"verdict", to_string(f.verdict)}, {"detail", f.detail}});
  }
  return {{"station", config.id}, {"usable", usable}, {"checks", checks}};
}

}  // namespace ldvrig::app
