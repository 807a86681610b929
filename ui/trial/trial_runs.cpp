#include "ui/trial/trial_runs.h"

#include <QCoreApplication>
#include <chrono>
#include <thread>

#include "ui/common/background_task.h"

namespace exo::ui {

TrialRunsResult runTrials(SessionLauncher& launcher, const TrialPlan& plan, TaskControl& control) {
  TrialRunsResult result;
  const int total = static_cast<int>(plan.controllers.size()) * plan.trials;
  int done = 0;
  for (int k = 0; k < plan.trials && !result.cancelled; ++k) {
    for (const std::string& controller : plan.controllers) {
      if (control.cancelled()) {
        result.cancelled = true;
        break;
      }
      control.setText(QCoreApplication::translate("exo::ui::TrialRuns", "Trial %1 of %2: %3")
                          .arg(done + 1)
                          .arg(total)
                          .arg(QString::fromStdString(controller)));
      SessionRequest request = plan.base;
      request.plan.params.controller = controller;
      request.plan.params.seed = plan.base.plan.params.seed + static_cast<uint64_t>(k);
      request.realtime = false;
      try {
        std::unique_ptr<LiveSession> session = launcher.start(request);
        const double planned = session->plannedDuration();
        while (!session->loopEnded()) {
          if (control.cancelled()) {
            session->post(SessionCommand::kStop);
            result.cancelled = true;
          }
          const double t = session->snapshot().sample.time_s;
          control.setProgress((done + (planned > 0 ? std::min(1.0, t / planned) : 0)) / total);
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        SessionResult r = session->finish();
        result.session_ids.push_back(r.session_id);
        if (!r.error.empty()) result.errors.push_back(r.error);
      } catch (const std::exception& e) {
        result.errors.push_back(controller + ": " + e.what());
      }
      ++done;
      control.setProgress(static_cast<double>(done) / total);
      if (result.cancelled) break;
    }
  }
  return result;
}

}  // namespace exo::ui
