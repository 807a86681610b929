#pragma once
// Object dictionary of a simulated CANopen slave (CiA 301 §7.4): typed entries addressed by
// index:sub-index, with access rights, PDO mappability and value ranges. The SDO server reads
// and writes it with CiA 301 abort codes; the application reads and writes it directly.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace exo::hw {

/// CANopen basic data types used here.
enum class OdType : uint8_t { kBoolean, kI8, kU8, kI16, kU16, kI32, kU32, kVisibleString };
/// Access of an entry over SDO (the application may always write).
enum class OdAccess : uint8_t { kReadOnly, kWriteOnly, kReadWrite, kConst };

/// Size in bytes of a numeric type; 0 for strings.
constexpr std::size_t OdTypeSize(OdType t) {
  switch (t) {
    case OdType::kBoolean:
    case OdType::kI8:
    case OdType::kU8:
      return 1;
    case OdType::kI16:
    case OdType::kU16:
      return 2;
    case OdType::kI32:
    case OdType::kU32:
      return 4;
    case OdType::kVisibleString:
      return 0;
  }
  return 0;
}
constexpr bool OdTypeSigned(OdType t) {
  return t == OdType::kI8 || t == OdType::kI16 || t == OdType::kI32;
}
/// `v` wrapped to the range of `t` (two's complement truncation).
int64_t WrapToType(OdType t, int64_t v);

/// One entry.
struct OdEntry {
  uint16_t index = 0;
  uint8_t subindex = 0;
  OdType type = OdType::kU8;
  OdAccess access = OdAccess::kReadWrite;
  bool pdo_mappable = false;
  int64_t value = 0;  ///< numeric value (sign-extended for signed types)
  int64_t min = 0;    ///< allowed range of SDO writes
  int64_t max = 0;
  std::string text;  ///< value of a VISIBLE_STRING

  uint32_t Key() const { return (uint32_t{index} << 8) | subindex; }
};

/// The dictionary. Built once (Add*), then used from the bus I/O thread only.
class ObjectDictionary {
 public:
  /// Adds a numeric entry with the full range of its type (or [min, max]). Throws
  /// std::logic_error on a duplicate index:sub.
  void AddNumber(uint16_t index, uint8_t sub, OdType type, OdAccess access, int64_t value,
                 bool pdo_mappable = false);
  void AddNumber(uint16_t index, uint8_t sub, OdType type, OdAccess access, int64_t value,
                 bool pdo_mappable, int64_t min, int64_t max);
  /// Adds a VISIBLE_STRING entry.
  void AddString(uint16_t index, uint8_t sub, OdAccess access, std::string text);

  /// The entry, or nullptr.
  const OdEntry* Find(uint16_t index, uint8_t sub) const;
  /// True if any sub-index of `index` exists.
  bool HasIndex(uint16_t index) const;

  /// SDO upload: the entry's bytes (little-endian). Returns 0 or an SDO abort code.
  uint32_t ReadBytes(uint16_t index, uint8_t sub, std::vector<uint8_t>& out) const;
  /// SDO download: checks existence, access, length, range and the write check, then
  /// stores. Returns 0 or an SDO abort code; on an abort nothing changes.
  uint32_t WriteBytes(uint16_t index, uint8_t sub, const uint8_t* data, std::size_t n);

  /// Application read. Throws std::out_of_range naming index:sub if the entry is missing.
  int64_t Get(uint16_t index, uint8_t sub) const;
  /// Application write, wrapped to the type; no access or range check. Throws like Get.
  void Set(uint16_t index, uint8_t sub, int64_t value);
  const std::string& GetString(uint16_t index, uint8_t sub) const;

  /// Extra validation of SDO writes of numeric entries (e.g. PDO parameters). Returns 0 to
  /// accept or an SDO abort code.
  using WriteCheck = std::function<uint32_t(const OdEntry& entry, int64_t new_value)>;
  void SetWriteCheck(WriteCheck check) { write_check_ = std::move(check); }

  /// Remembers the current values as the defaults restored by RestoreDefaults.
  void SaveDefaults() { defaults_ = entries_; }
  /// Restores the defaults of indices first..last (NMT reset communication: 0x1000..0x1FFF).
  void RestoreDefaults(uint16_t first, uint16_t last);

  /// Monotonic count of successful SDO writes (lets the application notice changes).
  uint64_t write_count() const { return write_count_; }

 private:
  OdEntry* FindMutable(uint16_t index, uint8_t sub);
  OdEntry& Require(uint16_t index, uint8_t sub);
  const OdEntry& Require(uint16_t index, uint8_t sub) const;
  void Insert(OdEntry e);

  std::vector<OdEntry> entries_;  // sorted by Key()
  std::vector<OdEntry> defaults_;
  WriteCheck write_check_;
  uint64_t write_count_ = 0;
};

}  // namespace exo::hw
