#include "ui/session/frame_view.h"

#include <QPainter>

namespace exo::ui {

FrameView::FrameView(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("frameView"));
  setMinimumSize(320, 240);
  setAttribute(Qt::WA_OpaquePaintEvent);
}

void FrameView::setFrame(QImage frame) {
  frame_ = std::move(frame);
  update();
}

void FrameView::setCaption(const QString& caption) {
  caption_ = caption;
  update();
}

void FrameView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(0x20, 0x24, 0x2a));
  if (!frame_.isNull()) {
    QSize s = frame_.size().scaled(size(), Qt::KeepAspectRatio);
    QRect target(QPoint((width() - s.width()) / 2, (height() - s.height()) / 2), s);
    p.setRenderHint(QPainter::SmoothPixmapTransform, false);
    p.drawImage(target, frame_);
  }
  if (!caption_.isEmpty()) {
    p.setPen(Qt::white);
    p.drawText(rect().adjusted(8, 8, -8, -8), Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap, caption_);
  }
}

}  // namespace exo::ui
