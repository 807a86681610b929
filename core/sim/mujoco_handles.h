#pragma once
// RAII for MuJoCo's C handles (DESIGN.md "Ownership").

#include <memory>
#include <string>

#include <mujoco/mujoco.h>

namespace exo {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
/// Owning mjModel pointer.
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
/// Owning mjData pointer.
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

/// Loads an MJCF file. Throws std::runtime_error with MuJoCo's message and the path.
MjModelPtr LoadModel(const std::string& path);
/// Parses MJCF text (tests' inline models) through a temporary file. Throws like LoadModel.
MjModelPtr LoadModelFromString(const std::string& xml);
/// New mjData for `m`. Throws std::runtime_error if MuJoCo cannot allocate it.
MjDataPtr MakeData(const mjModel* m);

/// Path of the human-exoskeleton MJCF shipped in resources/.
std::string DefaultModelPath();
/// Path of the reference walking clip shipped in resources/.
std::string DefaultGaitPath();
/// Path of position control's shipped learned gait (resources/gait/learned_exo_gait.json,
/// core/gait/exo_trajectory.h).
std::string DefaultLearnedGaitPath();

}  // namespace exo
