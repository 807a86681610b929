#include "core/control/controller.h"

namespace exo {

void ReferenceWearer::Compute(const ControlInput& in, JointTargets* targets) noexcept {
  targets->q = in.reference.q;
  targets->qd = in.reference.qd;
}

ControlStatus PositionController::Compute(const ControlInput& in, JointTargets* targets,
                                          uint32_t* flags) noexcept {
  for (std::size_t j : kExoJointIndex) {
    targets->q[j] = in.reference.q[j];
    targets->qd[j] = in.reference.qd[j];
  }
  *flags = 0;
  return ControlStatus::kOk;
}

}  // namespace exo
