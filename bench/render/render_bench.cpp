// Offscreen rendering throughput (OSMesa, software GL), 640x480 RGB read back, rows flipped.
// Figure to reach: >= 20 frames/s with shadows and reflections off (the UI's live view at
// 25-30 Hz may skip frames; recording a session video at 20 fps must not fall behind); the
// "on" variant is informative (DESIGN.md: ~6 frames/s here).
//
// Model: $EXO_BENCH_MODEL (an MJCF path, e.g. resources/model/exo_human.xml, camera tracking
// its "pelvis" body, or its first body if it has none) or an inline humanoid-ish scene.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/render/offscreen_renderer.h"

namespace {

// capsule limbs on a free-floating pelvis, a reflective checker floor, two lights
constexpr char kHumanoidish[] = R"(
<mujoco model="bench_humanoidish">
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1=".2 .3 .4" rgb2=".1 .15 .2"
             width="512" height="512"/>
    <material name="floor" texture="grid" texrepeat="8 8" reflectance="0.2"/>
  </asset>
  <worldbody>
    <light pos="0 0 4" dir="0 0 -1" directional="true" castshadow="true"/>
    <light pos="2 -2 3" dir="-1 1 -1.5" castshadow="true"/>
    <geom name="floor" type="plane" size="10 10 0.1" material="floor"/>
    <body name="pelvis" pos="0 0 1.0">
      <freejoint/>
      <geom type="capsule" fromto="0 -0.09 0 0 0.09 0" size="0.09" rgba=".85 .7 .6 1"/>
      <body name="torso" pos="0 0 0.1">
        <joint name="chest_y" axis="0 1 0"/>
        <geom type="capsule" fromto="0 0 0 0 0 0.4" size="0.11" rgba=".85 .7 .6 1"/>
        <geom type="sphere" pos="0 0 0.6" size="0.1" rgba=".85 .7 .6 1"/>
        <body pos="0 -0.2 0.38">
          <joint axis="0 1 0"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.28" size="0.045" rgba=".85 .7 .6 1"/>
          <body pos="0 0 -0.28"><joint axis="0 1 0"/>
            <geom type="capsule" fromto="0 0 0 0 0 -0.25" size="0.04" rgba=".85 .7 .6 1"/></body>
        </body>
        <body pos="0 0.2 0.38">
          <joint axis="0 1 0"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.28" size="0.045" rgba=".85 .7 .6 1"/>
          <body pos="0 0 -0.28"><joint axis="0 1 0"/>
            <geom type="capsule" fromto="0 0 0 0 0 -0.25" size="0.04" rgba=".85 .7 .6 1"/></body>
        </body>
      </body>
      <body pos="0 -0.09 -0.05">
        <joint name="right_hip_y" axis="0 1 0"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.42" size="0.06" rgba=".85 .7 .6 1"/>
        <geom type="box" pos="0 -0.07 -0.2" size="0.02 0.01 0.15" rgba=".2 .3 .45 1"/>
        <body pos="0 0 -0.42">
          <joint name="right_knee_y" axis="0 1 0"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.4" size="0.05" rgba=".85 .7 .6 1"/>
          <geom type="box" pos="0.05 0 -0.44" size="0.1 0.045 0.025" rgba=".25 .25 .3 1"/>
        </body>
      </body>
      <body pos="0 0.09 -0.05">
        <joint name="left_hip_y" axis="0 1 0"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.42" size="0.06" rgba=".85 .7 .6 1"/>
        <geom type="box" pos="0 0.07 -0.2" size="0.02 0.01 0.15" rgba=".2 .3 .45 1"/>
        <body pos="0 0 -0.42">
          <joint name="left_knee_y" axis="0 1 0"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.4" size="0.05" rgba=".85 .7 .6 1"/>
          <geom type="box" pos="0.05 0 -0.44" size="0.1 0.045 0.025" rgba=".25 .25 .3 1"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>)";

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;

ModelPtr LoadBenchModel() {
  char error[1000] = "";
  if (const char* path = std::getenv("EXO_BENCH_MODEL"); path && *path) {
    ModelPtr m(mj_loadXML(path, nullptr, error, sizeof(error)));
    if (!m) {
      throw std::runtime_error(std::string("EXO_BENCH_MODEL ") + path + ": " + error);
    }
    return m;
  }
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  mj_makeEmptyFileVFS(vfs.get(), "bench.xml", static_cast<int>(sizeof(kHumanoidish) - 1));
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), "bench.xml")], kHumanoidish,
              sizeof(kHumanoidish) - 1);
  ModelPtr m(mj_loadXML("bench.xml", vfs.get(), error, sizeof(error)));
  mj_deleteVFS(vfs.get());
  if (!m) {
    throw std::runtime_error(std::string("inline bench model: ") + error);
  }
  return m;
}

void BM_Render(benchmark::State& state) {
  const bool effects = state.range(0) != 0;
  const int samples = static_cast<int>(state.range(1));
  ModelPtr model = LoadBenchModel();
  exo::RenderOptions options;
  options.shadows = effects;
  options.reflections = effects;
  options.multisamples = samples;
  if (mj_name2id(model.get(), mjOBJ_BODY, "pelvis") < 0) {
    const char* first = model->nbody > 1 ? mj_id2name(model.get(), mjOBJ_BODY, 1) : nullptr;
    options.track_body = first ? first : "";
  }
  exo::OffscreenRenderer renderer(model.get(), 640, 480, options);
  // a walking-like pose sequence so that every frame differs
  std::vector<double> qpos(model->qpos0, model->qpos0 + model->nq);
  int frame = 0;
  for (auto _ : state) {
    const double t = frame++ / 30.0;
    for (int j = 7; j < model->nq; ++j) {
      qpos[j] = model->qpos0[j] + 0.3 * std::sin(6 * t + j);
    }
    if (model->nq >= 7 && model->jnt_type[0] == mjJNT_FREE) {
      qpos[0] = model->qpos0[0] + 1.2 * t;
    }
    benchmark::DoNotOptimize(renderer.RenderFromQpos(qpos.data()).data());
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

// args: shadows+reflections (0/1), multisamples
BENCHMARK(BM_Render)
    ->ArgNames({"effects", "msaa"})
    ->Args({0, 0})
    ->Args({0, 4})
    ->Args({1, 0})
    ->Args({1, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(3.0);

BENCHMARK_MAIN();
