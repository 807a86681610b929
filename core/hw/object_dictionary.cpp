#include "core/hw/object_dictionary.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>

#include "core/hw/sdo_abort.h"

namespace exo::hw {
namespace {

std::string Where(uint16_t index, uint8_t sub) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%04X:%02X", unsigned{index}, unsigned{sub});
  return buf;
}

void TypeRange(OdType t, int64_t& lo, int64_t& hi) {
  switch (t) {
    case OdType::kBoolean:
      lo = 0;
      hi = 1;
      return;
    case OdType::kI8:
      lo = -128;
      hi = 127;
      return;
    case OdType::kU8:
      lo = 0;
      hi = 255;
      return;
    case OdType::kI16:
      lo = -32768;
      hi = 32767;
      return;
    case OdType::kU16:
      lo = 0;
      hi = 65535;
      return;
    case OdType::kI32:
      lo = std::numeric_limits<int32_t>::min();
      hi = std::numeric_limits<int32_t>::max();
      return;
    case OdType::kU32:
      lo = 0;
      hi = std::numeric_limits<uint32_t>::max();
      return;
    case OdType::kVisibleString:
      lo = hi = 0;
      return;
  }
}

}  // namespace

int64_t WrapToType(OdType t, int64_t v) {
  const std::size_t n = OdTypeSize(t);
  if (n == 0 || n >= 8) {
    return v;
  }
  const unsigned bits = static_cast<unsigned>(8 * n);
  const uint64_t u = static_cast<uint64_t>(v) & ((uint64_t{1} << bits) - 1);
  if (OdTypeSigned(t)) {
    const unsigned shift = 64 - bits;
    return static_cast<int64_t>(u << shift) >> shift;
  }
  if (t == OdType::kBoolean) {
    return u != 0 ? 1 : 0;
  }
  return static_cast<int64_t>(u);
}

void ObjectDictionary::Insert(OdEntry e) {
  auto it = std::lower_bound(entries_.begin(), entries_.end(), e.Key(),
                             [](const OdEntry& a, uint32_t k) { return a.Key() < k; });
  if (it != entries_.end() && it->Key() == e.Key()) {
    throw std::logic_error("object dictionary: duplicate entry " + Where(e.index, e.subindex));
  }
  entries_.insert(it, std::move(e));
}

void ObjectDictionary::AddNumber(uint16_t index, uint8_t sub, OdType type, OdAccess access,
                                 int64_t value, bool pdo_mappable) {
  int64_t lo = 0, hi = 0;
  TypeRange(type, lo, hi);
  AddNumber(index, sub, type, access, value, pdo_mappable, lo, hi);
}

void ObjectDictionary::AddNumber(uint16_t index, uint8_t sub, OdType type, OdAccess access,
                                 int64_t value, bool pdo_mappable, int64_t min, int64_t max) {
  OdEntry e;
  e.index = index;
  e.subindex = sub;
  e.type = type;
  e.access = access;
  e.pdo_mappable = pdo_mappable;
  e.value = WrapToType(type, value);
  e.min = min;
  e.max = max;
  Insert(std::move(e));
}

void ObjectDictionary::AddString(uint16_t index, uint8_t sub, OdAccess access, std::string text) {
  OdEntry e;
  e.index = index;
  e.subindex = sub;
  e.type = OdType::kVisibleString;
  e.access = access;
  e.text = std::move(text);
  Insert(std::move(e));
}

const OdEntry* ObjectDictionary::Find(uint16_t index, uint8_t sub) const {
  const uint32_t key = (uint32_t{index} << 8) | sub;
  auto it = std::lower_bound(entries_.begin(), entries_.end(), key,
                             [](const OdEntry& a, uint32_t k) { return a.Key() < k; });
  return it != entries_.end() && it->Key() == key ? &*it : nullptr;
}

OdEntry* ObjectDictionary::FindMutable(uint16_t index, uint8_t sub) {
  return const_cast<OdEntry*>(std::as_const(*this).Find(index, sub));
}

bool ObjectDictionary::HasIndex(uint16_t index) const {
  auto it = std::lower_bound(entries_.begin(), entries_.end(), uint32_t{index} << 8,
                             [](const OdEntry& a, uint32_t k) { return a.Key() < k; });
  return it != entries_.end() && it->index == index;
}

const OdEntry& ObjectDictionary::Require(uint16_t index, uint8_t sub) const {
  const OdEntry* e = Find(index, sub);
  if (e == nullptr) {
    throw std::out_of_range("object dictionary: no entry " + Where(index, sub));
  }
  return *e;
}
OdEntry& ObjectDictionary::Require(uint16_t index, uint8_t sub) {
  return const_cast<OdEntry&>(std::as_const(*this).Require(index, sub));
}

uint32_t ObjectDictionary::ReadBytes(uint16_t index, uint8_t sub, std::vector<uint8_t>& out) const {
  const OdEntry* e = Find(index, sub);
  if (e == nullptr) {
    return HasIndex(index) ? sdo::kAbortNoSubindex : sdo::kAbortNoObject;
  }
  if (e->access == OdAccess::kWriteOnly) {
    return sdo::kAbortWriteOnly;
  }
  out.clear();
  if (e->type == OdType::kVisibleString) {
    out.assign(e->text.begin(), e->text.end());
    return 0;
  }
  const std::size_t n = OdTypeSize(e->type);
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back(static_cast<uint8_t>(static_cast<uint64_t>(e->value) >> (8 * i)));
  }
  return 0;
}

uint32_t ObjectDictionary::WriteBytes(uint16_t index, uint8_t sub, const uint8_t* data,
                                      std::size_t n) {
  OdEntry* e = FindMutable(index, sub);
  if (e == nullptr) {
    return HasIndex(index) ? sdo::kAbortNoSubindex : sdo::kAbortNoObject;
  }
  if (e->access == OdAccess::kReadOnly || e->access == OdAccess::kConst) {
    return sdo::kAbortReadOnly;
  }
  if (e->type == OdType::kVisibleString) {
    if (n > 255) {
      return sdo::kAbortLengthTooHigh;
    }
    e->text.assign(reinterpret_cast<const char*>(data), n);
    ++write_count_;
    return 0;
  }
  const std::size_t size = OdTypeSize(e->type);
  if (n > size) {
    return sdo::kAbortLengthTooHigh;
  }
  if (n < size) {
    return sdo::kAbortLengthTooLow;
  }
  uint64_t raw = 0;
  for (std::size_t i = 0; i < n; ++i) {
    raw |= static_cast<uint64_t>(data[i]) << (8 * i);
  }
  int64_t v = static_cast<int64_t>(raw);
  if (OdTypeSigned(e->type)) {
    v = WrapToType(e->type, v);
  }
  if (e->type == OdType::kBoolean && raw > 1) {
    return sdo::kAbortValueRange;
  }
  if (v > e->max) {
    return sdo::kAbortValueTooHigh;
  }
  if (v < e->min) {
    return sdo::kAbortValueTooLow;
  }
  if (write_check_) {
    if (const uint32_t abort = write_check_(*e, v); abort != 0) {
      return abort;
    }
  }
  e->value = v;
  ++write_count_;
  return 0;
}

int64_t ObjectDictionary::Get(uint16_t index, uint8_t sub) const {
  return Require(index, sub).value;
}

void ObjectDictionary::Set(uint16_t index, uint8_t sub, int64_t value) {
  OdEntry& e = Require(index, sub);
  e.value = WrapToType(e.type, value);
}

const std::string& ObjectDictionary::GetString(uint16_t index, uint8_t sub) const {
  return Require(index, sub).text;
}

void ObjectDictionary::RestoreDefaults(uint16_t first, uint16_t last) {
  for (const OdEntry& d : defaults_) {
    if (d.index < first || d.index > last) {
      continue;
    }
    if (OdEntry* e = FindMutable(d.index, d.subindex)) {
      *e = d;
    }
  }
}

}  // namespace exo::hw
