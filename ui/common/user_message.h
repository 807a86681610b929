#pragma once
// Errors as a clinician reads them (DESIGN.md "Errors": the UI catches at its boundary and shows
// the message; nothing is swallowed): what happened, then what to do.

#include <QString>
#include <exception>

class QWidget;

namespace exo::ui {

/// "<action> failed: <cause>. <what to do>" for `error` thrown while doing `action` (a
/// translated phrase such as tr("Saving the patient")). Validation errors keep their own text
/// (they name the field, the value and the range); database errors get advice by cause (busy,
/// read-only, disk full, damaged file). UI thread or any thread.
QString clinicianMessage(const QString& action, const std::exception& error);

/// Shows clinicianMessage() in a modal message box with a warning icon. UI thread.
void showError(QWidget* parent, const QString& action, const std::exception& error);

}  // namespace exo::ui
