#include "ui/patients/patients_screen.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPushButton>
#include <QScrollArea>
#include <QSortFilterProxyModel>
#include <QSplitter>
#include <QTabWidget>
#include <QTableView>
#include <QVBoxLayout>

#include "database/database_error.h"
#include "database/patient_repository.h"
#include "ui/common/user_message.h"
#include "ui/patients/patient_form.h"
#include "ui/patients/patient_table_model.h"
#include "ui/patients/progress_view.h"
#include "ui/report/patient_progress.h"
#include "ui/patients/session_history_model.h"
#include "ui/settings/ui_settings.h"

namespace exo::ui {

PatientsScreen::PatientsScreen(UiContext& context, QWidget* parent)
    : QWidget(parent),
      context_(context),
      patients_(new PatientTableModel(this)),
      filter_(new QSortFilterProxyModel(this)),
      history_(new SessionHistoryModel(this)),
      search_(new QLineEdit),
      list_(new QTableView),
      form_(new PatientForm),
      save_(new QPushButton(tr("&Save patient"))),
      revert_(new QPushButton(tr("&Revert"))),
      startSession_(new QPushButton(tr("New session for this patient…"))),
      historyTitle_(new QLabel),
      historyView_(new QTableView),
      status_(new QLabel) {
  setObjectName(QStringLiteral("patientsScreen"));
  filter_->setSourceModel(patients_);
  filter_->setFilterCaseSensitivity(Qt::CaseInsensitive);
  filter_->setFilterKeyColumn(-1);  // search every column
  search_->setObjectName(QStringLiteral("patientSearch"));
  search_->setPlaceholderText(tr("Search by code, name or diagnosis"));
  search_->setClearButtonEnabled(true);
  list_->setObjectName(QStringLiteral("patientList"));
  list_->setModel(filter_);
  list_->setSelectionBehavior(QAbstractItemView::SelectRows);
  list_->setSelectionMode(QAbstractItemView::SingleSelection);
  list_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  list_->setSortingEnabled(true);
  list_->sortByColumn(PatientTableModel::kCode, Qt::AscendingOrder);
  list_->horizontalHeader()->setStretchLastSection(true);
  list_->verticalHeader()->hide();
  auto* newPatient = new QPushButton(tr("&New patient"));
  newPatient->setObjectName(QStringLiteral("newPatient"));
  save_->setObjectName(QStringLiteral("savePatient"));
  save_->setDefault(true);
  revert_->setObjectName(QStringLiteral("revertPatient"));
  startSession_->setObjectName(QStringLiteral("startSessionForPatient"));
  status_->setObjectName(QStringLiteral("patientStatus"));
  historyView_->setObjectName(QStringLiteral("patientHistory"));
  historyView_->setModel(history_);
  historyView_->setSelectionBehavior(QAbstractItemView::SelectRows);
  historyView_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  historyView_->verticalHeader()->hide();
  historyView_->horizontalHeader()->setStretchLastSection(true);
  historyView_->setColumnHidden(SessionHistoryModel::kPatient, true);
  history_->setAngleUnit(context_.settings.angleUnit());

  auto* left = new QWidget;
  auto* leftLayout = new QVBoxLayout(left);
  leftLayout->addWidget(search_);
  leftLayout->addWidget(list_, 1);
  leftLayout->addWidget(newPatient);

  auto* formScroll = new QScrollArea;
  formScroll->setWidget(form_);
  formScroll->setWidgetResizable(true);
  formScroll->setFrameShape(QFrame::NoFrame);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(save_);
  buttons->addWidget(revert_);
  buttons->addStretch(1);
  buttons->addWidget(startSession_);
  auto* right = new QWidget;
  auto* rightLayout = new QVBoxLayout(right);
  rightLayout->addWidget(formScroll, 3);
  rightLayout->addLayout(buttons);
  rightLayout->addWidget(status_);
  rightLayout->addWidget(historyTitle_);
  // the sessions as a list, and their figures over time
  progress_ = new ProgressView;
  auto* tabs = new QTabWidget;
  tabs->setObjectName(QStringLiteral("patientHistoryTabs"));
  tabs->addTab(historyView_, tr("Sessions"));
  tabs->addTab(progress_, tr("Progress"));
  rightLayout->addWidget(tabs, 2);

  auto* split = new QSplitter;
  split->addWidget(left);
  split->addWidget(right);
  split->setStretchFactor(0, 2);
  split->setStretchFactor(1, 3);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(split);

  connect(search_, &QLineEdit::textChanged, filter_, &QSortFilterProxyModel::setFilterFixedString);
  connect(newPatient, &QPushButton::clicked, this, &PatientsScreen::onNewPatient);
  connect(save_, &QPushButton::clicked, this, &PatientsScreen::onSave);
  connect(revert_, &QPushButton::clicked, this, &PatientsScreen::onRevert);
  connect(list_->selectionModel(), &QItemSelectionModel::selectionChanged, this,
          &PatientsScreen::onSelectionChanged);
  connect(historyView_, &QTableView::activated, this, &PatientsScreen::onHistoryActivated);
  connect(historyView_, &QTableView::doubleClicked, this, &PatientsScreen::onHistoryActivated);
  connect(startSession_, &QPushButton::clicked, this, [this] {
    if (auto id = currentPatientId()) emit newSessionRequested(*id);
  });
  connect(form_, &PatientForm::edited, this, [this] { status_->clear(); });
  connect(&context_.settings, &UiSettings::angleUnitChanged, history_, &SessionHistoryModel::setAngleUnit);

  refresh();
  if (patients_->rowCount() > 0) {
    list_->selectRow(0);
  } else {
    onNewPatient();
  }
}

std::optional<int64_t> PatientsScreen::currentPatientId() const {
  const int64_t id = form_->patient().id;
  return id > 0 ? std::optional<int64_t>(id) : std::nullopt;
}

void PatientsScreen::refresh() {
  const auto current = currentPatientId();
  try {
    patients_->setPatients(PatientRepository(context_.db).List());
  } catch (const std::exception& e) {
    showError(this, tr("Reading the patient list"), e);
  }
  if (current) {
    const int row = patients_->rowOf(*current);
    if (row >= 0) {
      selecting_ = true;
      list_->selectRow(filter_->mapFromSource(patients_->index(row, 0)).row());
      selecting_ = false;
    }
  }
  refreshHistory();
}

void PatientsScreen::refreshHistory() {
  const auto id = currentPatientId();
  startSession_->setEnabled(id.has_value());
  if (!id) {
    history_->setSessions({});
    progress_->setProgress({});
    historyTitle_->setText(tr("Sessions: save the patient first."));
    return;
  }
  try {
    history_->setSessions(loadSessionSummaries(context_.db, *id));
    historyTitle_->setText(tr("Sessions of %1 (%n session(s)); double-click one to review it.", nullptr,
                              history_->rowCount())
                               .arg(QString::fromStdString(form_->patient().code)));
    historyView_->resizeColumnsToContents();
    progress_->setProgress(report::loadPatientProgress(context_.db, *id));
  } catch (const std::exception& e) {
    showError(this, tr("Reading the session history"), e);
  }
}

void PatientsScreen::selectPatient(int64_t id) {
  int row = patients_->rowOf(id);
  if (row < 0) {
    refresh();
    row = patients_->rowOf(id);
  }
  if (row < 0) return;
  search_->clear();
  list_->selectRow(filter_->mapFromSource(patients_->index(row, 0)).row());
}

bool PatientsScreen::confirmDiscard() {
  if (!form_->isModified()) return true;
  return QMessageBox::question(this, tr("Unsaved changes"),
                               tr("The patient's file has unsaved changes. Discard them?"),
                               QMessageBox::Discard | QMessageBox::Cancel,
                               QMessageBox::Cancel) == QMessageBox::Discard;
}

void PatientsScreen::onNewPatient() {
  if (!confirmDiscard()) return;
  selecting_ = true;
  list_->clearSelection();
  selecting_ = false;
  Patient blank;
  blank.birth_year = 1970;
  blank.height_m = 1.70;
  blank.weight_kg = 70;
  form_->setPatient(blank);
  status_->clear();
  refreshHistory();
  form_->findChild<QWidget*>(QStringLiteral("patientCode"))->setFocus();
}

void PatientsScreen::onSelectionChanged() {
  if (selecting_) return;
  const QModelIndexList rows = list_->selectionModel()->selectedRows();
  if (rows.isEmpty()) return;
  const int row = filter_->mapToSource(rows.first()).row();
  const Patient& p = patients_->patientAt(row);
  if (p.id == form_->patient().id) return;
  if (!confirmDiscard()) {
    // keep the file being edited: select its row again (or none for a new patient)
    selecting_ = true;
    const int back = patients_->rowOf(form_->patient().id);
    if (back >= 0) {
      list_->selectRow(filter_->mapFromSource(patients_->index(back, 0)).row());
    } else {
      list_->clearSelection();
    }
    selecting_ = false;
    return;
  }
  form_->setPatient(p);
  status_->clear();
  refreshHistory();
}

void PatientsScreen::onSave() {
  if (!form_->validate()) {
    status_->setText(tr("Not saved: correct the marked field."));
    return;
  }
  const Patient p = form_->patient();
  try {
    PatientRepository repo(context_.db);
    int64_t id = p.id;
    if (id == 0) {
      id = repo.Add(p, context_.who.toStdString());
      status_->setText(tr("Patient %1 registered.").arg(QString::fromStdString(p.code)));
    } else if (repo.Update(p, context_.who.toStdString())) {
      status_->setText(tr("Changes to %1 saved.").arg(QString::fromStdString(p.code)));
    } else {
      status_->setText(tr("Nothing changed."));
    }
    form_->setPatient(repo.Get(id));
    refresh();
    emit patientsChanged();
  } catch (const ValidationError& e) {
    form_->showFieldMessage(QString::fromStdString(e.field()), QString::fromUtf8(e.what()));
    status_->setText(tr("Not saved: correct the marked field."));
  } catch (const std::exception& e) {
    status_->setText(tr("Not saved."));
    showError(this, tr("Saving the patient"), e);
  }
}

void PatientsScreen::onRevert() {
  const auto id = currentPatientId();
  if (!id) {
    onNewPatient();
    return;
  }
  try {
    form_->setPatient(PatientRepository(context_.db).Get(*id));
    status_->setText(tr("Changes discarded."));
  } catch (const std::exception& e) {
    showError(this, tr("Reading the patient"), e);
  }
}

void PatientsScreen::onHistoryActivated(const QModelIndex& index) {
  if (!index.isValid()) return;
  emit sessionOpened(history_->data(index, SessionHistoryModel::kIdRole).toLongLong());
}

}  // namespace exo::ui
