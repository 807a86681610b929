#pragma once
// Shows the live view's latest rendered frame, scaled to fit.

#include <QImage>
#include <QWidget>

namespace exo::ui {

/// Paints the image it was given last (keeping the aspect ratio) and a caption when there is
/// none. Holds only the image. UI thread.
class FrameView : public QWidget {
  Q_OBJECT
 public:
  explicit FrameView(QWidget* parent = nullptr);
  void setFrame(QImage frame);
  void setCaption(const QString& caption);
  const QImage& frame() const { return frame_; }
  QSize sizeHint() const override { return {640, 480}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QImage frame_;
  QString caption_;
};

}  // namespace exo::ui
