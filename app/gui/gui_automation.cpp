#include "app/gui/gui_automation.h"

#include <QApplication>
#include <QDir>
#include <QPixmap>
#include <QTimer>
#include <cstdio>
#include <functional>
#include <memory>

#include "database/patient_repository.h"
#include "database/protocol_repository.h"
#include "ui/common/background_task.h"
#include "ui/main_window.h"
#include "ui/patients/patients_screen.h"
#include "ui/protocols/protocols_screen.h"
#include "ui/review/session_review_screen.h"
#include "ui/session/live_session_screen.h"
#include "ui/session/new_session_screen.h"
#include "ui/trial/trial_report_screen.h"
#include "ui/trial/trial_runs.h"
#include "ui/ui_context.h"

namespace exo::gui {
namespace {

using Step = std::function<void()>;

// polls `ready` every 50 ms, then runs `next` (after `timeout_ms` anyway, with a warning)
void when(std::function<bool()> ready, int timeout_ms, Step next) {
  auto* timer = new QTimer;
  auto waited = std::make_shared<int>(0);
  QObject::connect(timer, &QTimer::timeout, timer, [timer, ready, next, waited, timeout_ms] {
    *waited += 50;
    const bool ok = ready();
    if (ok || *waited >= timeout_ms) {
      timer->stop();
      timer->deleteLater();
      if (!ok) std::fprintf(stderr, "exobalance: a scripted step timed out after %d ms\n", timeout_ms);
      next();
    }
  });
  timer->start(50);
}

void after(int ms, Step next) { QTimer::singleShot(ms, next); }

ui::SessionRequest demoRequest(const ui::UiContext& context, double seconds) {
  ui::SessionRequest r;
  auto patients = PatientRepository(context.db).List();
  if (!patients.empty()) r.plan.patient_id = patients.front().id;
  if (auto p = ProtocolRepository(context.db).FindByName("Experiment 1")) r.plan.protocol_id = p->id;
  r.plan.params.controller = "position";
  r.plan.params.duration_s = seconds;
  r.plan.params.body_weight_support_pct = 30;
  r.plan.notes = "demo session (scripted)";
  r.who = context.who.toStdString();
  r.realtime = true;
  return r;
}

}  // namespace

void startScreenshotTour(ui::MainWindow& window, ui::UiContext& context, const QString& dir) {
  QDir().mkpath(dir);
  auto failures = std::make_shared<int>(0);
  ui::MainWindow* w = &window;
  ui::UiContext* c = &context;
  auto grab = [w, dir, failures](const char* name) {
    QApplication::processEvents();
    const QString file = dir + QLatin1Char('/') + QLatin1String(name) + QStringLiteral(".png");
    if (!w->grab().save(file)) {
      ++*failures;
      std::fprintf(stderr, "exobalance: could not write %s\n", qPrintable(file));
    } else {
      std::printf("%s\n", qPrintable(file));
      std::fflush(stdout);
    }
  };
  auto idle = [w] { return w->tasks()->activeCount() == 0; };
  using S = ui::MainWindow::Screen;
  auto finish = [failures] { QApplication::exit(*failures == 0 ? 0 : 1); };

  // the chain, step by step; each waits for what the screen needs
  auto settings = [=] {
    // the patient register last, with the history of the sessions just run
    w->patients()->refresh();
    w->showScreen(S::kPatients);
    after(300, [=] {
      grab("patients");
      w->showScreen(S::kSettings);
      after(300, [=] {
        grab("settings");
        finish();
      });
    });
  };
  auto trial = [=] {
    // a small batch of trials, so that the report compares controllers
    ui::TrialPlan plan;
    plan.base = demoRequest(*c, 1);
    plan.base.plan.params.duration_s.reset();
    plan.base.plan.params.gait_cycles = 2;
    plan.base.plan.notes = "demo batch (scripted)";
    if (auto p = ProtocolRepository(c->db).FindByName("Test 2")) plan.base.plan.protocol_id = p->id;
    for (const std::string& name : c->launcher.controllerNames()) {
      if (name == "position" || name == "admittance") plan.controllers.push_back(name);
    }
    plan.trials = 2;
    w->showScreen(S::kTrialReport);
    w->trialReport()->runBatch(plan);
    when(idle, 180000, [=] {
      w->trialReport()->compare();
      when(idle, 60000, [=] {
        after(300, [=] {
          grab("trial_report");
          settings();
        });
      });
    });
  };
  auto review = [=](qint64 id) {
    w->review()->openSession(id);
    w->showScreen(S::kReview);
    when(idle, 30000, [=] {
      after(500, [=] {
        grab("review");
        trial();
      });
    });
  };
  auto live = [=] {
    auto stored = std::make_shared<qint64>(0);
    QObject::connect(w->live(), &ui::LiveSessionScreen::sessionStored, w,
                     [stored](const ui::SessionResult& r) { *stored = r.session_id; });
    try {
      w->startSession(demoRequest(*c, 20));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "exobalance: the demo session did not start: %s\n", e.what());
      ++*failures;
      settings();
      return;
    }
    // a few frames and some walking in the charts (the demo wearer falls after about a second)
    when([w] {
      const auto snap = w->live()->currentSnapshot();
      return !w->live()->isRunning() ||
             (w->live()->viewStats().frames_shown >= 5 && snap && snap->sample.time_s >= 0.7);
    }, 15000, [=] {
      grab("live_session");
      w->live()->stop();
      when([w, stored] { return *stored > 0 && !w->live()->hasSession(); }, 30000, [=] {
        // the live screen after the end: what happened and that the recording is saved
        w->showScreen(S::kLive);
        after(300, [=] {
          grab("live_session_ended");
          review(*stored);
        });
      });
    });
  };
  after(400, [=] {
    w->showScreen(S::kPatients);
    after(300, [=] {
      if (auto p = ProtocolRepository(c->db).FindByName("Test 2")) w->protocols()->selectProtocol(p->id);
      w->showScreen(S::kProtocols);
      after(300, [=] {
        grab("protocols");
        w->newSession()->refresh();
        w->showScreen(S::kNewSession);
        after(300, [=] {
          grab("new_session");
          live();
        });
      });
    });
  });
}

void startLiveMeasurement(ui::MainWindow& window, ui::UiContext& context, double seconds,
                          double control_dt_s, qint64 startup_ms, const QString& can_plugin,
                          const QString& can_interface) {
  ui::MainWindow* w = &window;
  ui::UiContext* c = &context;
  after(200, [=] {
    ui::SessionRequest r = demoRequest(*c, seconds);
    r.plan.protocol_id.reset();
    r.stop_on_fall = false;  // the loop and the view keep running for the whole measurement
    r.control_dt_s = control_dt_s;
    r.plan.notes = "live-view measurement (--measure-live)";
    if (!can_interface.isEmpty()) {
      r.plan.params.mode = SessionMode::kHardware;
      r.can_plugin = can_plugin.toStdString();
      r.can_interface = can_interface.toStdString();
    }
    try {
      w->startSession(r);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "exobalance: the measurement session did not start: %s\n", e.what());
      QApplication::exit(1);
      return;
    }
    auto fps_min = std::make_shared<double>(1e9);
    auto fps_sum = std::make_shared<double>(0);
    auto fps_n = std::make_shared<int>(0);
    auto* sampler = new QTimer(w);
    QObject::connect(sampler, &QTimer::timeout, w, [=] {
      const auto v = w->live()->viewStats();
      if (v.elapsed_s > 1.5 && w->live()->isRunning()) {  // after the first second's ramp-up
        *fps_min = std::min(*fps_min, v.fps);
        *fps_sum += v.fps;
        ++*fps_n;
      }
    });
    sampler->start(500);
    auto last = std::make_shared<ui::LiveSessionScreen::ViewStats>();
    when([=] {
      if (w->live()->isRunning()) *last = w->live()->viewStats();
      return !w->live()->isRunning();
    }, static_cast<int>(seconds * 1000) + 20000, [=] {
      sampler->stop();
      const auto& v = *last;
      const double mean_fps = v.elapsed_s > 0 ? v.frames_shown / v.elapsed_s : 0;
      std::printf(
          "{\"startup_ms\": %lld, \"seconds\": %.2f, \"control_hz\": %.0f, \"ticks\": %llu, "
          "\"overruns\": %llu, \"frames_shown\": %llu, \"frames_rendered\": %llu, "
          "\"mean_fps\": %.2f, \"min_fps_1s\": %.2f, \"mean_fps_1s\": %.2f, \"render_ms\": %.2f, "
          "\"ui_update_ms\": %.2f, \"control_thread_fifo\": %s, \"backend\": \"%s\"}\n",
          static_cast<long long>(startup_ms), v.elapsed_s, 1.0 / (control_dt_s > 0 ? control_dt_s : 0.02),
          static_cast<unsigned long long>(v.ticks), static_cast<unsigned long long>(v.overruns),
          static_cast<unsigned long long>(v.frames_shown), static_cast<unsigned long long>(v.frames_rendered),
          mean_fps, *fps_n ? *fps_min : 0.0, *fps_n ? *fps_sum / *fps_n : 0.0, v.mean_render_ms,
          v.ui_update_ms, v.realtime_scheduling ? "true" : "false",
          can_interface.isEmpty() ? "simulation" : "hardware");
      std::fflush(stdout);
      when([w] { return !w->live()->hasSession(); }, 30000, [] { QApplication::exit(0); });
    });
  });
}

}  // namespace exo::gui
