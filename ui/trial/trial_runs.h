#pragma once
// A batch of trials: the same protocol and parameters for several controllers, a few trials
// each, run one after another as fast as the simulation goes (issue: "a batch of trials"; paper
// §6 Test 2: three trials per controller).

#include <string>
#include <vector>

#include "ui/session/live_session.h"

namespace exo::ui {

class TaskControl;

/// What to run.
struct TrialPlan {
  SessionRequest base;                   ///< patient, protocol, parameters (controller replaced)
  std::vector<std::string> controllers;  ///< each runs `trials` times
  int trials = 3;
};

/// What ran.
struct TrialRunsResult {
  std::vector<int64_t> session_ids;  ///< stored sessions, in run order
  std::vector<std::string> errors;   ///< one line per trial that could not run or be stored
  bool cancelled = false;
};

/// Runs `plan` through `launcher` on the calling thread (a worker): trial k of every controller
/// uses seed base.seed + k, so controllers meet the same perturbations. Cancelling stops the
/// trial in progress (stored as stopped) and skips the rest. Never throws for a failing trial:
/// it is reported in `errors` and the batch goes on.
TrialRunsResult runTrials(SessionLauncher& launcher, const TrialPlan& plan, TaskControl& control);

}  // namespace exo::ui
