#include "ui/trial/trial_report_screen.h"

#include <QComboBox>
#include <QCoreApplication>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSpinBox>
#include <QSplitter>
#include <QTableView>
#include <QTableWidget>
#include <QVBoxLayout>

#include "database/patient_repository.h"
#include "database/protocol_repository.h"
#include "ui/common/background_task.h"
#include "ui/common/user_message.h"
#include "ui/patients/session_history_model.h"
#include "ui/session/live_session.h"
#include "ui/settings/ui_settings.h"
#include "ui/trial/trial_runs.h"

namespace exo::ui {

TrialReportScreen::TrialReportScreen(UiContext& context, QWidget* parent)
    : QWidget(parent),
      context_(context),
      sessions_(new SessionHistoryModel(this)),
      sessionView_(new QTableView),
      table_(new QTableWidget),
      status_(new QLabel),
      notes_(new QLabel),
      compare_(new QPushButton(tr("&Compare ticked sessions"))),
      exportPdf_(new QPushButton(tr("Export &PDF…"))),
      exportCsv_(new QPushButton(tr("Export C&SV…"))),
      batchProtocol_(new QComboBox),
      batchControllers_(new QListWidget),
      batchTrials_(new QSpinBox),
      batchCycles_(new QSpinBox),
      runTrials_(new QPushButton(tr("Run trials"))) {
  setObjectName(QStringLiteral("trialReportScreen"));
  sessions_->setCheckable(true);
  sessions_->setAngleUnit(context_.settings.angleUnit());
  sessionView_->setObjectName(QStringLiteral("trialSessions"));
  sessionView_->setModel(sessions_);
  sessionView_->setSelectionBehavior(QAbstractItemView::SelectRows);
  sessionView_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  sessionView_->verticalHeader()->hide();
  sessionView_->horizontalHeader()->setStretchLastSection(true);
  sessionView_->setColumnHidden(SessionHistoryModel::kMode, true);
  table_->setObjectName(QStringLiteral("trialComparison"));
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  table_->verticalHeader()->setDefaultSectionSize(22);
  table_->setWordWrap(false);
  status_->setObjectName(QStringLiteral("trialStatus"));
  status_->setWordWrap(true);
  notes_->setWordWrap(true);
  notes_->setStyleSheet(QStringLiteral("color: #555;"));
  compare_->setObjectName(QStringLiteral("compareTrials"));
  exportPdf_->setObjectName(QStringLiteral("exportPdf"));
  exportCsv_->setObjectName(QStringLiteral("exportCsv"));
  batchProtocol_->setObjectName(QStringLiteral("batchProtocol"));
  batchControllers_->setObjectName(QStringLiteral("batchControllers"));
  batchControllers_->setMaximumHeight(90);
  for (const std::string& c : context_.launcher.controllerNames()) {
    auto* item = new QListWidgetItem(QString::fromStdString(c), batchControllers_);
    item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
    item->setCheckState(c == "position" ? Qt::Checked : Qt::Unchecked);
  }
  batchTrials_->setRange(1, 20);
  batchTrials_->setValue(3);
  batchCycles_->setRange(1, 200);
  batchCycles_->setValue(10);
  batchCycles_->setSuffix(tr(" gait cycles"));
  runTrials_->setObjectName(QStringLiteral("runTrials"));

  auto* batch = new QGroupBox(tr("Batch of simulated trials (paper §6, Test 2: three per controller)"));
  auto* batchForm = new QFormLayout(batch);
  batchForm->addRow(tr("Protocol"), batchProtocol_);
  batchForm->addRow(tr("Controllers"), batchControllers_);
  batchForm->addRow(tr("Trials per controller"), batchTrials_);
  batchForm->addRow(tr("Length"), batchCycles_);
  auto* batchNote = new QLabel(tr("Body-weight support 30 %, the first patient of the register; "
                                  "the trials are stored like any session."));
  batchNote->setWordWrap(true);
  batchForm->addRow(batchNote);
  batchForm->addRow(runTrials_);

  // top: the sessions to tick and the batch of trials; below: the comparison, full width
  auto* sessionsBox = new QWidget;
  auto* sessionsLayout = new QVBoxLayout(sessionsBox);
  sessionsLayout->setContentsMargins(0, 0, 0, 0);
  sessionsLayout->addWidget(new QLabel(tr("Tick the sessions to compare:")));
  sessionsLayout->addWidget(sessionView_, 1);
  auto* selectRow = new QHBoxLayout;
  auto* all = new QPushButton(tr("Tick all"));
  auto* none = new QPushButton(tr("Tick none"));
  selectRow->addWidget(all);
  selectRow->addWidget(none);
  selectRow->addStretch(1);
  sessionsLayout->addLayout(selectRow);
  batch->setMaximumWidth(460);
  auto* top = new QWidget;
  auto* topLayout = new QHBoxLayout(top);
  topLayout->setContentsMargins(0, 0, 0, 0);
  topLayout->addWidget(sessionsBox, 1);
  topLayout->addWidget(batch);

  auto* bottom = new QWidget;
  auto* bottomLayout = new QVBoxLayout(bottom);
  bottomLayout->setContentsMargins(0, 0, 0, 0);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(compare_);
  buttons->addStretch(1);
  buttons->addWidget(exportPdf_);
  buttons->addWidget(exportCsv_);
  bottomLayout->addLayout(buttons);
  bottomLayout->addWidget(table_, 1);
  bottomLayout->addWidget(notes_);
  bottomLayout->addWidget(status_);

  auto* split = new QSplitter(Qt::Vertical);
  split->addWidget(top);
  split->addWidget(bottom);
  split->setStretchFactor(0, 2);
  split->setStretchFactor(1, 3);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(split);

  connect(compare_, &QPushButton::clicked, this, &TrialReportScreen::compare);
  connect(exportPdf_, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Export the trial report"), tr("trial-report.pdf"),
                                                   tr("PDF documents (*.pdf)"));
    if (!f.isEmpty()) exportPdf(f);
  });
  connect(exportCsv_, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Export the comparison"), tr("trial-report.csv"),
                                                   tr("CSV tables (*.csv)"));
    if (!f.isEmpty()) exportCsv(f);
  });
  connect(all, &QPushButton::clicked, this, [this] {
    for (const SessionSummary& s : sessions_->sessions()) sessions_->setChecked(s.record.id, true);
  });
  connect(none, &QPushButton::clicked, this, [this] {
    for (const SessionSummary& s : sessions_->sessions()) sessions_->setChecked(s.record.id, false);
  });
  connect(runTrials_, &QPushButton::clicked, this, &TrialReportScreen::onRunTrials);
  connect(&context_.settings, &UiSettings::angleUnitChanged, this, [this](AngleUnit unit) {
    sessions_->setAngleUnit(unit);
    showTable();
  });
  refresh();
}

QString TrialReportScreen::statusText() const { return status_->text(); }

void TrialReportScreen::refresh() {
  try {
    std::vector<SessionSummary> all = loadSessionSummaries(context_.db);
    std::vector<SessionSummary> ran;
    for (SessionSummary& s : all) {
      if (s.record.status != SessionStatus::kPlanned) ran.push_back(std::move(s));
    }
    sessions_->setSessions(std::move(ran));
    sessionView_->resizeColumnsToContents();
    const qint64 protocol = batchProtocol_->currentData().toLongLong();
    batchProtocol_->clear();
    batchProtocol_->addItem(tr("none"), QVariant::fromValue<qint64>(0));
    for (const ProtocolRecord& p : ProtocolRepository(context_.db).List()) {
      batchProtocol_->addItem(QString::fromStdString(p.name), QVariant::fromValue<qint64>(p.id));
      if (p.name == "Test 2" && protocol == 0) batchProtocol_->setCurrentIndex(batchProtocol_->count() - 1);
    }
    const int i = batchProtocol_->findData(QVariant::fromValue<qint64>(protocol));
    if (protocol != 0 && i >= 0) batchProtocol_->setCurrentIndex(i);
  } catch (const std::exception& e) {
    showError(this, tr("Reading the sessions"), e);
  }
}

void TrialReportScreen::setChecked(int64_t id, bool checked) { sessions_->setChecked(id, checked); }

std::vector<int64_t> TrialReportScreen::checkedIds() const { return sessions_->checkedIds(); }

void TrialReportScreen::compare() {
  const std::vector<int64_t> ids = checkedIds();
  if (ids.empty()) {
    status_->setText(tr("Tick the sessions to compare first."));
    return;
  }
  compare_->setEnabled(false);
  status_->setText(tr("Comparing %n session(s)…", nullptr, static_cast<int>(ids.size())));
  auto result = std::make_shared<std::shared_ptr<const TrialReport>>();
  const std::string db = context_.db.file_name();
  context_.tasks->run(
      tr("Building the trial report"),
      [db, ids, result](TaskControl& control) { *result = TrialReport::build(db, ids, control); },
      [this, result](const TaskOutcome& outcome) {
        compare_->setEnabled(true);
        if (!outcome.ok) {
          status_->setText(outcome.error);
          return;
        }
        if (!*result) {
          status_->setText(tr("Comparison cancelled."));
          return;
        }
        report_ = *result;
        showTable();
        status_->setText(tr("%n session(s) compared.", nullptr, static_cast<int>(report_->sessionIds().size())));
        emit compared();
      });
}

void TrialReportScreen::showTable() {
  if (!report_) return;
  const ComparisonTable t = report_->table(context_.settings.angleUnit());
  table_->clear();
  table_->setColumnCount(3 + static_cast<int>(t.controllers.size()));
  QStringList header{tr("Section"), tr("Measure"), tr("Unit")};
  for (int i = 0; i < t.controllers.size(); ++i) {
    header << tr("%1 (%n trial(s))", nullptr, t.trials[static_cast<std::size_t>(i)]).arg(t.controllers[i]);
  }
  table_->setHorizontalHeaderLabels(header);
  table_->setRowCount(static_cast<int>(t.rows.size()));
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const int row = static_cast<int>(r);
    const bool first = r == 0 || t.rows[r - 1].section != t.rows[r].section;
    auto* section = new QTableWidgetItem(first ? t.rows[r].section : QString());
    if (first) {
      QFont bold = section->font();
      bold.setBold(true);
      section->setFont(bold);
    }
    table_->setItem(row, 0, section);
    table_->setItem(row, 1, new QTableWidgetItem(t.rows[r].measure));
    table_->setItem(row, 2, new QTableWidgetItem(t.rows[r].unit));
    for (std::size_t c = 0; c < t.rows[r].cells.size(); ++c) {
      auto* item = new QTableWidgetItem(t.rows[r].cells[c]);
      item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      table_->setItem(row, 3 + static_cast<int>(c), item);
    }
  }
  table_->resizeColumnsToContents();
  table_->horizontalHeader()->setStretchLastSection(true);
  notes_->setText(t.notes.join(QLatin1Char('\n')));
}

void TrialReportScreen::exportPdf(const QString& path) { runExport(path, true); }
void TrialReportScreen::exportCsv(const QString& path) { runExport(path, false); }

void TrialReportScreen::runExport(const QString& path, bool pdf) {
  const std::vector<int64_t> ids = checkedIds();
  if (ids.empty() && !report_) {
    status_->setText(tr("Tick the sessions to report on first."));
    emit exported(false, path);
    return;
  }
  // the ticks changed since the last comparison: build it again in the same job
  std::shared_ptr<const TrialReport> current = report_;
  if (current && !ids.empty() && current->sessionIds() != ids) current.reset();
  const std::string db = context_.db.file_name();
  const AngleUnit unit = context_.settings.angleUnit();
  auto built = std::make_shared<std::shared_ptr<const TrialReport>>(current);
  status_->setText(pdf ? tr("Writing the PDF…") : tr("Writing the CSV…"));
  context_.tasks->run(
      pdf ? tr("Exporting the PDF report") : tr("Exporting the CSV table"),
      [db, ids, built, path, pdf, unit](TaskControl& control) {
        if (!*built) *built = TrialReport::build(db, ids, control);
        if (!*built) return;  // cancelled
        control.setText(QCoreApplication::translate("exo::ui::TrialReportScreen", "Writing %1…").arg(path));
        control.setProgress(-1);
        if (pdf) {
          (*built)->writePdf(path, unit);
        } else {
          (*built)->writeCsv(path, unit);
        }
      },
      [this, built, path](const TaskOutcome& outcome) {
        if (!outcome.ok) {
          status_->setText(outcome.error);
          emit exported(false, path);
          return;
        }
        if (!*built) {
          status_->setText(tr("Export cancelled; no file was written."));
          emit exported(false, path);
          return;
        }
        if (report_ != *built) {
          report_ = *built;
          showTable();
        }
        status_->setText(tr("Written to %1.").arg(path));
        emit exported(true, path);
      });
}

void TrialReportScreen::onRunTrials() {
  TrialPlan plan;
  for (int i = 0; i < batchControllers_->count(); ++i) {
    if (batchControllers_->item(i)->checkState() == Qt::Checked) {
      plan.controllers.push_back(batchControllers_->item(i)->text().toStdString());
    }
  }
  if (plan.controllers.empty()) {
    status_->setText(tr("Tick at least one controller for the trials."));
    return;
  }
  plan.trials = batchTrials_->value();
  SessionParams& p = plan.base.plan.params;
  p.controller = plan.controllers.front();
  p.gait_cycles = batchCycles_->value();
  p.body_weight_support_pct = 30;
  p.seed = 1;
  const qint64 protocol = batchProtocol_->currentData().toLongLong();
  if (protocol > 0) plan.base.plan.protocol_id = protocol;
  try {
    auto patients = PatientRepository(context_.db).List();
    if (!patients.empty()) plan.base.plan.patient_id = patients.front().id;
  } catch (const std::exception&) {
    // the trials run without a patient
  }
  plan.base.who = context_.who.toStdString();
  plan.base.plan.notes = tr("batch of trials").toStdString();
  runBatch(plan);
}

void TrialReportScreen::runBatch(const TrialPlan& plan) {
  runTrials_->setEnabled(false);
  auto result = std::make_shared<TrialRunsResult>();
  SessionLauncher& launcher = context_.launcher;
  context_.tasks->run(
      tr("Running %n trial(s)", nullptr, plan.trials * static_cast<int>(plan.controllers.size())),
      [&launcher, plan, result](TaskControl& control) { *result = runTrials(launcher, plan, control); },
      [this, result](const TaskOutcome& outcome) {
        runTrials_->setEnabled(true);
        refresh();
        for (int64_t id : result->session_ids) sessions_->setChecked(id, true);
        QString text = outcome.ok ? tr("%n trial(s) stored and ticked.", nullptr,
                                       static_cast<int>(result->session_ids.size()))
                                  : outcome.error;
        if (result->cancelled) text += QLatin1Char(' ') + tr("The batch was cancelled.");
        for (const std::string& e : result->errors) text += QLatin1Char('\n') + QString::fromStdString(e);
        status_->setText(text);
        emit trialsStored();
      });
}

}  // namespace exo::ui
