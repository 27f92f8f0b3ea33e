#pragma once
// An LDV's identity as JSON, for `ldvrig ldv info` and the test records.
#include <nlohmann/json.hpp>

#include "ldvrig/firmware_iface/protocol.hpp"

namespace ldvrig::rig {

nlohmann::json identity_json(const firmware_iface::Identity& id);

}  // namespace ldvrig::rig
