#include "ui/patients/progress_view.h"

#include <QPaintEvent>
#include <QPainter>

namespace exo::ui {

ProgressView::ProgressView(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("patientProgress"));
  setMinimumHeight(360);
  setAutoFillBackground(true);
  QPalette pal = palette();
  pal.setColor(QPalette::Window, Qt::white);
  setPalette(pal);
}

void ProgressView::setProgress(report::PatientProgress progress) {
  progress_ = std::move(progress);
  update();
}

void ProgressView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  if (progress_.points.empty()) {
    p.drawText(rect(), Qt::AlignCenter | Qt::TextWordWrap,
               tr("No session with stored figures yet: the trends appear after the first one."));
    return;
  }
  const int columns = width() > 1100 ? 4 : width() > 700 ? 3 : 2;
  report::drawProgressPlots(p, QRectF(rect()), progress_, columns);
}

}  // namespace exo::ui
