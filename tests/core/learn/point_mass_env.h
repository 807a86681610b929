#pragma once
// A 2-D point mass in inline MJCF (loaded through MuJoCo's virtual file system): the small
// problem the TRPO tests learn. Reward 1 − ½|p|² per step; leaving |p| < 1.5 m terminates;
// 50 steps (2 s) truncate.

#include <mujoco/mujoco.h>

#include <cstring>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include "core/sim/environment.h"

namespace exo::test {

inline constexpr char kPointMassXml[] = R"(
<mujoco model="point_mass">
  <option timestep="0.02" gravity="0 0 0"/>
  <worldbody>
    <body name="mass">
      <joint name="x" type="slide" axis="1 0 0" damping="0.5"/>
      <joint name="y" type="slide" axis="0 1 0" damping="0.5"/>
      <geom type="sphere" size="0.05" mass="1" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <actuator>
    <motor joint="x" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="y" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>)";

class PointMassEnvironment final : public Environment {
 public:
  static constexpr int kFrameSkip = 2;
  static constexpr int kEpisodeSteps = 50;

  PointMassEnvironment() {
    // MuJoCo 2.2.2 has no load-from-string: put the XML into a VFS file (mjVFS is ~2 MB)
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const int size = static_cast<int>(std::strlen(kPointMassXml));
    if (mj_makeEmptyFileVFS(vfs.get(), "point_mass.xml", size) != 0) {
      throw std::runtime_error("point mass: cannot create VFS file");
    }
    const int file = mj_findFileVFS(vfs.get(), "point_mass.xml");
    std::memcpy(vfs->filedata[file], kPointMassXml, static_cast<std::size_t>(size));
    char error[1000] = "";
    model_.reset(mj_loadXML("point_mass.xml", vfs.get(), error, sizeof error));
    mj_deleteVFS(vfs.get());
    if (!model_) {
      throw std::runtime_error(std::string("point mass MJCF: ") + error);
    }
    data_.reset(mj_makeData(model_.get()));
  }

  std::size_t ObservationSize() const override { return 4; }
  std::size_t ActionSize() const override { return 2; }

  void Reset(uint64_t seed, float* observation) override {
    mj_resetData(model_.get(), data_.get());
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    data_->qpos[0] = uniform(rng);
    data_->qpos[1] = uniform(rng);
    mj_forward(model_.get(), data_.get());
    steps_ = 0;
    Observe(observation);
  }

  StepResult Step(const float* action, float* observation) override {
    data_->ctrl[0] = action[0];
    data_->ctrl[1] = action[1];
    for (int i = 0; i < kFrameSkip; ++i) {
      mj_step(model_.get(), data_.get());
    }
    ++steps_;
    Observe(observation);
    const double r2 = data_->qpos[0] * data_->qpos[0] + data_->qpos[1] * data_->qpos[1];
    StepResult result;
    result.reward = 1.0 - 0.5 * r2;
    result.terminated = r2 > 1.5 * 1.5;
    result.truncated = steps_ >= kEpisodeSteps;
    return result;
  }

 private:
  void Observe(float* observation) const {
    observation[0] = static_cast<float>(data_->qpos[0]);
    observation[1] = static_cast<float>(data_->qpos[1]);
    observation[2] = static_cast<float>(data_->qvel[0]);
    observation[3] = static_cast<float>(data_->qvel[1]);
  }

  struct ModelDeleter {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
  };
  struct DataDeleter {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };
  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
  int steps_ = 0;
};

}  // namespace exo::test
