#pragma once
// Run ids that are unique whatever the timing: two FATs of one DUT started in the same millisecond
// on two stations get two ids. "fat-LDV-SIM-0001-0193c1f2-7b3a-7c41-9d2e-5f6a7b8c9d0e": the kind,
// the DUT serial and a UUIDv7 (RFC 9562: 48 bits of Unix milliseconds, then 74 random bits), so
// that ids also sort by the time they were made.
#include <string>

namespace ldvrig::rig {

std::string new_uuid_v7();
std::string new_run_id(const std::string& kind, const std::string& dut_serial);

}  // namespace ldvrig::rig
