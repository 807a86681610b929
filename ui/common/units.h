#pragma once
// How angles are shown (DESIGN.md "Units": SI inside, degrees only at the UI when asked for).

#include <QString>
#include <QtMath>

namespace exo::ui {

/// The unit the clinician chose for displayed angles (Settings screen).
enum class AngleUnit { kDegrees, kRadians };

/// `rad` converted for display in `unit`.
inline double displayAngle(double rad, AngleUnit unit) {
  return unit == AngleUnit::kDegrees ? qRadiansToDegrees(rad) : rad;
}
/// A displayed angle in `unit` back to rad.
inline double angleFromDisplay(double value, AngleUnit unit) {
  return unit == AngleUnit::kDegrees ? qDegreesToRadians(value) : value;
}
/// Unit suffix of a displayed angle ("°" or "rad").
inline QString angleSuffix(AngleUnit unit) {
  return unit == AngleUnit::kDegrees ? QStringLiteral("°") : QStringLiteral("rad");
}

}  // namespace exo::ui
