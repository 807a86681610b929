#include "ui/common/user_message.h"

#include <sqlite3.h>

#include <QCoreApplication>
#include <QMessageBox>

#include "database/database_error.h"

namespace exo::ui {
namespace {

QString tr(const char* text) { return QCoreApplication::translate("exo::ui::UserMessage", text); }

QString adviceFor(const DatabaseError& e) {
  switch (e.sqlite_code() & 0xff) {
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return tr("Another ExoBalance window or program is writing to the database. Wait a moment "
                "and try again; nothing was changed.");
    case SQLITE_READONLY:
    case SQLITE_PERM:
    case SQLITE_CANTOPEN:
      return tr("The database file cannot be written. Check that the disk is connected and the "
                "file is not read-only (Settings shows its location).");
    case SQLITE_FULL:
      return tr("The disk is full. Free some space and try again; nothing was changed.");
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
      return tr("The database file is damaged. Stop using it and contact technical support "
                "with the message above.");
    default:
      return tr("Nothing was changed. If this happens again, note the message and contact "
                "technical support.");
  }
}

}  // namespace

QString clinicianMessage(const QString& action, const std::exception& error) {
  const QString cause = QString::fromUtf8(error.what());
  if (dynamic_cast<const ValidationError*>(&error)) {
    return tr("%1 was refused: %2. Correct the value and try again.").arg(action, cause);
  }
  if (const auto* db = dynamic_cast<const DatabaseError*>(&error)) {
    return tr("%1 failed: %2.\n\n%3").arg(action, cause, adviceFor(*db));
  }
  return tr("%1 failed: %2.\n\nCheck the values you entered. If this happens again, note the "
            "message and contact technical support.")
      .arg(action, cause);
}

void showError(QWidget* parent, const QString& action, const std::exception& error) {
  QMessageBox::warning(parent, tr("ExoBalance"), clinicianMessage(action, error));
}

}  // namespace exo::ui
