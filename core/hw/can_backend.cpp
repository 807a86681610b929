#include "core/hw/can_backend.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <thread>

namespace exo::hw {
namespace {

double Seconds(BusClock::duration d) { return std::chrono::duration<double>(d).count(); }

double ControlPeriodOf(const HwConfig& config, const CanBackendOptions& o) {
  const double sync = std::chrono::duration<double>(config.bus.sync_period).count();
  const double period = o.control_period_s > 0 ? o.control_period_s : sync;
  const double ratio = period / sync;
  if (!(period > 0 && period <= 1.0) || ratio < 1 - 1e-9 ||
      std::abs(ratio - std::round(ratio)) > 1e-6) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "%s: control period %.6g s must be a whole multiple (1x, 2x, ...) of the "
                  "bus.sync_period_ms %.6g s and at most 1 s",
                  config.source.c_str(), period, sync);
    throw CanBackendError(text);
  }
  return period;
}

}  // namespace

CanBackend::CanBackend(HwConfig config, CanBackendOptions options)
    : config_(std::move(config)),
      options_(std::move(options)),
      control_period_s_(ControlPeriodOf(config_, options_)),
      layout_(InsoleLayout::FromConfig(config_)),
      master_t0_(BusClock::now()),
      master_(std::make_unique<CanOpenMaster>(config_)),
      audit_(config_),
      zmp_inside_(options_.debounce_ticks),
      balanced_(options_.debounce_ticks) {
  if (options_.gait && !(options_.start_phase >= 0 && options_.start_phase < 1)) {
    throw CanBackendError("start phase " + std::to_string(options_.start_phase) +
                          " is out of range [0, 1)");
  }
  stale_since_.fill(-1);
  following_since_.fill(-1);
  // standing height of the leg model until a foot is loaded
  pelvis_z_ = options_.leg.thigh_m + options_.leg.shank_m + options_.leg.ankle_height_m;
}

CanBackend::~CanBackend() {
  if (connected_) {
    Shutdown(std::chrono::milliseconds(1000));
  }
  bus_.reset();  // the bus stops calling the master and the audit first
}

std::string CanBackend::Describe() const {
  const std::string plugin = options_.plugin.empty() ? config_.bus.plugin : options_.plugin;
  const std::string interface =
      options_.interface.empty() ? config_.bus.interface : options_.interface;
  return plugin + ":" + interface;
}

void CanBackend::Connect(std::chrono::milliseconds timeout) {
  if (connected_) {
    return;
  }
  CanBusOptions o = CanBusOptions::FromSettings(config_.bus);
  if (!options_.plugin.empty()) {
    o.plugin = options_.plugin;
  }
  if (!options_.interface.empty()) {
    o.interface = options_.interface;
  }
  try {
    bus_ = std::make_unique<CanBus>(o, std::vector<CanParticipant*>{master_.get(), &audit_});
  } catch (const CanBusError& e) {
    throw CanBackendError(std::string("CAN connect: ") + e.what());
  }
  if (timeout.count() <= 0) {
    // boot, then per node ~30 SDO transfers (in parallel across nodes), then the enable sequence
    timeout = config_.bus.boot_timeout + config_.bus.enable_timeout +
              std::chrono::milliseconds(40 * config_.bus.sdo_timeout.count()) / 10 +
              std::chrono::milliseconds(2000);
  }
  master_->RequestBoot();
  const bool ok = master_->WaitForPhase(MasterPhase::kOperational, timeout);
  // the master raises its closing event just after the phase changes: wait for it briefly
  SessionEvent buf[32];
  std::string faults;
  bool closed = false;
  for (int polls = 0; polls < 200 && !closed; ++polls) {
    const std::size_t n = master_->TakeEvents(buf, 32);
    for (std::size_t i = 0; i < n; ++i) {
      SessionEvent e = buf[i];
      e.time_s = 0;  // before the session
      setup_log_.push_back(e);
      if (e.type == EventType::kFault) {
        faults += (faults.empty() ? "" : "; ") + std::string(e.Message());
      }
      closed |= e.Message().find("all drives in Operation enabled") != std::string_view::npos;
    }
    if (n == 0) {
      closed |= !ok && polls >= 20;  // a failure: its events are out; give stragglers 20 ms
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  if (!ok) {
    const std::string phase(MasterPhaseName(master_->phase()));
    bus_.reset();
    std::string text = Describe() + ": the drives did not become operational (master phase '" +
                       phase + "' after " + std::to_string(timeout.count()) + " ms)";
    if (!faults.empty()) {
      text += ": " + faults;
    } else if (phase == "booting") {
      text +=
          ": no boot-up message; is the exoskeleton powered (or exobalance-drive-sim running "
          "on this bus)?";
    }
    throw CanBackendError(text);
  }
  connected_ = true;
}

bool CanBackend::Shutdown(std::chrono::milliseconds timeout) {
  if (!connected_) {
    return true;
  }
  connected_ = false;
  if (hold_s_.load() >= 0) {
    // a safety stop: let the quick stop take effect and the joints come to rest before the
    // drives are disabled (a shutdown right away would overtake the quick stop request)
    master_->WaitForPhase(MasterPhase::kQuickStop, std::chrono::milliseconds(500));
    const auto until = BusClock::now() + std::chrono::milliseconds(1000);
    while (BusClock::now() < until) {
      const JointActuals a = master_->LatestActuals();
      bool at_rest = true;
      for (const DriveActual& d : a.drive) {
        at_rest &= d.state != Cia402State::kOperationEnabled && std::abs(d.velocity_rad_s) < 0.01;
      }
      if (at_rest) {
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  master_->RequestShutdown();
  return master_->WaitForPhase(MasterPhase::kStopped, timeout);
}

std::vector<SessionEvent> CanBackend::TakeSetupLog() {
  std::vector<SessionEvent> out;
  out.swap(setup_log_);
  return out;
}

CanBusStats CanBackend::BusStats() const { return bus_ ? bus_->Stats() : CanBusStats{}; }

double CanBackend::SessionTimeNow() const {
  const double at_start = master_time_at_start_.load();
  return at_start > 1e299 ? -1.0 : Seconds(BusClock::now() - master_t0_) - at_start;
}

CanReactionTimes CanBackend::ReactionTimes() const {
  return {condition_seen_s_.load(), hold_s_.load()};
}

void CanBackend::Raise(double t, EventType type, int32_t code, double value, const char* fmt,
                       ...) noexcept {
  if (own_count_ == own_events_.size()) {
    ++own_dropped_;
    return;
  }
  char text[96];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(text, sizeof text, fmt, args);
  va_end(args);
  own_events_[own_count_++] = SessionEvent::Make(t, type, text, code, value);
}

// ---------------------------------------------------------------- control thread

BackendStatus CanBackend::Read(RobotState* s) noexcept {
  const BusTime now = BusClock::now();
  if (!started_) {
    started_ = true;
    session_t0_ = now;
    master_time_at_start_ = Seconds(now - master_t0_);
  }
  const double t = Seconds(now - session_t0_);
  const JointActuals a = master_->LatestActuals();
  const SensorActuals sensors = master_->LatestSensors();
  s->time_s = t;
  if (options_.gait) {
    // not measured on this bus: the wearer's joints are taken to follow the reference
    const GaitState g =
        options_.gait->At(options_.start_phase + t / options_.gait->CycleDuration());
    s->q = g.q;
    s->qd = g.qd;
  } else {
    s->q.fill(0);
    s->qd.fill(0);
  }
  for (std::size_t e = 0; e < kExoJointCount; ++e) {
    s->q[kExoJointIndex[e]] = a.drive[e].position_rad;
    s->qd[kExoJointIndex[e]] = a.drive[e].velocity_rad_s;
  }
  FillBalance(a, sensors, t, s);
  CheckDrives(a, t);
  const bool unhealthy = health_.heartbeat_lost || health_.emcy || health_.bus_error;
  if ((fault_ || unhealthy) && condition_seen_s_.load() < 0) {
    condition_seen_s_ = t;
  }
  return fault_ ? BackendStatus::kFault : BackendStatus::kOk;
}

void CanBackend::CheckDrives(const JointActuals& a, double t) noexcept {
  for (std::size_t e = 0; e < kExoJointCount; ++e) {
    const DriveActual& d = a.drive[e];
    const JointDriveConfig& c = config_.drives[e];
    const char* key = kExoJointKeys[e].data();  // NUL-terminated literals
    if (d.flags & kDriveHeartbeatLost) {
      health_.heartbeat_lost = true;  // the master raised the event naming the drive
    }
    if ((d.flags & (kDriveEmcy | kDriveFault)) && !health_.emcy) {
      health_.emcy = true;
      health_.emcy_code = d.error_code;
    }
    if (d.flags & kDriveBusFault) {
      health_.bus_error = true;
    }
    if (d.flags & kDriveStale) {
      if (stale_since_[e] < 0) {
        stale_since_[e] = t;
      } else if (t - stale_since_[e] >= options_.stale_timeout_s && !health_.bus_error) {
        health_.bus_error = true;
        Raise(t, EventType::kFault, 0, c.node_id,
              "%s (node %u) silent on the bus: no PDO for %.0f ms", key, unsigned{c.node_id},
              1000 * (t - stale_since_[e]) + 3000 * Seconds(config_.bus.sync_period));
      }
    } else {
      stale_since_[e] = -1;
    }
    if (holding_) {
      continue;  // the quick stop we asked for is not a fault
    }
    if (a.phase != MasterPhase::kOperational) {
      if (!master_failed_reported_) {
        master_failed_reported_ = true;
        Raise(t, EventType::kFault, 0, 0, "CAN master left operation (%s)",
              MasterPhaseName(a.phase).data());
      }
      fault_ = true;
      continue;
    }
    if (d.state == Cia402State::kOperationEnabled) {
      if (!(d.statusword & kSwTargetIgnored)) {
        fault_ = true;
        if (!stuck_reported_[e]) {
          stuck_reported_[e] = true;
          Raise(t, EventType::kFault, 0, c.node_id,
                "%s (node %u) does not follow its command (CSP bit 12 clear): stuck joint", key,
                unsigned{c.node_id});
        }
      }
      if (d.statusword & kSwFollowingError) {
        if (following_since_[e] < 0) {
          following_since_[e] = t;
        } else if (t - following_since_[e] >= options_.following_error_timeout_s && !fault_) {
          fault_ = true;
          Raise(t, EventType::kFault, 0, c.node_id,
                "%s (node %u) following error for %.0f ms (target %.3f, actual %.3f rad)", key,
                unsigned{c.node_id}, 1000 * (t - following_since_[e]), d.target_rad,
                d.position_rad);
        }
      } else {
        following_since_[e] = -1;
      }
    } else {
      fault_ = true;
      if (!dropped_reported_[e]) {
        dropped_reported_[e] = true;
        Raise(t, EventType::kFault, d.error_code, c.node_id,
              "%s (node %u) not in Operation enabled (%s)", key, unsigned{c.node_id},
              Cia402StateName(d.state).data());
      }
    }
  }
}

void CanBackend::FillBalance(const JointActuals& a, const SensorActuals& sensors, double t,
                             RobotState* s) noexcept {
  const LegGeometry& leg = options_.leg;
  // feet from the measured hip and knee angles: [0] right (hip 0, knee 2), [1] left (1, 3)
  const std::array<Eigen::Vector2d, 2> ankle = {
      AnkleFromHip(a.drive[0].position_rad, a.drive[2].position_rad, leg),
      AnkleFromHip(a.drive[1].position_rad, a.drive[3].position_rad, leg)};
  std::array<double, 2> load{};
  for (std::size_t f = 0; f < 2; ++f) {
    if (!layout_.present[f] || !sensors.insole_valid[f]) {
      continue;
    }
    for (int c = 0; c < layout_.cells[f]; ++c) {
      load[f] += std::max(0.0, sensors.insole[f].pressure_kpa[c]);
    }
  }
  // leg odometry: the loaded foot stays where it is, so the pelvis moves opposite to it
  const double min_load = options_.cell_load_threshold_kpa;
  const int stance = std::max(load[0], load[1]) > min_load ? (load[0] >= load[1] ? 0 : 1) : -1;
  const double x_before = pelvis_x_;
  if (stance >= 0) {
    if (stance == stance_) {
      pelvis_x_ -= ankle[stance].x() - stance_ankle_x_;
    }
    stance_ankle_x_ = ankle[stance].x();
    pelvis_z_ = -ankle[stance].y() + leg.ankle_height_m;
  }
  stance_ = stance;
  const double dt = t - last_t_;
  if (dt > 1e-6) {
    const double alpha = dt / (0.1 + dt);  // 100 ms low-pass of the odometry velocity
    pelvis_vx_ += alpha * ((pelvis_x_ - x_before) / dt - pelvis_vx_);
  }
  last_t_ = t;
  const std::array<Eigen::Vector2d, 2> heel = {
      Eigen::Vector2d(pelvis_x_ + ankle[0].x() - leg.heel_behind_ankle_m, -leg.hip_half_width_m),
      Eigen::Vector2d(pelvis_x_ + ankle[1].x() - leg.heel_behind_ankle_m, leg.hip_half_width_m)};
  const InsoleSupport sup = EstimateInsoleSupport(layout_, sensors, heel, min_load);
  s->pelvis_pos = {pelvis_x_, 0, pelvis_z_};
  s->pelvis_vel = {pelvis_vx_, 0, 0};
  s->pelvis_gyro.setZero();
  s->pelvis_rot.setIdentity();
  s->cop = sup.cop;
  s->zmp = sup.cop;  // no IMU: the CoP stands in for the ZMP (core/hw/insole_support.h)
  s->support = sup.support;
  s->support_centre = sup.centre;
  s->zmp_support_scale = sup.support.SupportScale(s->zmp, sup.centre);
  s->cop_support_scale = sup.sole.cop_scale;  // Table 11 (core/geometry/sole_support.h)
  s->zmp_margin_m = sup.support.SignedDistance(s->zmp);
  const double omega0 = std::sqrt(9.81 / std::max(0.3, pelvis_z_));
  const Eigen::Vector2d xcom(pelvis_x_ + pelvis_vx_ / omega0, 0);
  s->xcom = xcom;
  s->xcom_margin_m = sup.support.SignedDistance(xcom);
  s->zmp_inside = zmp_inside_.Update(sup.support.Contains(s->zmp));
  s->balanced = balanced_.Update(Capturable(sup.support, s->xcom_margin_m, omega0, options_.capture));
  const bool right_loaded = load[0] > min_load;
  touchdowns_.Update(right_loaded, t);
  s->touchdowns = touchdowns_.Count();
  s->fallen = false;  // not observable without an IMU

  // a cuff whose sequence counter stopped is silent: its last force must not stand
  SensorActuals fresh = sensors;
  const double silent_after = 3 * Seconds(config_.bus.sync_period) + options_.stale_timeout_s;
  for (std::size_t i = 0; i < 4; ++i) {
    if (!sensors.cuff_valid[i]) {
      continue;
    }
    if (!cuff_seen_[i] || sensors.cuff[i].sequence != cuff_sequence_[i]) {
      cuff_seen_[i] = true;
      cuff_sequence_[i] = sensors.cuff[i].sequence;
      cuff_sequence_at_[i] = t;
      cuff_silent_[i] = false;
    } else if (t - cuff_sequence_at_[i] > silent_after) {
      fresh.cuff_valid[i] = false;
      if (!cuff_silent_[i]) {
        cuff_silent_[i] = true;
        Raise(t, EventType::kFault, 0, static_cast<double>(i),
              "cuff sensor %d silent for %.0f ms: its force is ignored", static_cast<int>(i),
              1000 * (t - cuff_sequence_at_[i]));
      }
    }
  }
  const CuffInteraction cuff = EstimateCuffInteraction(fresh, options_.interaction_min_force_n);
  s->force_local = cuff.force;
  s->force_n = cuff.magnitude;
  s->force_f_max = cuff.f_max;
  s->force_leg = cuff.leg;
  const bool active = cuff.leg != ForceLeg::kNone;
  s->perturbed = active;
  if (active != interaction_active_) {
    if (active) {
      Raise(t, EventType::kPerturbationStart, static_cast<int32_t>(cuff.leg), cuff.magnitude,
            "interaction force %.0f N on the %s cuff", cuff.magnitude,
            cuff.leg == ForceLeg::kRightThigh   ? "right thigh"
            : cuff.leg == ForceLeg::kLeftThigh  ? "left thigh"
            : cuff.leg == ForceLeg::kRightShank ? "right shank"
                                                : "left shank");
    } else {
      Raise(t, EventType::kPerturbationEnd, 0, 0, "interaction force below f_min");
    }
    interaction_active_ = active;
  }
  if (cuff.faulty > cuff_faults_reported_) {
    Raise(t, EventType::kFault, 0, cuff.faulty, "%d cuff force sensor(s) report a sensor fault",
          cuff.faulty);
  }
  cuff_faults_reported_ = std::max(cuff_faults_reported_, cuff.faulty);
  // malformed / unexpected frames: counted by the audit, ignored, reported at most once a second
  const FrameAuditStats audit = audit_.Stats();
  if (audit.Anomalies() > audit_reported_ && t - audit_reported_at_ >= 1.0) {
    Raise(t, EventType::kInfo, static_cast<int32_t>(audit.last_id),
          static_cast<double>(audit.Anomalies()),
          "CAN: %llu unexpected frames ignored (last id 0x%03X, %u bytes)",
          static_cast<unsigned long long>(audit.Anomalies()), unsigned{audit.last_id},
          unsigned{audit.last_len});
    audit_reported_ = audit.Anomalies();
    audit_reported_at_ = t;
  }
}

BackendStatus CanBackend::Apply(const JointTargets& targets) noexcept {
  if (holding_) {
    return BackendStatus::kOk;  // the drives are in quick stop; nothing more is sent
  }
  std::array<double, kExoJointCount> q{}, qd{};
  for (std::size_t e = 0; e < kExoJointCount; ++e) {
    q[e] = targets.q[kExoJointIndex[e]];
    qd[e] = targets.qd[kExoJointIndex[e]];
    if (!std::isfinite(q[e]) || !std::isfinite(qd[e])) {
      return BackendStatus::kNonFinite;  // the supervisor should have held: never send it
    }
  }
  master_->WriteTargets(q, qd);
  return BackendStatus::kOk;
}

void CanBackend::Hold() noexcept {
  if (holding_) {
    return;
  }
  holding_ = true;
  master_->RequestQuickStop();
  hold_s_ = started_ ? Seconds(BusClock::now() - session_t0_) : 0.0;
}

std::size_t CanBackend::TakeEvents(SessionEvent* out, std::size_t max) noexcept {
  std::size_t n = std::min(max, own_count_);
  std::copy(own_events_.begin(), own_events_.begin() + static_cast<std::ptrdiff_t>(n), out);
  std::copy(own_events_.begin() + static_cast<std::ptrdiff_t>(n),
            own_events_.begin() + static_cast<std::ptrdiff_t>(own_count_), own_events_.begin());
  own_count_ -= n;
  const std::size_t m = master_->TakeEvents(out + n, max - n);
  const double offset = master_time_at_start_.load();
  for (std::size_t i = n; i < n + m; ++i) {
    out[i].time_s = std::max(0.0, out[i].time_s - offset);  // master clock -> session time
  }
  return n + m;
}

}  // namespace exo::hw
