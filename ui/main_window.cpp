#include "ui/main_window.h"

#include <QCloseEvent>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QMessageBox>
#include <QPushButton>
#include <QShortcut>
#include <QStackedWidget>
#include <QStatusBar>
#include <QVBoxLayout>

#include "ui/common/background_task.h"
#include "ui/patients/patients_screen.h"
#include "ui/protocols/protocols_screen.h"
#include "ui/review/session_review_screen.h"
#include "ui/session/live_session_screen.h"
#include "ui/session/new_session_screen.h"
#include "ui/settings/settings_screen.h"
#include "ui/trial/trial_report_screen.h"

namespace exo::ui {

MainWindow::MainWindow(UiContext& context, QWidget* parent)
    : QMainWindow(parent),
      context_(context),
      tasks_(new TaskRunner),
      nav_(new QListWidget),
      stack_(new QStackedWidget),
      sessionStatus_(new QLabel),
      estop_(new QPushButton(tr("EMERGENCY STOP  (Esc)"))) {
  setObjectName(QStringLiteral("mainWindow"));
  setWindowTitle(tr("ExoBalance — balance training with the exoskeleton"));
  context_.tasks = tasks_;
  statusBar()->addPermanentWidget(tasks_, 1);

  patients_ = new PatientsScreen(context_);
  protocols_ = new ProtocolsScreen(context_);
  newSession_ = new NewSessionScreen(context_);
  live_ = new LiveSessionScreen(context_);
  review_ = new SessionReviewScreen(context_);
  trial_ = new TrialReportScreen(context_);
  settings_ = new SettingsScreen(context_);
  const std::pair<QWidget*, QString> screens[] = {
      {patients_, tr("Patients")},         {protocols_, tr("Protocols")},
      {newSession_, tr("New session")},    {live_, tr("Live session")},
      {review_, tr("Session review")},     {trial_, tr("Trial report")},
      {settings_, tr("Settings")}};
  for (const auto& [widget, title] : screens) {
    stack_->addWidget(widget);
    nav_->addItem(title);
  }
  nav_->setObjectName(QStringLiteral("navigation"));
  nav_->setFixedWidth(170);
  QFont navFont = nav_->font();
  navFont.setPointSizeF(navFont.pointSizeF() * 1.15);
  nav_->setFont(navFont);
  nav_->setSpacing(3);

  // the emergency stop: large, red, on every screen
  estop_->setObjectName(QStringLiteral("emergencyStop"));
  estop_->setMinimumSize(300, 56);
  estop_->setToolTip(tr("Stops the exoskeleton at the next control tick and holds its position. "
                        "Shortcut: Esc, from any screen."));
  estop_->setStyleSheet(QStringLiteral(
      "QPushButton { background:#c62828; color:white; font-size:18px; font-weight:bold; "
      "border:3px solid #7f0000; border-radius:8px; padding:6px 18px; }"
      "QPushButton:pressed { background:#7f0000; }"));
  sessionStatus_->setObjectName(QStringLiteral("sessionStatus"));
  QFont statusFont = sessionStatus_->font();
  statusFont.setPointSizeF(statusFont.pointSizeF() * 1.15);
  sessionStatus_->setFont(statusFont);
  auto* title = new QLabel(tr("ExoBalance"));
  QFont titleFont = title->font();
  titleFont.setPointSizeF(titleFont.pointSizeF() * 1.6);
  titleFont.setBold(true);
  title->setFont(titleFont);

  auto* topBar = new QHBoxLayout;
  topBar->addWidget(title);
  topBar->addSpacing(24);
  topBar->addWidget(sessionStatus_, 1);
  topBar->addWidget(estop_);
  auto* body = new QHBoxLayout;
  body->addWidget(nav_);
  body->addWidget(stack_, 1);
  auto* central = new QWidget;
  auto* layout = new QVBoxLayout(central);
  layout->addLayout(topBar);
  layout->addLayout(body, 1);
  setCentralWidget(central);

  auto* estopKey = new QShortcut(QKeySequence(Qt::Key_Escape), this);
  estopKey->setContext(Qt::ApplicationShortcut);
  auto* pauseKey = new QShortcut(QKeySequence(Qt::Key_F8), this);
  pauseKey->setContext(Qt::ApplicationShortcut);
  connect(estopKey, &QShortcut::activated, this, &MainWindow::emergencyStop);
  connect(pauseKey, &QShortcut::activated, live_, &LiveSessionScreen::togglePause);
  connect(estop_, &QPushButton::clicked, this, &MainWindow::emergencyStop);
  connect(nav_, &QListWidget::currentRowChanged, stack_, &QStackedWidget::setCurrentIndex);

  connect(patients_, &PatientsScreen::newSessionRequested, this, [this](qint64 id) {
    newSession_->refresh();
    newSession_->selectPatient(id);
    showScreen(Screen::kNewSession);
  });
  connect(patients_, &PatientsScreen::sessionOpened, this, [this](qint64 id) {
    review_->openSession(id);
    showScreen(Screen::kReview);
  });
  connect(patients_, &PatientsScreen::patientsChanged, newSession_, &NewSessionScreen::refresh);
  connect(protocols_, &ProtocolsScreen::protocolsChanged, this, [this] {
    newSession_->refresh();
    trial_->refresh();
  });
  connect(newSession_, &NewSessionScreen::editProtocolRequested, this, [this](qint64 id) {
    if (id > 0) protocols_->selectProtocol(id);
    showScreen(Screen::kProtocols);
  });
  newSession_->setStartedSink([this](std::unique_ptr<LiveSession> session, const SessionRequest& request) {
    live_->attach(std::move(session), request);
    onSessionStarted();
  });
  connect(live_, &LiveSessionScreen::loopEnded, this, [this] { updateSessionStatus(); });
  connect(live_, &LiveSessionScreen::sessionStored, this, [this] { onSessionStored(); });
  connect(live_, &LiveSessionScreen::reviewRequested, this, [this](qint64 id) {
    review_->openSession(id);
    showScreen(Screen::kReview);
  });
  connect(trial_, &TrialReportScreen::trialsStored, this, [this] {
    patients_->refresh();
    review_->refresh();
  });

  showScreen(Screen::kPatients);
  updateSessionStatus();
  resize(1360, 860);
}

MainWindow::~MainWindow() {
  // a running session is ended (stopped, stored) before the screens go
  live_->endAndWait(SessionCommand::kStop);
}

void MainWindow::showScreen(Screen screen) { nav_->setCurrentRow(static_cast<int>(screen)); }

MainWindow::Screen MainWindow::currentScreen() const { return static_cast<Screen>(stack_->currentIndex()); }

void MainWindow::emergencyStop() {
  if (!live_->isRunning()) {
    statusBar()->showMessage(tr("Emergency stop: no session is running."), 4000);
    return;
  }
  live_->emergencyStop();
  statusBar()->showMessage(tr("EMERGENCY STOP sent to the control loop."), 8000);
  showScreen(Screen::kLive);
}

void MainWindow::startSession(const SessionRequest& request) {
  if (live_->hasSession()) throw std::runtime_error(tr("a session is already running").toStdString());
  live_->attach(context_.launcher.start(request), request);
  onSessionStarted();
}

void MainWindow::onSessionStarted() {
  newSession_->setSessionRunning(true);
  showScreen(Screen::kLive);
  updateSessionStatus();
}

void MainWindow::onSessionStored() {
  newSession_->setSessionRunning(false);
  patients_->refresh();
  review_->refresh();
  trial_->refresh();
  updateSessionStatus();
}

void MainWindow::updateSessionStatus() {
  if (live_->isRunning()) {
    sessionStatus_->setText(tr("● Session running — the emergency stop is armed"));
    sessionStatus_->setStyleSheet(QStringLiteral("color:#1b5e20; font-weight:bold;"));
  } else if (live_->hasSession()) {
    sessionStatus_->setText(tr("Session ended — saving the recording…"));
    sessionStatus_->setStyleSheet(QStringLiteral("color:#37474f;"));
  } else {
    sessionStatus_->setText(tr("No session running"));
    sessionStatus_->setStyleSheet(QStringLiteral("color:#555;"));
  }
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (live_->isRunning()) {
    const auto answer = QMessageBox::question(
        this, tr("A session is running"),
        tr("A session is running. Close ExoBalance?\n\nThe session will be stopped safely (the "
           "exoskeleton holds its position) and everything recorded so far is saved."),
        QMessageBox::Yes | QMessageBox::No, QMessageBox::No);
    if (answer != QMessageBox::Yes) {
      event->ignore();
      return;
    }
    live_->endAndWait(SessionCommand::kStop);
  } else if (live_->hasSession()) {
    live_->endAndWait(SessionCommand::kStop);  // waits for the recording to be stored
  }
  if (tasks_->activeCount() > 0) {
    const auto answer = QMessageBox::question(
        this, tr("Work in progress"),
        tr("Work is still in progress (%1). Cancel it and close?").arg(tasks_->activeCount()),
        QMessageBox::Yes | QMessageBox::No, QMessageBox::No);
    if (answer != QMessageBox::Yes) {
      event->ignore();
      return;
    }
    tasks_->cancelAll();
  }
  event->accept();
}

}  // namespace exo::ui
