#include "app/drive_sim/hil_simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>

#include "core/control/observation.h"

namespace exo::app {
namespace {

using Clock = std::chrono::steady_clock;

// touch sensors of the MJCF's sole cells (resources/model/exo_human.xml), per foot
constexpr const char* kTouchNames[8] = {
    "right_heel_medial", "right_heel_lateral", "right_toe_medial", "right_toe_lateral",
    "left_heel_medial",  "left_heel_lateral",  "left_toe_medial",  "left_toe_lateral"};
// each corner cell stands for a quarter of the sole (the foot box is 0.177 m x 0.09 m)
constexpr double kCornerAreaM2 = 0.177 * 0.09 / 4;

const Clock::time_point kProgramStart = Clock::now();

double WallSeconds() { return std::chrono::duration<double>(Clock::now() - kProgramStart).count(); }

// pressure at (x, y) of the bilinear field through the four corner pressures (heel/toe ×
// y-low/y-high), the point clamped onto the rectangle the corners span
double Bilinear(double x, double y, double x0, double x1, double y0, double y1, double p00,
                double p01, double p10, double p11) {
  const double u = std::clamp((x - x0) / (x1 - x0), 0.0, 1.0);
  const double v = std::clamp((y - y0) / (y1 - y0), 0.0, 1.0);
  return (1 - u) * ((1 - v) * p00 + v * p01) + u * ((1 - v) * p10 + v * p11);
}

}  // namespace

HilSimulation::HilSimulation(const HilOptions& options, const hw::HwConfig& config,
                             std::shared_ptr<const ReferenceGait> gait)
    : options_(options), config_(config), gait_(std::move(gait)), observation_(kObservationSize) {
  SimConfig sc;
  sc.control_dt = options_.sim_dt;
  sc.Validate();
  sim_ = std::make_unique<ExoSimulation>(sc, gait_);
  if (options_.protocol_path) {
    sim_->SetProtocol(Protocol::Load(*options_.protocol_path), options_.seed);
  }
  sim_->Reset(options_.start_phase);
  wearer_ = MakeControllers("position", options_.model_path, options_.wearer);

  const mjModel* m = sim_->Model();
  for (int i = 0; i < 8; ++i) {
    const int id = mj_name2id(m, mjOBJ_SENSOR, kTouchNames[i]);
    if (id < 0) {
      throw std::runtime_error(sc.model_path + ": no touch sensor '" + kTouchNames[i] + "'");
    }
    touch_adr_[i] = m->sensor_adr[id];
    const int site = m->sensor_objid[id];
    // foot body frame (ankle origin) -> insole frame: x from the heel edge 0.0435 m behind
    const double x = m->site_pos[3 * site] + 0.0435;
    const double y = m->site_pos[3 * site + 1];
    (i < 4 ? corner_ : corner_left_)[i % 4] = {x, y};
  }

  // the drives start where the model starts, so the first PD step does not jerk
  const std::array<double, kExoJointCount> q0 = sim_->ExoAngles();
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    hw::DriveNodeParams p = hw::DriveNodeParams::FromConfig(config_.drives[j]);
    p.initial_position_counts = config_.drives[j].PositionToCounts(q0[j]);
    drives_.push_back(std::make_unique<hw::DriveNode>(p));
    last_state_[j] = hw::Cia402State::kUnknown;
    if (config_.drives[j].key() == options_.fault_joint) {
      fault_drive_ = static_cast<int>(j);
    }
  }
  if (options_.fault && fault_drive_ < 0) {
    throw std::invalid_argument("--fault-joint '" + options_.fault_joint +
                                "': expected right_hip, left_hip, right_knee or left_knee");
  }
  for (const hw::SensorNodeConfig& s : config_.sensors) {
    sensors_.push_back(std::make_unique<hw::SensorNode>(s));
  }
  sim_->FillState(&state_);
  for (std::size_t i = 0; i < kJointCount; ++i) {
    frozen_.q[i] = sim_->JointAngle(i);
  }
}

HilSimulation::~HilSimulation() { Stop(); }

std::vector<hw::CanParticipant*> HilSimulation::Participants() const {
  std::vector<hw::CanParticipant*> out;
  for (const auto& d : drives_) {
    out.push_back(d.get());
  }
  for (const auto& s : sensors_) {
    out.push_back(s.get());
  }
  return out;
}

void HilSimulation::Start() {
  stop_ = false;
  thread_ = std::thread([this] { Loop(); });
}

void HilSimulation::Stop() {
  stop_ = true;
  if (thread_.joinable()) {
    thread_.join();
  }
}

void HilSimulation::Log(const char* fmt, ...) const {
  char text[256];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(text, sizeof text, fmt, args);
  va_end(args);
  std::printf("[%8.3f] %s\n", WallSeconds(), text);
  std::fflush(stdout);
}

void HilSimulation::Loop() {
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.sim_dt));
  auto next = Clock::now();
  while (!stop_) {
    Tick();
    next += period;
    const auto now = Clock::now();
    if (now > next + 5 * period) {
      next = now;  // far behind (a loaded machine): re-sync, the physics stays real time
    } else {
      std::this_thread::sleep_until(next);
    }
  }
}

void HilSimulation::ReportDrives(bool force) {
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    const hw::DriveNodeStatus st = drives_[j]->Status();
    const std::string key(config_.drives[j].key());
    if (st.abort_reactions != last_aborts_[j]) {
      last_aborts_[j] = st.abort_reactions;
      Log("%s (node %u): master heartbeat lost -> abort connection 0x6007 = %d", key.c_str(),
          unsigned{config_.drives[j].node_id}, config_.drives[j].abort_connection_option);
    }
    if (st.state != last_state_[j] || force) {
      last_state_[j] = st.state;
      Log("%s (node %u): %s, q %.3f rad", key.c_str(), unsigned{config_.drives[j].node_id},
          std::string(hw::Cia402StateName(st.state)).c_str(),
          config_.drives[j].CountsToPosition(st.position_counts));
    }
  }
}

void HilSimulation::Tick() {
  std::array<hw::DriveNodeStatus, kExoJointCount> st;
  bool all_enabled = true;
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    st[j] = drives_[j]->Status();
    all_enabled &= st[j].state == hw::Cia402State::kOperationEnabled;
  }
  ReportDrives(false);
  const double wall = WallSeconds();
  if (all_enabled && !was_enabled_) {
    if (!running_ || sim_->Fallen()) {
      sim_->Reset(options_.start_phase);
      Log("model reset at phase %.3f: walking with the drives", options_.start_phase);
    }
    if (!running_) {
      enabled_wall_s_ = wall;
    }
    running_ = true;
  }
  was_enabled_ = all_enabled;
  if (options_.fault && running_ && !fault_done_ && wall - enabled_wall_s_ >= options_.fault_at_s) {
    fault_done_ = true;
    drives_[static_cast<std::size_t>(fault_drive_)]->InjectFault(*options_.fault);
    Log("fault injected: %s on %s, %.3f s after the drives were enabled",
        std::string(hw::DriveFaultName(*options_.fault)).c_str(), options_.fault_joint.c_str(),
        wall - enabled_wall_s_);
  }
  if (options_.status_every_s > 0 && wall - last_status_s_ >= options_.status_every_s) {
    last_status_s_ = wall;
    Log("model t %.2f s, pelvis x %.3f z %.3f, %s", sim_->Time(), sim_->PelvisPosition().x(),
        sim_->PelvisPosition().z(), running_ ? (sim_->Fallen() ? "fallen" : "walking") : "waiting");
  }
  if (!running_) {
    return;  // the model waits in its reset pose until the drives are enabled
  }

  // the wearer's own joints: the wearer model while the exoskeleton runs, else frozen
  if (all_enabled) {
    sim_->FillState(&state_);
    const double cycles = sim_->Cycles();
    const GaitState reference = gait_->At(cycles);
    const double phase = WrapPhase(cycles);
    BuildObservation(state_, reference, phase, observation_.data());
    const ControlInput in{state_, reference, phase, observation_.data(), options_.sim_dt};
    wearer_.wearer->Compute(in, &targets_);
    frozen_ = targets_;
  } else {
    targets_ = frozen_;
    for (std::size_t i = 0; i < kJointCount; ++i) {
      targets_.qd[i] = 0;
    }
  }
  // the exo joints follow the drives
  for (std::size_t j = 0; j < kExoJointCount; ++j) {
    const hw::JointDriveConfig& c = config_.drives[j];
    targets_.q[kExoJointIndex[j]] = c.CountsToPosition(st[j].position_counts);
    targets_.qd[kExoJointIndex[j]] = c.CountsToVelocity(st[j].velocity_counts_s);
  }
  const bool fallen_before = sim_->Fallen();
  const TickStatus status = sim_->Step(targets_);
  if (status == TickStatus::kNonFinite) {
    Log("model diverged (non-finite state): reset");
    sim_->Reset(options_.start_phase);
  } else if (sim_->Fallen() && !fallen_before) {
    Log("the wearer fell in the model at t %.2f s", sim_->Time());
  }
  FeedSensors();
}

void HilSimulation::FeedSensors() {
  const mjData* d = sim_->Data();
  for (const auto& node : sensors_) {
    const hw::SensorNodeConfig& c = node->config();
    if (c.kind == hw::SensorKind::kInsole) {
      const bool left = c.slot == 1;
      const auto& corner = left ? corner_left_ : corner_;
      std::array<double, 4> p{};  // kPa at heel medial, heel lateral, toe medial, toe lateral
      for (int k = 0; k < 4; ++k) {
        p[k] = d->sensordata[touch_adr_[(left ? 4 : 0) + k]] / kCornerAreaM2 / 1000.0;
      }
      // corners sorted into (heel|toe) x (low y|high y)
      const double x0 = corner[0][0], x1 = corner[2][0];
      const bool medial_high = corner[0][1] > corner[1][1];
      const double y0 = medial_high ? corner[1][1] : corner[0][1];
      const double y1 = medial_high ? corner[0][1] : corner[1][1];
      const double heel_lo = medial_high ? p[1] : p[0], heel_hi = medial_high ? p[0] : p[1];
      const double toe_lo = medial_high ? p[3] : p[2], toe_hi = medial_high ? p[2] : p[3];
      std::array<double, hw::kMaxInsoleCells> kpa{};
      for (int i = 0; i < c.cells && i < static_cast<int>(c.cell_positions_m.size()); ++i) {
        kpa[i] = Bilinear(c.cell_positions_m[i][0], c.cell_positions_m[i][1], x0, x1, y0, y1,
                          heel_lo, heel_hi, toe_lo, toe_hi);
      }
      node->SetInsolePressures(kpa);
    } else {
      const InteractionForceModel& f = sim_->Interaction();
      std::array<double, 3> force{};
      if (f.Active() && static_cast<int>(f.Leg()) == c.slot) {
        force = {f.LocalForce().x(), f.LocalForce().y(), f.LocalForce().z()};
      }
      const double m = std::sqrt(force[0] * force[0] + force[1] * force[1] + force[2] * force[2]);
      node->SetCuffForce(force, m > 3276.7 ? hw::kCuffOverload : 0);
    }
  }
}

}  // namespace exo::app
