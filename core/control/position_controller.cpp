#include "core/control/controller.h"
#include "core/control/observation.h"

namespace exo {

void ReferenceWearer::Compute(const ControlInput& in, JointTargets* targets) noexcept {
  targets->q = in.reference.q;
  targets->qd = in.reference.qd;
}

void ExoTrajectoryTargets(const ExoTrajectory* trajectory, const ControlInput& in,
                          JointTargets* targets) noexcept {
  if (trajectory == nullptr) {
    ExoReferenceTargets(in.reference, targets);
    return;
  }
  ExoJointValues q, qd;
  trajectory->At(in.phase, &q, &qd);
  for (std::size_t e = 0; e < kExoJointCount; ++e) {
    targets->q[kExoJointIndex[e]] = q[e];
    targets->qd[kExoJointIndex[e]] = qd[e];
  }
}

ControlStatus PositionController::Compute(const ControlInput& in, JointTargets* targets,
                                          uint32_t* flags) noexcept {
  ExoTrajectoryTargets(trajectory_.get(), in, targets);
  *flags = 0;
  return ControlStatus::kOk;
}

}  // namespace exo
