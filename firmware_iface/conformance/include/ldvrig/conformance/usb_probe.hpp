#pragma once
// The device as the conformance suite sees it: raw control requests (any bmRequestType, value,
// index and length, a STALL told apart from a reply), the descriptors, and synchronous bulk reads
// of one transfer each, stamped on the host's clock. Every wait is bounded by its timeout.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

struct libusb_device_handle;

namespace ldvrig::conformance {

struct ControlResult {
  bool stalled = false;
  std::vector<std::uint8_t> reply;  // an IN request's answer
};

struct Transfer {
  std::vector<std::uint8_t> bytes;
  double arrived_s = 0.0;  // host monotonic seconds
};

struct DeviceDescriptor {
  std::uint16_t bcd_usb = 0, vendor = 0, product = 0;
  std::uint8_t device_class = 0, max_packet_size0 = 0, manufacturer = 0, product_string = 0, serial_string = 0, configurations = 0;
};

struct ConfigurationDescriptor {
  std::uint8_t value = 0, attributes = 0, max_power = 0, interfaces = 0;
  std::uint8_t interface_number = 0xFF, interface_class = 0, endpoints = 0;
  std::uint8_t endpoint_address = 0, endpoint_attributes = 0;
  std::uint16_t endpoint_max_packet = 0;
};

class UsbProbe {
 public:
  UsbProbe(libusb_device_handle* handle, std::chrono::milliseconds timeout) : handle_(handle), timeout_(timeout) {}

  // Throws UsbError for anything but a reply or a STALL (a timeout, an unplug).
  ControlResult control(std::uint8_t request_type, std::uint8_t request, std::uint16_t value, std::uint16_t index,
                        std::uint16_t length, std::vector<std::uint8_t> out_data = {});
  DeviceDescriptor device_descriptor();
  ConfigurationDescriptor configuration_descriptor();
  std::optional<std::vector<std::uint8_t>> string_descriptor(std::uint8_t index, std::uint16_t language);  // empty: STALL
  // One bulk IN transfer of `length` bytes; empty bytes when none came within `timeout`.
  Transfer bulk_read(int length, std::chrono::milliseconds timeout);

 private:
  libusb_device_handle* handle_;
  std::chrono::milliseconds timeout_;
};

}  // namespace ldvrig::conformance
