#include "ui/review/session_review_screen.h"

#include <QComboBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPainter>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>
#include <map>
#include <algorithm>

#include "core/gait/joints.h"
#include "database/sample_repository.h"
#include "database/session_repository.h"
#include "ui/common/background_task.h"
#include "ui/common/user_message.h"
#include "ui/patients/session_history_model.h"
#include "ui/review/series_chart.h"
#include "ui/settings/ui_settings.h"

namespace exo::ui {
namespace {

QColor eventColour(EventType t) {
  switch (t) {
    case EventType::kPerturbationStart:
    case EventType::kPerturbationEnd: return QColor(0x6a, 0x1b, 0x9a);
    case EventType::kAbnormalCommand: return QColor(0xe6, 0x51, 0x00);
    case EventType::kCorrection: return QColor(0x15, 0x65, 0xc0);
    case EventType::kFault:
    case EventType::kEmergencyStop:
    case EventType::kFall:
    case EventType::kSafetyReaction: return QColor(0xb0, 0x00, 0x20);
    default: return QColor(0x45, 0x5a, 0x64);
  }
}

QString eventText(EventType t) {
  switch (t) {
    case EventType::kPerturbationStart: return SessionReviewScreen::tr("perturbation");
    case EventType::kPerturbationEnd: return SessionReviewScreen::tr("perturbation end");
    case EventType::kAbnormalCommand: return SessionReviewScreen::tr("abnormal command");
    case EventType::kCorrection: return SessionReviewScreen::tr("correction");
    case EventType::kFault: return SessionReviewScreen::tr("fault");
    case EventType::kEmergencyStop: return SessionReviewScreen::tr("EMERGENCY STOP");
    case EventType::kFall: return SessionReviewScreen::tr("FALL");
    case EventType::kPause: return SessionReviewScreen::tr("pause");
    case EventType::kResume: return SessionReviewScreen::tr("resume");
    case EventType::kStop: return SessionReviewScreen::tr("stop");
    case EventType::kSafetyReaction: return SessionReviewScreen::tr("safety reaction");
    case EventType::kInfo: return SessionReviewScreen::tr("note");
  }
  return {};
}

// events as ticks on a time axis, one lane per kind
class EventTimeline : public QWidget {
 public:
  EventTimeline() { setMinimumHeight(70); }
  void setEvents(std::vector<SessionEvent> events, double duration_s) {
    events_ = std::move(events);
    duration_ = duration_s;
    update();
  }

 protected:
  void paintEvent(QPaintEvent*) override {
    QPainter p(this);
    p.fillRect(rect(), Qt::white);
    const QRectF area = QRectF(rect()).adjusted(110, 6, -12, -18);
    p.setPen(Qt::gray);
    p.drawLine(area.bottomLeft(), area.bottomRight());
    const double span = duration_ > 0 ? duration_ : 1;
    for (int i = 0; i <= 10; ++i) {
      const double x = area.left() + area.width() * i / 10.0;
      p.drawLine(QPointF(x, area.bottom()), QPointF(x, area.bottom() + 3));
      p.drawText(QRectF(x - 25, area.bottom() + 3, 50, 14), Qt::AlignHCenter,
                 QString::number(span * i / 10.0, 'f', 1));
    }
    std::map<int, int> lanes;
    for (const SessionEvent& e : events_) lanes.emplace(static_cast<int>(e.type), 0);
    int lane = 0;
    for (auto& [type, index] : lanes) index = lane++;
    const double laneHeight = lanes.empty() ? area.height() : area.height() / lanes.size();
    for (auto& [type, index] : lanes) {
      p.setPen(eventColour(static_cast<EventType>(type)));
      p.drawText(QRectF(4, area.top() + index * laneHeight, 104, laneHeight), Qt::AlignVCenter,
                 eventText(static_cast<EventType>(type)));
    }
    for (const SessionEvent& e : events_) {
      const double x = area.left() + area.width() * std::clamp(e.time_s / span, 0.0, 1.0);
      const double top = area.top() + lanes[static_cast<int>(e.type)] * laneHeight;
      p.setPen(QPen(eventColour(e.type), 2));
      p.drawLine(QPointF(x, top + 2), QPointF(x, top + laneHeight - 2));
    }
    if (events_.empty()) {
      p.setPen(Qt::gray);
      p.drawText(area, Qt::AlignCenter, SessionReviewScreen::tr("no events recorded"));
    }
  }

 private:
  std::vector<SessionEvent> events_;
  double duration_ = 1;
};

}  // namespace

SessionReviewScreen::SessionReviewScreen(UiContext& context, QWidget* parent)
    : QWidget(parent),
      context_(context),
      picker_(new QComboBox),
      header_(new QLabel),
      tabs_(new QTabWidget),
      plots_(new QWidget),
      plotGrid_(new QGridLayout(plots_)),
      metrics_(new QTableWidget),
      events_(new QTableWidget),
      timeline_(new EventTimeline),
      notes_(new QPlainTextEdit),
      saveNotes_(new QPushButton(tr("Save notes"))),
      notesStatus_(new QLabel) {
  setObjectName(QStringLiteral("sessionReviewScreen"));
  picker_->setObjectName(QStringLiteral("reviewPicker"));
  header_->setObjectName(QStringLiteral("reviewHeader"));
  header_->setWordWrap(true);
  metrics_->setObjectName(QStringLiteral("reviewMetrics"));
  metrics_->setColumnCount(3);
  metrics_->setHorizontalHeaderLabels({tr("Metric"), tr("Value"), tr("Unit")});
  metrics_->horizontalHeader()->setStretchLastSection(true);
  metrics_->verticalHeader()->hide();
  metrics_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  events_->setObjectName(QStringLiteral("reviewEvents"));
  events_->setColumnCount(4);
  events_->setHorizontalHeaderLabels({tr("Time (s)"), tr("Event"), tr("Value"), tr("Message")});
  events_->horizontalHeader()->setStretchLastSection(true);
  events_->verticalHeader()->hide();
  events_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  notes_->setObjectName(QStringLiteral("reviewNotes"));
  saveNotes_->setObjectName(QStringLiteral("saveNotes"));

  plotGrid_->setColumnStretch(0, 1);
  plotGrid_->setColumnStretch(1, 1);
  auto* plotScroll = new QScrollArea;
  plotScroll->setWidget(plots_);
  plotScroll->setWidgetResizable(true);
  tabs_->addTab(plotScroll, tr("Plots"));
  tabs_->addTab(metrics_, tr("Metrics"));
  auto* eventsPage = new QWidget;
  auto* eventsLayout = new QVBoxLayout(eventsPage);
  eventsLayout->addWidget(timeline_);
  eventsLayout->addWidget(events_, 1);
  tabs_->addTab(eventsPage, tr("Events"));
  auto* notesPage = new QWidget;
  auto* notesLayout = new QVBoxLayout(notesPage);
  notesLayout->addWidget(notes_, 1);
  auto* notesRow = new QHBoxLayout;
  notesRow->addWidget(notesStatus_, 1);
  notesRow->addWidget(saveNotes_);
  notesLayout->addLayout(notesRow);
  tabs_->addTab(notesPage, tr("Notes"));

  auto* top = new QHBoxLayout;
  top->addWidget(new QLabel(tr("Session")));
  top->addWidget(picker_, 1);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(top);
  layout->addWidget(header_);
  layout->addWidget(tabs_, 1);

  connect(picker_, &QComboBox::currentIndexChanged, this, &SessionReviewScreen::onPicked);
  connect(saveNotes_, &QPushButton::clicked, this, &SessionReviewScreen::onSaveNotes);
  connect(&context_.settings, &UiSettings::angleUnitChanged, this, [this] {
    if (data_) showLoaded(*data_);
  });
  refresh();
}

int SessionReviewScreen::metricRowCount() const { return metrics_->rowCount(); }

void SessionReviewScreen::refresh() {
  filling_ = true;
  const qint64 current = picker_->currentData().toLongLong();
  picker_->clear();
  picker_->addItem(tr("choose a session…"), QVariant::fromValue<qint64>(0));
  try {
    auto sessions = SessionRepository(context_.db).ListAll();
    for (auto it = sessions.rbegin(); it != sessions.rend(); ++it) {  // newest first
      picker_->addItem(tr("#%1  %2  %3  %4  (%5)")
                           .arg(it->id)
                           .arg(displayTime(it->started_at.empty() ? it->planned_at : it->started_at),
                                QString::fromStdString(it->params.controller),
                                it->params.mode == SessionMode::kHardware ? tr("exoskeleton") : tr("simulation"),
                                QString::fromStdString(std::string(SessionStatusName(it->status)))),
                       QVariant::fromValue<qint64>(it->id));
    }
  } catch (const std::exception& e) {
    showError(this, tr("Reading the sessions"), e);
  }
  const int i = picker_->findData(QVariant::fromValue<qint64>(current));
  picker_->setCurrentIndex(i >= 0 ? i : 0);
  filling_ = false;
}

void SessionReviewScreen::onPicked(int index) {
  if (filling_ || index < 0) return;
  const qint64 id = picker_->itemData(index).toLongLong();
  if (id > 0 && id != shown_id_) openSession(id);
}

void SessionReviewScreen::openSession(int64_t id) {
  filling_ = true;
  int i = picker_->findData(QVariant::fromValue<qint64>(id));
  filling_ = false;
  if (i < 0) {
    refresh();
    i = picker_->findData(QVariant::fromValue<qint64>(id));
  }
  filling_ = true;
  if (i >= 0) picker_->setCurrentIndex(i);
  filling_ = false;
  loading_ = true;
  header_->setText(tr("Reading session #%1…").arg(id));
  const std::string path = context_.db.file_name();
  auto loaded = std::make_shared<Loaded>();
  auto work = [path, id, loaded](TaskControl& control) {
    control.setProgress(-1);
    Database db(path);  // this thread's own connection
    loaded->summary = loadSessionSummary(db, id);
    SampleRepository samples(db);
    loaded->samples = samples.ReadSamples(id);
    loaded->events = samples.ReadEvents(id);
  };
  auto done = [this, id, loaded](const TaskOutcome& outcome) {
    loading_ = false;
    if (!outcome.ok) {
      header_->setText(outcome.error);
      return;
    }
    data_ = loaded;
    shown_id_ = id;
    showLoaded(*loaded);
    emit sessionShown(id);
  };
  runTask(context_.tasks, tr("Reading session #%1").arg(id), work, done, /*cancellable=*/false);
}

void SessionReviewScreen::clearPlots() {
  while (QLayoutItem* item = plotGrid_->takeAt(0)) {
    delete item->widget();
    delete item;
  }
}

void SessionReviewScreen::showLoaded(const Loaded& d) {
  const SessionRecord& r = d.summary.record;
  const AngleUnit unit = context_.settings.angleUnit();
  QString who = d.summary.patient_code.isEmpty() ? tr("no patient") : tr("patient %1").arg(d.summary.patient_code);
  QString length = r.params.duration_s ? tr("%1 s planned").arg(*r.params.duration_s)
                                       : tr("%1 gait cycles planned").arg(r.params.gait_cycles.value_or(0));
  header_->setText(tr("<b>Session #%1</b> — %2, controller <b>%3</b>, %4, protocol %5, %6, "
                      "body-weight support %7 %. Result: <b>%8</b>. %9 samples, %10 events.")
                       .arg(r.id)
                       .arg(who, QString::fromStdString(r.params.controller),
                            r.params.mode == SessionMode::kHardware ? tr("exoskeleton") : tr("simulation"),
                            d.summary.protocol_name.isEmpty() ? tr("none") : d.summary.protocol_name, length)
                       .arg(r.params.body_weight_support_pct, 0, 'f', 0)
                       .arg(sessionEndText(d.summary.end))
                       .arg(d.samples.size())
                       .arg(d.events.size()));
  notes_->setPlainText(QString::fromStdString(r.notes));
  notesStatus_->clear();

  // plots
  clearPlots();
  std::vector<double> marks;
  for (const SessionEvent& e : d.events) {
    if (e.type == EventType::kPerturbationStart || e.type == EventType::kFall ||
        e.type == EventType::kEmergencyStop) {
      marks.push_back(e.time_s);
    }
  }
  const QString jointTitles[] = {tr("Right hip flexion"), tr("Left hip flexion"), tr("Right knee flexion"),
                                 tr("Left knee flexion")};
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    ChartCurve q{tr("measured"), QColor(0x15, 0x65, 0xc0), {}, Qt::SolidLine};
    ChartCurve ref{tr("reference"), QColor(0x90, 0x90, 0x90), {}, Qt::DashLine};
    ChartCurve cmd{tr("command"), QColor(0x2e, 0x7d, 0x32), {}, Qt::DotLine};
    for (const Sample& s : d.samples) {
      const auto joint = static_cast<ExoJoint>(j);
      q.points.emplace_back(s.time_s, displayAngle(ClinicalFlexion(joint, s.q[j]), unit));
      ref.points.emplace_back(s.time_s, displayAngle(ClinicalFlexion(joint, s.q_ref[j]), unit));
      cmd.points.emplace_back(s.time_s, displayAngle(ClinicalFlexion(joint, s.command[j]), unit));
    }
    plotGrid_->addWidget(makeSeriesChart(jointTitles[j], angleSuffix(unit), {cmd, ref, q}, marks),
                         static_cast<int>(j / 2), static_cast<int>(j % 2));
  }
  ChartCurve force{tr("|F|"), QColor(0x6a, 0x1b, 0x9a), {}, Qt::SolidLine};
  ChartCurve threshold{tr("safety threshold"), QColor(0xc6, 0x28, 0x28), {}, Qt::DashLine};
  ChartCurve margin{tr("cart-table ZMP margin"), QColor(0x15, 0x65, 0xc0), {}, Qt::SolidLine};
  ChartCurve zero{tr("support edge"), QColor(0x90, 0x90, 0x90), {}, Qt::DashLine};
  for (const Sample& s : d.samples) {
    force.points.emplace_back(s.time_s, s.force_n);
    margin.points.emplace_back(s.time_s, s.zmp_margin_m * 100);
  }
  if (!d.samples.empty()) {
    const double t0 = d.samples.front().time_s, t1 = d.samples.back().time_s;
    threshold.points = {QPointF(t0, r.params.safety_threshold_n), QPointF(t1, r.params.safety_threshold_n)};
    zero.points = {QPointF(t0, 0), QPointF(t1, 0)};
  }
  plotGrid_->addWidget(makeSeriesChart(tr("Interaction force"), tr("N"), {force, threshold}, marks), 2, 0);
  plotGrid_->addWidget(makeSeriesChart(tr("Cart-table ZMP margin to the contact polygon (+ inside)"), tr("cm"),
                                       {margin, zero}, marks),
                       2, 1);

  showMetrics();

  // events
  events_->setRowCount(static_cast<int>(d.events.size()));
  for (std::size_t i = 0; i < d.events.size(); ++i) {
    const SessionEvent& e = d.events[i];
    const int row = static_cast<int>(i);
    events_->setItem(row, 0, new QTableWidgetItem(QString::number(e.time_s, 'f', 2)));
    auto* type = new QTableWidgetItem(eventText(e.type));
    type->setForeground(eventColour(e.type));
    events_->setItem(row, 1, type);
    events_->setItem(row, 2, new QTableWidgetItem(e.value != 0 ? QString::number(e.value, 'g', 4) : QString()));
    events_->setItem(row, 3, new QTableWidgetItem(QString::fromUtf8(e.Message().data(), static_cast<int>(e.Message().size()))));
  }
  events_->resizeColumnsToContents();
  const double duration = d.samples.empty() ? 1 : d.samples.back().time_s;
  static_cast<EventTimeline*>(timeline_)->setEvents(d.events, duration);
}

void SessionReviewScreen::showMetrics() {
  if (!data_) return;
  const AngleUnit unit = context_.settings.angleUnit();
  const auto& m = data_->summary.metrics;
  metrics_->setRowCount(static_cast<int>(m.size()));
  for (std::size_t i = 0; i < m.size(); ++i) {
    double v = m[i].value;
    QString u = QString::fromStdString(m[i].unit);
    if (m[i].unit == "rad") {
      v = displayAngle(v, unit);
      u = angleSuffix(unit);
    }
    const int row = static_cast<int>(i);
    metrics_->setItem(row, 0, new QTableWidgetItem(QString::fromStdString(m[i].name)));
    auto* value = new QTableWidgetItem(std::isfinite(v) ? QString::number(v, 'g', 5) : tr("undefined"));
    value->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    metrics_->setItem(row, 1, value);
    metrics_->setItem(row, 2, new QTableWidgetItem(u));
  }
  metrics_->resizeColumnsToContents();
  if (m.empty()) {
    metrics_->setRowCount(1);
    metrics_->setItem(0, 0, new QTableWidgetItem(tr("No metrics were stored for this session.")));
  }
}

void SessionReviewScreen::onSaveNotes() {
  if (shown_id_ == 0) return;
  try {
    SessionRepository(context_.db).UpdateNotes(shown_id_, notes_->toPlainText().toStdString(),
                                               context_.who.toStdString());
    notesStatus_->setText(tr("Notes saved."));
    if (data_) data_->summary.record.notes = notes_->toPlainText().toStdString();
  } catch (const std::exception& e) {
    notesStatus_->setText(tr("Notes not saved."));
    showError(this, tr("Saving the notes"), e);
  }
}

}  // namespace exo::ui
