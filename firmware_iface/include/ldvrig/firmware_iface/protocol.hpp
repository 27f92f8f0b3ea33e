#pragma once
// The contract between the LDV's firmware and the host, as firmware_iface/PROTOCOL.md states
// it: USB identity, vendor control requests, and the layouts of their replies. Everything
// multi-byte is little-endian; the codecs here are the only place that packs or unpacks them.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

namespace ldvrig::firmware_iface {

inline constexpr std::uint16_t kVendorId = 0x1209;   // pid.codes
inline constexpr std::uint16_t kProductId = 0x0001;  // pid.codes test PID: development only
inline constexpr std::uint8_t kStreamEndpoint = 0x81;
inline constexpr int kInterface = 0;
inline constexpr std::uint8_t kProtocolMajor = 1;
inline constexpr std::uint8_t kProtocolMinor = 0;

// Vendor requests on endpoint 0 (bmRequestType 0xC0 device-to-host, 0x40 host-to-device).
enum class Request : std::uint8_t {
  kIdentify = 0x01,        // IN, 64 bytes: Identity
  kStartStream = 0x02,     // OUT
  kStopStream = 0x03,      // OUT
  kSetRate = 0x04,         // OUT, wValue = rate in Hz, low 16 bits; wIndex = high 16 bits
  kGetStatus = 0x05,       // IN, 32 bytes: DeviceStatus
  kSetTestPattern = 0x06,  // OUT, wValue 1 on, 0 off
};
inline constexpr std::uint8_t kRequestTypeIn = 0xC0;
inline constexpr std::uint8_t kRequestTypeOut = 0x40;

// A reply or frame that breaks the contract; the message says which field and why.
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Identity {
  static constexpr std::size_t kSize = 64;
  std::uint8_t protocol_major = kProtocolMajor;
  std::uint8_t protocol_minor = kProtocolMinor;
  std::uint16_t hardware_revision = 0;
  std::string serial;            // up to 16 ASCII characters
  std::string firmware_version;  // up to 16
  float wavelength_nm = 532.0f;
  float design_inclination_deg = 70.0f;
  float factory_dtheta1_deg = 0.0f;  // the factory calibration the device carries
  float factory_dtheta2_deg = 0.0f;
  float factory_scale = 0.0f;
  std::uint32_t max_rate_hz = 20000;
  std::uint32_t frequency_lsb_mhz = 1000;  // Doppler frequency per count of a frame, mHz

  std::array<std::uint8_t, kSize> encode() const;
  // Throws ProtocolError on a short reply or an unknown major version (naming both versions).
  static Identity decode(std::span<const std::uint8_t> bytes);
};

struct DeviceStatus {
  static constexpr std::size_t kSize = 32;
  std::uint32_t frames_sent = 0;
  std::uint32_t frames_dropped = 0;  // the device's own FIFO overflowed
  std::uint32_t rate_hz = 0;
  bool streaming = false;
  bool test_pattern = false;
  double temperature_c = 0.0;  // 0.01 deg C on the wire
  std::uint32_t uptime_ms = 0;

  std::array<std::uint8_t, kSize> encode() const;
  static DeviceStatus decode(std::span<const std::uint8_t> bytes);
};

// Throws ProtocolError "the LDV speaks protocol 2.x; this ldvrig speaks 1.x" for another major.
void check_protocol_version(std::uint8_t major, std::uint8_t minor);

}  // namespace ldvrig::firmware_iface
