#include "ldvrig/rig/procedures/ldv_identity_json.hpp"

#include <fmt/format.h>

namespace ldvrig::rig {

nlohmann::json identity_json(const firmware_iface::Identity& id) {
  return {{"serial", id.serial},
          {"firmware_version", id.firmware_version},
          {"hardware_revision", id.hardware_revision},
          {"protocol", fmt::format("{}.{}", id.protocol_major, id.protocol_minor)},
          {"wavelength_nm", id.wavelength_nm},
          {"design_inclination_deg", id.design_inclination_deg},
          {"factory_dtheta1_deg", id.factory_dtheta1_deg},
          {"factory_dtheta2_deg", id.factory_dtheta2_deg},
          {"factory_scale", id.factory_scale},
          {"max_rate_hz", id.max_rate_hz},
          {"frequency_resolution_hz", id.frequency_lsb_mhz * 1e-3}};
}

}  // namespace ldvrig::rig
