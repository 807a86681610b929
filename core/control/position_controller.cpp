#include "core/control/controller.h"
#include "core/control/observation.h"

namespace exo {

void ReferenceWearer::Compute(const ControlInput& in, JointTargets* targets) noexcept {
  targets->q = in.reference.q;
  targets->qd = in.reference.qd;
}

ControlStatus PositionController::Compute(const ControlInput& in, JointTargets* targets,
                                          uint32_t* flags) noexcept {
  ExoReferenceTargets(in.reference, targets);
  *flags = 0;
  return ControlStatus::kOk;
}

}  // namespace exo
