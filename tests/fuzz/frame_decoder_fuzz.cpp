// libFuzzer target for the LDV frame codec. Any bytes, fed to the decoder whole or cut in two at
// a point the input chooses, must give the same frames and counters, never a crash; every frame
// it hands out must round-trip through the encoder bit for bit.
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "ldvrig/firmware_iface/frame_codec.hpp"
#include "ldvrig/firmware_iface/protocol.hpp"

namespace {

using namespace ldvrig::firmware_iface;

struct Decoded {
  std::vector<Frame> frames;
  DecoderCounters counters;
  bool refused = false;  // a frame of another major version
};

Decoded decode(std::span<const std::uint8_t> bytes, std::size_t cut) {
  Decoded d;
  FrameDecoder decoder;
  try {
    decoder.feed(bytes.first(cut), d.frames);
    decoder.feed(bytes.subspan(cut), d.frames);
  } catch (const ProtocolError&) {
    d.refused = true;
  }
  d.counters = decoder.counters();
  return d;
}

bool same(const DecoderCounters& a, const DecoderCounters& b) {
  return a.frames == b.frames && a.crc_errors == b.crc_errors && a.bytes_skipped == b.bytes_skipped && a.gaps == b.gaps &&
         a.missing == b.missing;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::span<const std::uint8_t> bytes(data + 1, size - 1);
  const Decoded whole = decode(bytes, 0);
  const Decoded cut = decode(bytes, data[0] % (bytes.size() + 1));
  if (whole.refused != cut.refused) std::abort();
  if (!whole.refused && (whole.frames != cut.frames || !same(whole.counters, cut.counters))) std::abort();
  for (const Frame& f : whole.frames) {
    std::vector<Frame> again;
    FrameDecoder d;
    d.feed(encode_frame(f), again);
    if (again.size() != 1 || again[0] != f) std::abort();
  }
  return 0;
}
