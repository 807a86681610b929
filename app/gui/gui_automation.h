#pragma once
// Scripted runs of the real window: the screenshot tour (--screenshot-dir) and the live-view
// measurement (--measure-live). Both drive the screens as a clinician would and quit when done.

#include <QElapsedTimer>
#include <QString>

namespace exo::ui {
class MainWindow;
struct UiContext;
}

namespace exo::gui {

/// Visits each main screen, runs a short demo session for the live and review screens, and
/// writes <dir>/<screen>.png grabbed from the window (QWidget::grab). Quits the application
/// with 0 when every file was written, 1 otherwise.
void startScreenshotTour(ui::MainWindow& window, ui::UiContext& context, const QString& dir);

/// Runs a `seconds`-long realtime demo session (position control, 30 % body-weight support,
/// control period `control_dt_s`) with the live view, then prints one JSON line with the live
/// view's frames/s, the control loop's ticks and overruns, and `startup` (process start to a
/// usable window), and quits.
/// With a non-empty `can_interface` the session runs on the exoskeleton (or
/// exobalance-drive-sim) over `can_plugin`.
void startLiveMeasurement(ui::MainWindow& window, ui::UiContext& context, double seconds,
                          double control_dt_s, qint64 startup_ms, const QString& can_plugin = {},
                          const QString& can_interface = {});

}  // namespace exo::gui
