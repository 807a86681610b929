#pragma once
// Live charts of a running session: the four exo joints' flexion against their reference and
// the interaction force against the safety threshold, over the last seconds.

#include <QWidget>
#include <array>
#include <cstddef>

#include "core/gait/joints.h"
#include "core/metrics/clinical_limits.h"
#include "core/metrics/sample.h"
#include "ui/common/units.h"

class QChart;
class QLineSeries;
class QValueAxis;

namespace exo::ui {

/// Five small charts fed from the snapshot ring (the caller passes the recent samples on its
/// timer); keeps only the chart series. UI thread.
class LiveCharts : public QWidget {
  Q_OBJECT
 public:
  explicit LiveCharts(QWidget* parent = nullptr);

  /// Redraws from `samples` (oldest first); shows the last `window_s` seconds.
  void setSamples(const Sample* samples, std::size_t count, double window_s = 6.0);
  /// Safety threshold drawn on the force chart, N.
  void setForceThreshold(double newtons);
  void setAngleUnit(AngleUnit unit);
  void clear();

 private:
  struct Plot {
    QChart* chart = nullptr;
    QLineSeries* measured = nullptr;
    QLineSeries* reference = nullptr;
    QValueAxis* x = nullptr;
    QValueAxis* y = nullptr;
  };
  Plot makePlot(const QString& title, const QString& measured, const QString& reference);

  std::array<Plot, kExoJointCount> joints_;
  Plot force_;
  double threshold_n_ = kForceSafetyThresholdN;
  AngleUnit unit_ = AngleUnit::kDegrees;
};

}  // namespace exo::ui
