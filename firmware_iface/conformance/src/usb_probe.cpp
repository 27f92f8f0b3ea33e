#include "ldvrig/conformance/usb_probe.hpp"

#include <libusb.h>

#include <string>

#include "ldvrig/base/monotonic_seconds.hpp"
#include "ldvrig/firmware_iface/ldv_device.hpp"
#include "ldvrig/firmware_iface/protocol.hpp"

namespace ldvrig::conformance {

namespace {

[[noreturn]] void fail(const std::string& what, int code) {
  throw firmware_iface::UsbError("conformance: " + what + ": " + libusb_error_name(code));
}

}  // namespace

ControlResult UsbProbe::control(std::uint8_t request_type, std::uint8_t request, std::uint16_t value, std::uint16_t index,
                                std::uint16_t length, std::vector<std::uint8_t> out_data) {
  ControlResult r;
  std::vector<std::uint8_t> buffer = (request_type & 0x80U) != 0 ? std::vector<std::uint8_t>(length) : std::move(out_data);
  const int n = libusb_control_transfer(handle_, request_type, request, value, index, buffer.empty() ? nullptr : buffer.data(),
                                        static_cast<std::uint16_t>(buffer.size()), static_cast<unsigned>(timeout_.count()));
  if (n == LIBUSB_ERROR_PIPE) {
    r.stalled = true;
    return r;
  }
  if (n < 0) fail("control request 0x" + std::to_string(request), n);
  if ((request_type & 0x80U) != 0) r.reply.assign(buffer.begin(), buffer.begin() + n);
  return r;
}

DeviceDescriptor UsbProbe::device_descriptor() {
  libusb_device_descriptor d{};
  if (const int e = libusb_get_device_descriptor(libusb_get_device(handle_), &d); e != 0) fail("device descriptor", e);
  DeviceDescriptor out;
  out.bcd_usb = d.bcdUSB;
  out.vendor = d.idVendor;
  out.product = d.idProduct;
  out.device_class = d.bDeviceClass;
  out.max_packet_size0 = d.bMaxPacketSize0;
  out.manufacturer = d.iManufacturer;
  out.product_string = d.iProduct;
  out.serial_string = d.iSerialNumber;
  out.configurations = d.bNumConfigurations;
  return out;
}

ConfigurationDescriptor UsbProbe::configuration_descriptor() {
  libusb_config_descriptor* c = nullptr;
  if (const int e = libusb_get_config_descriptor(libusb_get_device(handle_), 0, &c); e != 0) fail("configuration descriptor", e);
  ConfigurationDescriptor out;
  out.value = c->bConfigurationValue;
  out.attributes = c->bmAttributes;
  out.max_power = c->MaxPower;
  out.interfaces = c->bNumInterfaces;
  if (c->bNumInterfaces >= 1 && c->interface[0].num_altsetting >= 1) {
    const libusb_interface_descriptor& i = c->interface[0].altsetting[0];
    out.interface_number = i.bInterfaceNumber;
    out.interface_class = i.bInterfaceClass;
    out.endpoints = i.bNumEndpoints;
    if (i.bNumEndpoints >= 1) {
      out.endpoint_address = i.endpoint[0].bEndpointAddress;
      out.endpoint_attributes = i.endpoint[0].bmAttributes;
      out.endpoint_max_packet = i.endpoint[0].wMaxPacketSize;
    }
  }
  libusb_free_config_descriptor(c);
  return out;
}

std::optional<std::vector<std::uint8_t>> UsbProbe::string_descriptor(std::uint8_t index, std::uint16_t language) {
  const ControlResult r = control(LIBUSB_ENDPOINT_IN, LIBUSB_REQUEST_GET_DESCRIPTOR,
                                  static_cast<std::uint16_t>((LIBUSB_DT_STRING << 8) | index), language, 255);
  if (r.stalled) return std::nullopt;
  return r.reply;
}

Transfer UsbProbe::bulk_read(int length, std::chrono::milliseconds timeout) {
  Transfer t;
  t.bytes.resize(static_cast<std::size_t>(length));
  int got = 0;
  const int e = libusb_bulk_transfer(handle_, firmware_iface::kStreamEndpoint, t.bytes.data(), length, &got,
                                     static_cast<unsigned>(timeout.count()));
  t.arrived_s = base::monotonic_seconds();
  if (e != 0 && e != LIBUSB_ERROR_TIMEOUT) fail("bulk read", e);
  t.bytes.resize(static_cast<std::size_t>(got));
  return t;
}

}  // namespace ldvrig::conformance
