#pragma once
// Where the programs find their data: resources/ (MJCF model, reference gait, protocols, CAN
// configurations) and models/ (the trained networks), installed or in the source tree.

#include <string>

namespace exo {

/// The folder of the running executable (from /proc/self/exe), "" if it cannot be read.
/// Any thread.
std::string ExecutableDir();

/// The resources folder, the first of: the environment variable EXO_RESOURCE_DIR (if set and
/// not empty, taken as it is); <executable dir>/../share/exobalance/resources if that folder
/// exists (an installed program, cmake --install or the .deb); the source tree's resources/
/// (a program run from its build tree). No trailing slash. Any thread; never throws.
std::string ResourceDir();

/// The models folder, found the same way: EXO_MODELS_DIR, then
/// <executable dir>/../share/exobalance/models, then the source tree's models/. Any thread.
std::string ModelsDir();

}  // namespace exo
