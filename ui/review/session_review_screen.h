#pragma once
// Session review: plots of a stored session, its metrics, its events as a timeline, and notes.

#include <QWidget>
#include <memory>
#include <vector>

#include "core/metrics/sample.h"
#include "core/session/session_event.h"
#include "ui/common/session_summary.h"
#include "ui/ui_context.h"

class QComboBox;
class QGridLayout;
class QLabel;
class QPlainTextEdit;
class QPushButton;
class QTableWidget;
class QTabWidget;

namespace exo::ui {

/// Shows one stored session. The samples are read off the UI thread (a long session has tens of
/// thousands); the screen keeps what it shows until another session is chosen. UI thread.
class SessionReviewScreen : public QWidget {
  Q_OBJECT
 public:
  explicit SessionReviewScreen(UiContext& context, QWidget* parent = nullptr);

  /// Rereads the list of sessions.
  void refresh();
  /// Loads and shows session `id` (in the background).
  void openSession(int64_t id);
  /// Id of the session shown (0: none).
  int64_t sessionId() const { return shown_id_; }
  /// True while a session is being read.
  bool isLoading() const { return loading_; }
  /// Rows of the metrics table (tests).
  int metricRowCount() const;

 signals:
  /// The session `id` is shown.
  void sessionShown(qint64 id);

 private:
  struct Loaded {
    SessionSummary summary;
    std::vector<Sample> samples;
    std::vector<SessionEvent> events;
  };
  void onPicked(int index);
  void onSaveNotes();
  void showLoaded(const Loaded& data);
  void showMetrics();
  void clearPlots();

  UiContext& context_;
  int64_t shown_id_ = 0;
  bool loading_ = false;
  bool filling_ = false;
  std::shared_ptr<Loaded> data_;
  QComboBox* picker_;
  QLabel* header_;
  QTabWidget* tabs_;
  QWidget* plots_;
  QGridLayout* plotGrid_;
  QTableWidget* metrics_;
  QTableWidget* events_;
  QWidget* timeline_;
  QPlainTextEdit* notes_;
  QPushButton* saveNotes_;
  QLabel* notesStatus_;
};

}  // namespace exo::ui
