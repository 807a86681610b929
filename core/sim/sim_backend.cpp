#include "core/sim/sim_backend.h"

#include <cstdio>

namespace exo {

SimBackend::SimBackend(std::unique_ptr<ExoSimulation> sim, double start_phase)
    : sim_(std::move(sim)), qpos_(sim_->Model()->nq) {
  sim_->Reset(start_phase);
  ends_seen_ = sim_->Interaction().EndedCount();
  PublishQpos();
}

void SimBackend::PublishQpos() {
  std::lock_guard lock(qpos_mutex_);
  std::copy(sim_->Data()->qpos, sim_->Data()->qpos + qpos_.size(), qpos_.begin());
}

void SimBackend::CopyQpos(double* out) const {
  std::lock_guard lock(qpos_mutex_);
  std::copy(qpos_.begin(), qpos_.end(), out);
}

BackendStatus SimBackend::Read(RobotState* state) noexcept {
  sim_->FillState(state);
  return state->fallen ? BackendStatus::kFallen : BackendStatus::kOk;
}

BackendStatus SimBackend::Apply(const JointTargets& targets) noexcept {
  // a hold keeps the position of the moment it began, with zero target velocity
  const TickStatus s = sim_->Step(holding_ ? hold_ : targets);
  PublishQpos();
  pending_fired_ = sim_->FiredCount();
  switch (s) {
    case TickStatus::kNonFinite: return BackendStatus::kNonFinite;
    case TickStatus::kFallen: return BackendStatus::kFallen;
    case TickStatus::kOk: break;
  }
  return BackendStatus::kOk;
}

void SimBackend::Hold() noexcept {
  if (holding_) return;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    hold_.q[i] = sim_->JointAngle(i);
    hold_.qd[i] = 0;
  }
  holding_ = true;
}

std::size_t SimBackend::TakeEvents(SessionEvent* out, std::size_t max) noexcept {
  std::size_t n = 0;
  const double t = sim_->Time();
  for (std::size_t k = 0; k < pending_fired_ && n < max; ++k) {
    const ResolvedPerturbation& r = sim_->Scheduler().Events()[sim_->Fired(k)];
    char text[96];
    std::snprintf(text, sizeof(text), "%s %.0f N on %s", PerturbationKindName(r.event.kind),
                  r.magnitude_n, SegmentName(r.segment));
    out[n++] = SessionEvent::Make(t, EventType::kPerturbationStart, text,
                                  static_cast<int32_t>(sim_->Fired(k)), r.magnitude_n);
  }
  pending_fired_ = 0;
  // counted, not edge-detected: an interaction may start and end within one tick
  const InteractionForceModel& f = sim_->Interaction();
  if (f.EndedCount() != ends_seen_ && n < max) {
    out[n++] = SessionEvent::Make(t, EventType::kPerturbationEnd, InteractionEndText(f.LastEnd()));
  }
  ends_seen_ = f.EndedCount();
  return n;
}

}  // namespace exo
