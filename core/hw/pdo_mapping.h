#pragma once
// PDO mapping (CiA 301 §7.4.8.6): which objects a PDO carries, in which order and with how
// many bits; the 32-bit mapping entries of 0x1600.. / 0x1A00..; bit-exact packing of values
// into the (up to 8-byte) PDO payload, little-endian, LSB first. Pure, no allocation.

#include <array>
#include <cstdint>
#include <string>

namespace exo::hw {

/// One mapped object.
struct PdoEntry {
  uint16_t index = 0;
  uint8_t subindex = 0;
  uint8_t bits = 0;  ///< 1..64
  friend bool operator==(const PdoEntry&, const PdoEntry&) = default;
};

/// Mapping entry value of 0x16xx/0x1Axx sub-index 1..: index << 16 | sub << 8 | bits.
constexpr uint32_t EncodeMappingEntry(const PdoEntry& e) {
  return (uint32_t{e.index} << 16) | (uint32_t{e.subindex} << 8) | e.bits;
}
constexpr PdoEntry DecodeMappingEntry(uint32_t v) {
  return PdoEntry{static_cast<uint16_t>(v >> 16), static_cast<uint8_t>(v >> 8),
                  static_cast<uint8_t>(v)};
}

/// Objects of one PDO, in wire order.
struct PdoMap {
  static constexpr int kMaxEntries = 8;
  std::array<PdoEntry, kMaxEntries> entries{};
  uint8_t count = 0;

  /// Appends `e`; false if the map is full or would exceed 64 bits.
  bool Add(const PdoEntry& e);
  int TotalBits() const;
  /// Payload length in bytes (bits rounded up).
  uint8_t Bytes() const { return static_cast<uint8_t>((TotalBits() + 7) / 8); }
  /// Position of index:sub in the map, or -1.
  int Find(uint16_t index, uint8_t sub = 0) const;
  /// "0x6041:00/16 0x6064:00/32".
  std::string Describe() const;
  friend bool operator==(const PdoMap&, const PdoMap&) = default;
};

/// Packs values[i] (two's complement, truncated to entries[i].bits) into `out`. Returns the
/// payload length.
uint8_t PackPdo(const PdoMap& map, const int64_t* values, uint8_t* out);
/// Unpacks the raw (unsigned) field values of `data`; false if `len` is shorter than the map.
bool UnpackPdo(const PdoMap& map, const uint8_t* data, uint8_t len, uint64_t* raw);
/// Sign-extends a `bits`-wide raw field.
constexpr int64_t SignExtend(uint64_t raw, int bits) {
  if (bits >= 64) {
    return static_cast<int64_t>(raw);
  }
  const int shift = 64 - bits;
  return static_cast<int64_t>(raw << shift) >> shift;
}

}  // namespace exo::hw
