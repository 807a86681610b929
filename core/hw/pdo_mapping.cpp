#include "core/hw/pdo_mapping.h"

#include <cstdio>

namespace exo::hw {

bool PdoMap::Add(const PdoEntry& e) {
  if (count >= kMaxEntries || e.bits == 0 || e.bits > 64 || TotalBits() + e.bits > 64) {
    return false;
  }
  entries[count++] = e;
  return true;
}

int PdoMap::TotalBits() const {
  int bits = 0;
  for (int i = 0; i < count; ++i) {
    bits += entries[i].bits;
  }
  return bits;
}

int PdoMap::Find(uint16_t index, uint8_t sub) const {
  for (int i = 0; i < count; ++i) {
    if (entries[i].index == index && entries[i].subindex == sub) {
      return i;
    }
  }
  return -1;
}

std::string PdoMap::Describe() const {
  std::string out;
  for (int i = 0; i < count; ++i) {
    char buf[24];
    std::snprintf(buf, sizeof buf, "%s0x%04X:%02X/%u", i ? " " : "", unsigned{entries[i].index},
                  unsigned{entries[i].subindex}, unsigned{entries[i].bits});
    out += buf;
  }
  return out;
}

uint8_t PackPdo(const PdoMap& map, const int64_t* values, uint8_t* out) {
  // total <= 64 bits: assemble one little-endian 64-bit word
  uint64_t word = 0;
  int offset = 0;
  for (int i = 0; i < map.count; ++i) {
    const int bits = map.entries[i].bits;
    const uint64_t mask = bits >= 64 ? ~uint64_t{0} : (uint64_t{1} << bits) - 1;
    word |= (static_cast<uint64_t>(values[i]) & mask) << offset;
    offset += bits;
  }
  const uint8_t n = map.Bytes();
  for (int b = 0; b < n; ++b) {
    out[b] = static_cast<uint8_t>(word >> (8 * b));
  }
  return n;
}

bool UnpackPdo(const PdoMap& map, const uint8_t* data, uint8_t len, uint64_t* raw) {
  if (len < map.Bytes()) {
    return false;
  }
  uint64_t word = 0;
  for (int b = 0; b < len && b < 8; ++b) {
    word |= static_cast<uint64_t>(data[b]) << (8 * b);
  }
  int offset = 0;
  for (int i = 0; i < map.count; ++i) {
    const int bits = map.entries[i].bits;
    const uint64_t mask = bits >= 64 ? ~uint64_t{0} : (uint64_t{1} << bits) - 1;
    raw[i] = (word >> offset) & mask;
    offset += bits;
  }
  return true;
}

}  // namespace exo::hw
