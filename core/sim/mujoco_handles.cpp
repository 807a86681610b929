#include "core/sim/mujoco_handles.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

#include "core/install/data_dirs.h"

namespace exo {

MjModelPtr LoadModel(const std::string& path) {
  if (!std::filesystem::exists(path)) {
    throw std::runtime_error("model file '" + path + "' does not exist");
  }
  char error[1024] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (!m) throw std::runtime_error("cannot load model '" + path + "': " + error);
  return MjModelPtr(m);
}

MjModelPtr LoadModelFromString(const std::string& xml) {
  // MuJoCo 2.2.2 parses MJCF from files only; a unique temporary file stands in
  char name[] = "/tmp/exo-mjcf-XXXXXX.xml";
  const int fd = mkstemps(name, 4);
  if (fd < 0) throw std::runtime_error("cannot create a temporary MJCF file");
  close(fd);
  {
    std::ofstream out(name);
    out << xml;
  }
  try {
    MjModelPtr m = LoadModel(name);
    std::remove(name);
    return m;
  } catch (...) {
    std::remove(name);
    throw;
  }
}

MjDataPtr MakeData(const mjModel* m) {
  mjData* d = mj_makeData(m);
  if (!d) throw std::runtime_error("MuJoCo could not allocate mjData");
  return MjDataPtr(d);
}

std::string DefaultModelPath() { return ResourceDir() + "/model/exo_human.xml"; }
std::string DefaultLearnedGaitPath() {
  return ResourceDir() + "/gait/learned_exo_gait.json";
}
std::string DefaultGaitPath() {
  return ResourceDir() + "/gait/humanoid3d_walk.txt";
}

}  // namespace exo
