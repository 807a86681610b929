#pragma once
// One recorded transition of the BDMG (paper §3.1-§3.2, Table 3): the state and command at a
// step and what followed at the next step. Header-only value types, shared by the collector
// (core/learn), the SQLite process database (database/) and the training code.

#include <cstdint>
#include <string>

#include "core/control/recognizer_input.h"

namespace exo {

/// Where a transition comes from: a training stage (rolled out stochastically, as in training)
/// or an evaluation run (deterministic). Stored in the database: never renumber.
enum class ProcessSource : int {
  kEvaluation = 0,
  kTraining1 = 1,
  kTraining2 = 2,
  kTraining3 = 3,
  kTraining4 = 4
};

/// "evaluation", "training1", ... "training4".
inline std::string ProcessSourceName(ProcessSource s) {
  return s == ProcessSource::kEvaluation ? "evaluation"
                                         : "training" + std::to_string(static_cast<int>(s));
}

/// Sample sets a transition belongs to (bit flags): the balance set of Table 3 and the
/// compliance set of §3.2 are sampled with different periods from the same rollouts.
enum ProcessSampleSet : uint32_t {
  kBalanceSet = 1u << 0,     ///< training 1-4 and evaluation, Table 3's periods
  kComplianceSet = 1u << 1,  ///< training 4 and evaluation, §3.2's periods
};

/// One transition s_t, X_t -> labels at t + 1.
struct ProcessSample {
  int64_t episode = 0;    ///< episode number within its collection run
  int32_t step = 0;       ///< control step t within the episode
  uint32_t sets = 0;      ///< ProcessSampleSet bits
  double time_s = 0;      ///< simulation time at t, s
  double phase = 0;       ///< reference phase at t, [0, 1)
  RecognizerInput input;  ///< M_B, M_S, X, Y at t
  // labels
  bool balanced_next = false;  ///< g: b at t + 1 (paper's "balance state at the next time step")
  double force_next_n = 0;     ///< |F| at t + 1, N
  ForceLeg force_leg_next = ForceLeg::kNone;  ///< loaded segment at t + 1
  bool fallen_next = false;                   ///< the step ended the episode with a fall

  /// Abnormal balance label: imbalance at the next step.
  bool ImbalanceNext() const { return !balanced_next; }
  /// Abnormal compliance label: f_{t+1} above the tolerance of the segment it loads then.
  bool OverloadNext() const { return AtOrAboveTolerance(force_next_n, force_leg_next); }
};

}  // namespace exo
