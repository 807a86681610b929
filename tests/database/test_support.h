#pragma once
// Shared fixtures of the database tests: valid records and samples with distinct values.

#include <QString>
#include <QTemporaryDir>
#include <cmath>
#include <cstdint>
#include <string>

#include "core/metrics/sample.h"
#include "database/database.h"
#include "database/records.h"

namespace exo::test {

/// A path for a database file inside `dir`.
inline std::string DbPath(const QTemporaryDir& dir, const char* name = "exo.db") {
  return dir.filePath(QString::fromUtf8(name)).toStdString();
}

/// A valid patient with every field set.
inline Patient MakePatient(const std::string& code = "P001") {
  Patient p;
  p.code = code;
  p.name = "Jane Roe";
  p.birth_year = 1961;
  p.sex = Sex::kFemale;
  p.height_m = 1.68;
  p.weight_kg = 64.5;
  p.thigh_length_m = 0.43;
  p.shank_length_m = 0.41;
  p.diagnosis = "incomplete SCI, AIS D";
  p.affected_side = AffectedSide::kLeft;
  p.notes = "first visit";
  return p;
}

/// Valid session parameters (ten gait cycles, position control, simulation).
inline SessionParams MakeParams() {
  SessionParams p;
  p.controller = "position";
  p.mode = SessionMode::kSimulation;
  p.gait_cycles = 10;
  p.walking_speed_mps = 0.6;
  p.body_weight_support_pct = 20;
  p.friction = 0.9;
  p.seed = 0xFEEDFACECAFEBEEFull;  // above 2^63: checks the unsigned round trip
  return p;
}

/// Sample number i with every field distinct and exactly representable.
inline Sample MakeSample(int i) {
  Sample s;
  const double x = i;
  s.time_s = x * 0.01;
  s.phase = std::fmod(x * 0.003, 1.0);
  for (std::size_t j = 0; j < s.q.size(); ++j) {
    s.q[j] = 0.001 * x + 0.1 * static_cast<double>(j);
    s.q_ref[j] = -0.002 * x + 0.2 * static_cast<double>(j);
    s.command[j] = 0.003 * x - 0.3 * static_cast<double>(j);
  }
  s.zmp = {0.01 * x, -0.02 * x};
  s.cop = {0.03 * x, -0.04 * x};
  s.support_centre = {0.05 * x, 0.06};
  s.zmp_support_scale = 0.25 + 0.0001 * x;
  s.cop_support_scale = 0.5 + 0.0002 * x;
  s.zmp_margin_m = 0.02 - 0.00001 * x;
  s.xcom_margin_m = -0.01 + 0.00002 * x;
  s.support_points = i % 9;
  s.pelvis_x_m = 0.005 * x;
  s.pelvis_z_m = 0.9 + 0.000001 * x;
  s.force = {1.5 * x, -0.5 * x, 0.25};
  s.force_n = 2 * x;
  s.force_leg = static_cast<ForceLeg>(i % 5 - 1);
  s.flags = static_cast<uint32_t>(i % 64);
  return s;
}

/// Field-by-field equality (NaN equals NaN); empty string when equal, else the first mismatch.
inline std::string SampleDifference(const Sample& a, const Sample& b) {
  auto same = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  auto check = [&same](const char* name, double x, double y) -> std::string {
    return same(x, y) ? std::string()
                      : std::string(name) + ": " + std::to_string(x) + " != " + std::to_string(y);
  };
  std::string d;
  auto add = [&d](const std::string& m) {
    if (d.empty()) {
      d = m;
    }
  };
  add(check("time_s", a.time_s, b.time_s));
  add(check("phase", a.phase, b.phase));
  for (std::size_t j = 0; j < a.q.size(); ++j) {
    add(check("q", a.q[j], b.q[j]));
    add(check("q_ref", a.q_ref[j], b.q_ref[j]));
    add(check("command", a.command[j], b.command[j]));
  }
  for (std::size_t j = 0; j < 2; ++j) {
    add(check("zmp", a.zmp[j], b.zmp[j]));
    add(check("cop", a.cop[j], b.cop[j]));
    add(check("support_centre", a.support_centre[j], b.support_centre[j]));
  }
  add(check("zmp_support_scale", a.zmp_support_scale, b.zmp_support_scale));
  add(check("cop_support_scale", a.cop_support_scale, b.cop_support_scale));
  add(check("zmp_margin_m", a.zmp_margin_m, b.zmp_margin_m));
  add(check("xcom_margin_m", a.xcom_margin_m, b.xcom_margin_m));
  add(check("support_points", a.support_points, b.support_points));
  add(check("pelvis_x_m", a.pelvis_x_m, b.pelvis_x_m));
  add(check("pelvis_z_m", a.pelvis_z_m, b.pelvis_z_m));
  for (std::size_t j = 0; j < 3; ++j) {
    add(check("force", a.force[j], b.force[j]));
  }
  add(check("force_n", a.force_n, b.force_n));
  add(check("force_leg", static_cast<int>(a.force_leg), static_cast<int>(b.force_leg)));
  add(check("flags", a.flags, b.flags));
  return d;
}

/// First column of the first row of `sql` as an integer.
inline int64_t QueryInt(const Database& db, const char* sql) {
  Statement q = db.Prepare(sql);
  return q.Step() ? q.Int64(0) : -1;
}

/// First column of the first row of `sql` as text.
inline std::string QueryText(const Database& db, const char* sql) {
  Statement q = db.Prepare(sql);
  return q.Step() ? q.Text(0) : std::string();
}

}  // namespace exo::test
