#include "core/session/session_runner.h"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace exo {
namespace {
constexpr std::size_t kMaxQueuedCommands = 64;
}

void SessionConfig::Validate() const {
  if (!(duration_s >= 0 && duration_s <= 4 * 3600)) {
    throw std::invalid_argument("session duration " + std::to_string(duration_s) + " s is out of range [0, 14400]");
  }
  if (gait_cycles < 0 || gait_cycles > 10000) {
    throw std::invalid_argument("gait cycles " + std::to_string(gait_cycles) + " is out of range [0, 10000]");
  }
  if (duration_s == 0 && gait_cycles == 0) {
    throw std::invalid_argument("a session needs a duration or a number of gait cycles");
  }
  if (!(start_phase >= 0 && start_phase < 1)) {
    throw std::invalid_argument("start phase " + std::to_string(start_phase) + " is out of range [0, 1)");
  }
}

const char* SessionOutcomeName(SessionOutcome o) {
  switch (o) {
    case SessionOutcome::kRunning: return "running";
    case SessionOutcome::kCompleted: return "completed";
    case SessionOutcome::kStopped: return "stopped";
    case SessionOutcome::kEmergencyStopped: return "emergency_stopped";
    case SessionOutcome::kFallen: return "fallen";
    case SessionOutcome::kFault: return "fault";
  }
  return "unknown";
}

SessionRunner::SessionRunner(SessionConfig config, Backend& backend, WearerModel& wearer,
                             Controller& controller, std::shared_ptr<const ReferenceGait> gait,
                             std::vector<SampleSink*> sinks, MetricsAccumulator* metrics)
    : config_(config),
      backend_(backend),
      wearer_(wearer),
      controller_(controller),
      gait_(std::move(gait)),
      sinks_(std::move(sinks)),
      metrics_(metrics),
      observation_(kObservationSize),
      safety_(config.safety),
      dt_(backend.ControlPeriod()) {
  config_.Validate();
  commands_.reserve(kMaxQueuedCommands);
  recent_.resize(std::max<std::size_t>(1, config_.recent_samples));
  controller_.Reset();
  safety_.Reset();
}

SessionRunner::~SessionRunner() {
  if (thread_.joinable()) {
    Post(SessionCommand::kStop);
    thread_.join();
  }
}

void SessionRunner::Post(SessionCommand command) {
  std::lock_guard lock(commands_mutex_);
  // an emergency stop always gets through: it replaces the oldest queued command if full
  if (commands_.size() >= kMaxQueuedCommands) commands_.erase(commands_.begin());
  commands_.push_back(command);
  has_commands_.store(true, std::memory_order_release);
}

void SessionRunner::DrainCommands() {
  if (!has_commands_.load(std::memory_order_acquire)) return;
  std::lock_guard lock(commands_mutex_);
  for (SessionCommand c : commands_) {
    switch (c) {
      case SessionCommand::kPause:
        if (!paused_) {
          Emit(SessionEvent::Make(state_.time_s, EventType::kPause, "paused by the operator"));
          pause_targets_.q = state_.q;
          pause_targets_.qd.fill(0);
        }
        paused_ = true;
        break;
      case SessionCommand::kResume:
        if (paused_) Emit(SessionEvent::Make(state_.time_s, EventType::kResume, "resumed by the operator"));
        paused_ = false;
        break;
      case SessionCommand::kStop:
        if (outcome_ == SessionOutcome::kRunning) {
          outcome_ = SessionOutcome::kStopped;
          Emit(SessionEvent::Make(state_.time_s, EventType::kStop, "stopped by the operator"));
        }
        break;
      case SessionCommand::kEmergencyStop:
        backend_.Hold();
        if (outcome_ == SessionOutcome::kRunning || outcome_ == SessionOutcome::kStopped) {
          outcome_ = SessionOutcome::kEmergencyStopped;
          Emit(SessionEvent::Make(state_.time_s, EventType::kEmergencyStop, "emergency stop"));
        }
        break;
    }
  }
  commands_.clear();
  has_commands_.store(false, std::memory_order_release);
}

void SessionRunner::Emit(const SessionEvent& e) {
  for (SampleSink* s : sinks_) {
    if (!s->PushEvent(e)) ++overflows_;
  }
}

void SessionRunner::Publish(const Sample& s) {
  for (SampleSink* sink : sinks_) {
    if (!sink->PushSample(s)) ++overflows_;
  }
  if (metrics_) metrics_->Push(s);
  std::lock_guard lock(snapshot_mutex_);
  snapshot_.sample = s;
  snapshot_.pelvis = {state_.pelvis_pos.x(), state_.pelvis_pos.y(), state_.pelvis_pos.z()};
  snapshot_.ticks = ticks_;
  snapshot_.overruns = overruns_;
  snapshot_.sink_overflows = overflows_;
  snapshot_.paused = paused_;
  recent_[recent_next_] = s;
  recent_next_ = (recent_next_ + 1) % recent_.size();
  recent_count_ = std::min(recent_count_ + 1, recent_.size());
}

bool SessionRunner::Tick() {
  DrainCommands();
  if (outcome_ != SessionOutcome::kRunning) return false;
  const BackendStatus read = backend_.Read(&state_);
  const double cycles = config_.start_phase + state_.time_s / gait_->CycleDuration();
  const double phase = WrapPhase(cycles);
  reference_ = gait_->At(cycles);
  BuildObservation(state_, reference_, phase, observation_.data());
  const ControlInput in{state_, reference_, phase, observation_.data(), dt_};

  if (ticks_ == 0 && !controller_.Note().empty()) {
    Emit(SessionEvent::Make(state_.time_s, EventType::kInfo, controller_.Note()));
  }
  uint32_t control_flags = 0;
  bool hold = paused_;
  SafetyVerdict verdict;
  if (!paused_) {
    wearer_.Compute(in, &targets_);
    KeepWearerAim(&targets_);  // the wearer's own hip and knee torque pulls toward it
    hold = controller_.Compute(in, &targets_, &control_flags) == ControlStatus::kHold;
    if (hold) {
      // the controller could not command: its exo joints keep their position this tick
      for (std::size_t j : kExoJointIndex) {
        targets_.q[j] = state_.q[j];
        targets_.qd[j] = 0;
      }
    }
    verdict = safety_.Check(state_, backend_.Health(), last_tick_overran_, &targets_);
    if (verdict.onset) {
      Emit(SessionEvent::Make(state_.time_s, EventType::kSafetyReaction, verdict.message, verdict.code));
    }
    hold = hold || verdict.reaction >= SafetyReaction::kHold;
  } else {
    targets_ = pause_targets_;
  }

  Sample s;
  s.time_s = state_.time_s;
  s.phase = phase;
  for (std::size_t e = 0; e < kExoJointCount; ++e) {
    const std::size_t j = kExoJointIndex[e];
    s.q[e] = state_.q[j];
    s.q_ref[e] = reference_.q[j];
    s.command[e] = targets_.q[j];
  }
  s.zmp = {state_.zmp.x(), state_.zmp.y()};
  s.cop = {state_.cop.x(), state_.cop.y()};
  s.support_centre = {state_.support_centre.x(), state_.support_centre.y()};
  s.zmp_support_scale = state_.zmp_support_scale;
  s.cop_support_scale = state_.cop_support_scale;
  s.zmp_margin_m = state_.zmp_margin_m;
  s.xcom_margin_m = state_.xcom_margin_m;
  s.support_points = static_cast<int>(state_.support.size());
  s.pelvis_x_m = state_.pelvis_pos.x();
  s.pelvis_z_m = state_.pelvis_pos.z();
  s.force = {state_.force_local.x(), state_.force_local.y(), state_.force_local.z()};
  s.force_n = state_.force_n;
  s.force_leg = state_.force_leg;
  s.wearer_force_n = WearerCuffForceN(state_.wearer_torque_nm);
  s.flags = (state_.balanced ? kSampleBalanced : 0u) | (state_.zmp_inside ? kSampleZmpInside : 0u) |
            (state_.perturbed ? kSamplePerturbed : 0u) |
            (state_.fallen ? kSampleFallen : 0u) | (hold && !paused_ ? kSampleSafetyHold : 0u) |
            (verdict.force_above_threshold ? kSampleForceAboveThreshold : 0u) |
            ((control_flags & kControlAbnormal) ? kSampleAbnormal : 0u) |
            ((control_flags & kControlCorrected) ? kSampleCorrected : 0u);
  if (control_flags & kControlAbnormal) {
    Emit(SessionEvent::Make(s.time_s, EventType::kAbnormalCommand, "recognizer flagged the command"));
  }
  if (control_flags & kControlCorrected) {
    Emit(SessionEvent::Make(s.time_s, EventType::kCorrection, "corrector replaced the command"));
  }
  ++ticks_;
  Publish(s);

  if (read == BackendStatus::kFallen && config_.stop_on_fall) {
    Emit(SessionEvent::Make(s.time_s, EventType::kFall, "fall detected"));
    outcome_ = SessionOutcome::kFallen;
    return false;
  }
  if (verdict.reaction == SafetyReaction::kStop) {
    backend_.Hold();
    outcome_ = SessionOutcome::kFault;
    return false;
  }
  if (read == BackendStatus::kFault || read == BackendStatus::kNonFinite) {
    backend_.Hold();
    Emit(SessionEvent::Make(s.time_s, EventType::kFault, "backend fault"));
    outcome_ = SessionOutcome::kFault;
    return false;
  }
  const BackendStatus applied = backend_.Apply(targets_);
  const std::size_t n = backend_.TakeEvents(events_.data(), events_.size());
  for (std::size_t i = 0; i < n; ++i) Emit(events_[i]);
  if (applied == BackendStatus::kFault || applied == BackendStatus::kNonFinite) {
    backend_.Hold();
    Emit(SessionEvent::Make(s.time_s, EventType::kFault, "backend fault while applying the command"));
    outcome_ = SessionOutcome::kFault;
    return false;
  }
  const double t_next = state_.time_s + dt_;
  const bool time_up = config_.duration_s > 0 && t_next >= config_.duration_s - 1e-9;
  const bool cycles_up = config_.gait_cycles > 0 &&
                         t_next / gait_->CycleDuration() >= config_.gait_cycles - 1e-9;
  if (time_up || cycles_up) {
    outcome_ = SessionOutcome::kCompleted;
    return false;
  }
  return true;
}

SessionOutcome SessionRunner::Run() {
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dt_));
  auto next = Clock::now();
  while (Tick()) {
    if (!config_.realtime) continue;
    next += period;
    const auto now = Clock::now();
    last_tick_overran_ = now > next;
    if (now > next) {
      ++overruns_;
      // far behind (a debugger, a stall): re-sync instead of running a burst of late ticks
      if (now - next > 5 * period) next = now;
    } else {
      std::this_thread::sleep_until(next);
    }
  }
  std::lock_guard lock(snapshot_mutex_);
  snapshot_.outcome = outcome_;
  snapshot_.ticks = ticks_;
  snapshot_.overruns = overruns_;
  snapshot_.sink_overflows = overflows_;
  return outcome_;
}

void SessionRunner::Start() {
  if (thread_.joinable()) throw std::logic_error("session already started");
  thread_ = std::thread([this] { Run(); });
}

SessionOutcome SessionRunner::Join() {
  if (thread_.joinable()) thread_.join();
  return Snapshot().outcome;
}

SessionSnapshot SessionRunner::Snapshot() const {
  std::lock_guard lock(snapshot_mutex_);
  return snapshot_;
}

std::size_t SessionRunner::RecentSamples(Sample* out, std::size_t max) const {
  std::lock_guard lock(snapshot_mutex_);
  const std::size_t n = std::min(max, recent_count_);
  const std::size_t start = (recent_next_ + recent_.size() - n) % recent_.size();
  for (std::size_t i = 0; i < n; ++i) out[i] = recent_[(start + i) % recent_.size()];
  return n;
}

}  // namespace exo
