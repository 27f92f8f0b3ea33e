#pragma once
// Little-endian fields in byte buffers, for the codecs of the protocol.
#include <bit>
#include <cstdint>
#include <cstring>

namespace ldvrig::firmware_iface {

template <class T>
void put_le(std::uint8_t* at, T value) {
  using U = std::conditional_t<sizeof(T) == 1, std::uint8_t,
                               std::conditional_t<sizeof(T) == 2, std::uint16_t, std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
  U u = std::bit_cast<U>(value);
  for (std::size_t i = 0; i < sizeof(T); ++i) at[i] = static_cast<std::uint8_t>(u >> (8 * i));
}

template <class T>
T get_le(const std::uint8_t* at) {
  using U = std::conditional_t<sizeof(T) == 1, std::uint8_t,
                               std::conditional_t<sizeof(T) == 2, std::uint16_t, std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
  U u = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) u = static_cast<U>(u | static_cast<U>(static_cast<U>(at[i]) << (8 * i)));
  return std::bit_cast<T>(u);
}

}  // namespace ldvrig::firmware_iface
