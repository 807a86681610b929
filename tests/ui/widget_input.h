#pragma once
// Driving widgets as a clinician does in the GUI tests: find them by object name, type into
// them, click radio buttons on their label.

#include <QRadioButton>
#include <QString>
#include <QWidget>
#include <QtTest>

namespace exo::test {

/// The child of `parent` named `name`; aborts the test binary when there is none (a renamed
/// widget must fail loudly, not as a null dereference).
template <typename T>
T* child(QWidget& parent, const char* name) {
  T* w = parent.findChild<T*>(QString::fromLatin1(name));
  if (!w) qFatal("no widget %s", name);
  return w;
}

/// Replaces the text of a line edit or spin box as a user would: select all, delete, type.
inline void retype(QWidget* w, const QString& text) {
  w->setFocus();
  QTest::keyClick(w, Qt::Key_A, Qt::ControlModifier);
  QTest::keyClick(w, Qt::Key_Delete);
  QTest::keyClicks(w, text);
}

/// Clicks a radio button on its indicator and text (it ignores clicks on the empty rest of its
/// row).
inline void clickLabel(QRadioButton* button) {
  QTest::mouseClick(button, Qt::LeftButton, {}, QPoint(8, button->height() / 2));
}

}  // namespace exo::test
