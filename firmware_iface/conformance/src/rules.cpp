#include "ldvrig/conformance/rules.hpp"

#include <array>
#include <stdexcept>
#include <string>

namespace ldvrig::conformance {

namespace {

constexpr std::array kRules{
    Rule{"device-descriptor", "1", "idVendor:idProduct 1209:0001, bcdUSB 0x0200, class per interface, bMaxPacketSize0 64, strings 1, 2, 3, one configuration"},
    Rule{"configuration", "1", "one configuration (value 1, bus powered, 100 mA), interface 0 of class 0xFF with one endpoint: 0x81, bulk IN, 512 bytes"},
    Rule{"strings", "1", "string 0 offers US English (0x0409); strings 1, 2 and 3 are there; the serial number is IDENTIFY's"},
    Rule{"identify", "2", "IDENTIFY answers 64 bytes: protocol major 1, a serial of 1 to 16 printable characters NUL-padded, a printable firmware version, a finite positive wavelength, a highest rate and a resolution of at least 1"},
    Rule{"unknown-request", "2", "a request the device does not know (IN 0x07, OUT 0x00 and 0x07) is answered with a STALL"},
    Rule{"wrong-direction", "2", "IDENTIFY and GET_STATUS sent host-to-device, START_STREAM and SET_RATE sent device-to-host, are answered with a STALL"},
    Rule{"wrong-length", "2", "IDENTIFY with wLength 63, GET_STATUS with 31, START_STREAM with 4 bytes of data, are answered with a STALL"},
    Rule{"stall-changes-nothing", "2", "after those STALLs the device is as before: stopped, the same rate, no test pattern, nothing sent"},
    Rule{"set-rate-range", "2", "SET_RATE 0 and max_rate_hz + 1 are answered with a STALL and change nothing; 1 and max_rate_hz are taken, as GET_STATUS then says"},
    Rule{"set-rate-while-streaming", "2", "SET_RATE while streaming is answered with a STALL, and the rate stays"},
    Rule{"get-status", "2", "GET_STATUS answers 32 bytes: the streaming and test-pattern flags as they are, the rate set, frames sent at least those received, an uptime that rises, reserved bytes 0"},
    Rule{"sequence", "3", "the first frame after START_STREAM has sequence 0, and each next one the sequence before plus 1 while the host reads"},
    Rule{"crc", "3", "every frame's CRC-32 (ISO-HDLC) over bytes 0-27 is right"},
    Rule{"timestamps", "3", "device timestamps rise by one output period a frame, within 2 %, modulo 2^32"},
    Rule{"whole-frames", "3", "every transfer of whole 512-byte packets carries whole frames: its length a multiple of 32, a sync word every 32 bytes"},
    Rule{"short-packet", "3", "a transfer ends at the latest 10 ms after its first frame: at 1 kHz 95 % of the transfers span at most 10 ms of device time (and one period), none more than 50 ms; at 10 Hz 95 % carry one frame, none more than two"},
    Rule{"frame-fields", "3", "frames carry the resolution IDENTIFY gave, reserved bytes 26-27 zero, flag bits 6-15 zero, no test-pattern flag while it is off"},
    Rule{"start-while-streaming", "2", "START_STREAM while streaming is ignored: the sequence goes on"},
    Rule{"stop", "2", "after STOP_STREAM the frames end (those already made may still come) and GET_STATUS says stopped"},
    Rule{"test-pattern", "3", "while the test pattern is on, frame n carries counts n and -n and flag bit 5; GET_STATUS says it is on, and off after SET_TEST_PATTERN 0"},
    Rule{"drop-counter", "3", "when the host stops reading, the device drops the newest frames and counts them: the gaps in the sequence equal the growth of GET_STATUS's dropped frames"},
    Rule{"versions", "4", "every frame carries IDENTIFY's protocol version (major 1; a newer minor is accepted)"},
};

}  // namespace

std::span<const Rule> rules() { return kRules; }

const Rule& rule(std::string_view id) {
  for (const Rule& r : kRules)
    if (r.id == id) return r;
  throw std::out_of_range("no conformance rule " + std::string(id));
}

}  // namespace ldvrig::conformance
