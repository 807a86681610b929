#pragma once
// Internal to drive_config.cpp: reads the fields of one JSON object and throws HwConfigError
// naming the file, the field path, the value and the expectation.

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonValue>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/hw/drive_config.h"

namespace exo::hw::json {

inline std::string Show(const QJsonValue& v) {
  if (v.isUndefined()) {
    return "(missing)";
  }
  if (v.isString()) {
    std::string quoted(1, '"');  // (not "\"" + s: GCC 12 -Wrestrict false positive)
    quoted += v.toString().toStdString();
    quoted += '"';
    return quoted;
  }
  if (v.isDouble()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v.toDouble());
    return buf;
  }
  QJsonDocument d = v.isArray() ? QJsonDocument(v.toArray()) : QJsonDocument(v.toObject());
  if (v.isBool()) {
    return v.toBool() ? "true" : "false";
  }
  if (v.isNull()) {
    return "null";
  }
  return d.toJson(QJsonDocument::Compact).left(60).toStdString();
}

// reads fields of one JSON object; every error names the file and the field path
class Fields {
 public:
  Fields(const QJsonObject& o, std::string path, const std::string& file)
      : o_(o), path_(std::move(path)), file_(file) {}

  [[noreturn]] void Fail(const std::string& key, const QJsonValue& v,
                         const std::string& expected) const {
    throw HwConfigError(file_ + ": " + Name(key) + " = " + Show(v) + ": expected " + expected);
  }
  std::string Name(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  QJsonValue Get(const std::string& key) const { return o_.value(QString::fromStdString(key)); }
  bool Has(const std::string& key) const { return o_.contains(QString::fromStdString(key)); }

  double Number(const std::string& key, double lo, double hi, std::string range = "") const {
    const QJsonValue v = Get(key);
    if (!v.isDouble() || !std::isfinite(v.toDouble()) || v.toDouble() < lo || v.toDouble() > hi) {
      if (range.empty()) {
        range = "a number in [" + Num(lo) + ", " + Num(hi) + "]";
      }
      Fail(key, v, range);
    }
    return v.toDouble();
  }
  double Number(const std::string& key, double lo, double hi, double fallback) const {
    return Has(key) ? Number(key, lo, hi) : fallback;
  }
  int64_t Integer(const std::string& key, int64_t lo, int64_t hi) const {
    const QJsonValue v = Get(key);
    const double d = v.toDouble();
    if (!v.isDouble() || d != std::floor(d) || d < double(lo) || d > double(hi)) {
      Fail(key, v, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return static_cast<int64_t>(d);
  }
  int64_t Integer(const std::string& key, int64_t lo, int64_t hi, int64_t fallback) const {
    return Has(key) ? Integer(key, lo, hi) : fallback;
  }
  std::string String(const std::string& key) const {
    const QJsonValue v = Get(key);
    if (!v.isString() || v.toString().isEmpty()) {
      Fail(key, v, "a non-empty string");
    }
    return v.toString().toStdString();
  }
  std::string String(const std::string& key, const std::string& fallback) const {
    return Has(key) ? String(key) : fallback;
  }
  QJsonArray Array(const std::string& key) const {
    const QJsonValue v = Get(key);
    if (!v.isArray()) {
      Fail(key, v, "an array");
    }
    return v.toArray();
  }
  QJsonObject Object(const std::string& key) const {
    const QJsonValue v = Get(key);
    if (!v.isObject()) {
      Fail(key, v, "an object");
    }
    return v.toObject();
  }
  static std::string Num(double d) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", d);
    return buf;
  }

 private:
  QJsonObject o_;
  std::string path_;
  const std::string& file_;
};

}  // namespace exo::hw::json
