#include "core/render/offscreen_renderer.h"

#include "core/render/gl_proc_address.h"

#include <GL/osmesa.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>

namespace exo {
namespace {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

}  // namespace

// Declaration order is destruction order in reverse: the MuJoCo GL objects (scene, context) are
// freed in ~OffscreenRenderer while the OSMesa context is still current, then OSMesa goes.
struct OffscreenRenderer::Gl {
  std::thread::id owner = std::this_thread::get_id();
  OSMesaContext osmesa = nullptr;
  std::vector<unsigned char> window;  // OSMesa's default framebuffer (unused: we draw to the FBO)
  std::unique_ptr<mjModel, ModelDeleter> model;
  std::unique_ptr<mjData, DataDeleter> data;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  bool scene_made = false;
  bool context_made = false;
  int track_body = -1;  // -1: free camera

  void MakeCurrent(int width, int height) {
    if (OSMesaGetCurrentContext() != osmesa &&
        !OSMesaMakeCurrent(osmesa, window.data(), GL_UNSIGNED_BYTE, width, height)) {
      throw std::runtime_error("OffscreenRenderer: OSMesaMakeCurrent failed");
    }
  }
};

OffscreenRenderer::OffscreenRenderer(const mjModel* model, int width, int height,
                                     RenderOptions options)
    : width_(width), height_(height), options_(std::move(options)), gl_(std::make_unique<Gl>()) {
  if (!model) {
    throw std::invalid_argument("OffscreenRenderer: model is null");
  }
  if (width <= 0 || height <= 0 || width > 8192 || height > 8192) {
    throw std::invalid_argument("OffscreenRenderer: image size " + std::to_string(width) + "x" +
                                std::to_string(height) + " outside 1..8192");
  }
  Gl& g = *gl_;
  LinkOsMesaProcAddressInterposer();
  g.osmesa = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!g.osmesa) {
    throw std::runtime_error("OffscreenRenderer: OSMesaCreateContextExt(RGBA, 24, 8) failed");
  }
  // from here on a throw must release what was made: the destructor does not run, so undo here
  try {
    g.window.resize(static_cast<std::size_t>(width) * height * 4);
    g.MakeCurrent(width, height);

    // the offscreen framebuffer size comes from the model: the private copy gets one that fits
    g.model.reset(mj_copyModel(nullptr, model));
    if (!g.model) {
      throw std::runtime_error("OffscreenRenderer: mj_copyModel failed");
    }
    mjModel* m = g.model.get();
    m->vis.global.offwidth = std::max(m->vis.global.offwidth, width);
    m->vis.global.offheight = std::max(m->vis.global.offheight, height);
    if (options_.multisamples >= 0) {
      m->vis.quality.offsamples = options_.multisamples;
    }
    g.data.reset(mj_makeData(m));
    if (!g.data) {
      throw std::runtime_error("OffscreenRenderer: mj_makeData failed");
    }

    mjv_defaultScene(&g.scene);
    mjv_defaultCamera(&g.camera);
    mjv_defaultOption(&g.option);
    mjr_defaultContext(&g.context);
    mjv_makeScene(m, &g.scene, std::max(options_.max_geoms, 1));
    g.scene_made = true;
    mjr_makeContext(m, &g.context, mjFONTSCALE_100);
    g.context_made = true;
    mjr_setBuffer(mjFB_OFFSCREEN, &g.context);
    if (g.context.currentBuffer != mjFB_OFFSCREEN) {
      throw std::runtime_error(
          "OffscreenRenderer: the OpenGL context has no offscreen framebuffer");
    }
    SetEffects(options_.shadows, options_.reflections);
    g.scene.flags[mjRND_SKYBOX] = options_.skybox ? 1 : 0;
    TrackBody(options_.track_body);
    SetCameraView(options_.azimuth_deg, options_.elevation_deg, options_.distance_m);
    rgb_.assign(static_cast<std::size_t>(width) * height * 3, 0);
  } catch (...) {
    if (g.context_made) {
      mjr_freeContext(&g.context);
    }
    if (g.scene_made) {
      mjv_freeScene(&g.scene);
    }
    OSMesaDestroyContext(g.osmesa);
    throw;
  }
}

OffscreenRenderer::~OffscreenRenderer() {
  Gl& g = *gl_;
  if (std::this_thread::get_id() != g.owner) {
    std::fprintf(stderr,
                 "OffscreenRenderer: destroyed from a thread other than its owner; releasing the "
                 "OSMesa context from this thread\n");
  }
  if (OSMesaGetCurrentContext() != g.osmesa) {
    OSMesaMakeCurrent(g.osmesa, g.window.data(), GL_UNSIGNED_BYTE, width_, height_);
  }
  mjr_freeContext(&g.context);
  mjv_freeScene(&g.scene);
  OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
  OSMesaDestroyContext(g.osmesa);
}

const mjModel* OffscreenRenderer::model() const { return gl_->model.get(); }

void OffscreenRenderer::CheckThread(const char* what) const {
  if (std::this_thread::get_id() != gl_->owner) {
    throw std::logic_error(std::string("OffscreenRenderer::") + what +
                           " called from a thread other than the one that created the renderer "
                           "(its OSMesa context is current there only)");
  }
}

void OffscreenRenderer::SetCameraView(double azimuth_deg, double elevation_deg, double distance_m) {
  CheckThread("SetCameraView");
  gl_->camera.azimuth = azimuth_deg;
  gl_->camera.elevation = elevation_deg;
  gl_->camera.distance = distance_m;
}

void OffscreenRenderer::TrackBody(std::string_view body) {
  CheckThread("TrackBody");
  Gl& g = *gl_;
  const mjModel* m = g.model.get();
  if (body.empty()) {
    g.track_body = -1;
    g.camera.type = mjCAMERA_FREE;
    mju_copy3(g.camera.lookat, m->stat.center);
    return;
  }
  const std::string name(body);
  const int id = mj_name2id(m, mjOBJ_BODY, name.c_str());
  if (id < 0) {
    throw std::invalid_argument("OffscreenRenderer: track body '" + name +
                                "' not found in the model");
  }
  g.track_body = id;
  g.camera.type = mjCAMERA_TRACKING;
  g.camera.trackbodyid = id;
}

void OffscreenRenderer::SetEffects(bool shadows, bool reflections) {
  CheckThread("SetEffects");
  options_.shadows = shadows;
  options_.reflections = reflections;
  gl_->scene.flags[mjRND_SHADOW] = shadows ? 1 : 0;
  gl_->scene.flags[mjRND_REFLECTION] = reflections ? 1 : 0;
}

const std::vector<uint8_t>& OffscreenRenderer::Render(const mjData* data) {
  CheckThread("Render");
  const mjModel* m = gl_->model.get();
  mjData* d = gl_->data.get();
  d->time = data->time;
  mju_copy(d->qpos, data->qpos, m->nq);
  mju_copy(d->mocap_pos, data->mocap_pos, 3 * m->nmocap);
  mju_copy(d->mocap_quat, data->mocap_quat, 4 * m->nmocap);
  return Draw();
}

const std::vector<uint8_t>& OffscreenRenderer::RenderFromQpos(const double* qpos) {
  CheckThread("RenderFromQpos");
  const mjModel* m = gl_->model.get();
  mjData* d = gl_->data.get();
  mju_copy(d->qpos, qpos, m->nq);
  // mocap bodies at their model pose (body_pos/quat of each mocap body)
  for (int b = 0; b < m->nbody; ++b) {
    const int id = m->body_mocapid[b];
    if (id >= 0) {
      mju_copy3(d->mocap_pos + 3 * id, m->body_pos + 3 * b);
      mju_copy4(d->mocap_quat + 4 * id, m->body_quat + 4 * b);
    }
  }
  return Draw();
}

const std::vector<uint8_t>& OffscreenRenderer::Draw() {
  Gl& g = *gl_;
  const mjModel* m = g.model.get();
  mjData* d = g.data.get();
  // positions of bodies, geoms, cameras and lights; subtree_com for the tracking camera
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_camlight(m, d);
  // MuJoCo's tracking camera eases its look-at 20 % per frame towards the body; snapping it makes
  // a frame a function of the pose alone, whatever the frame rate or the previous frame
  if (g.track_body >= 0) {
    mju_copy3(g.camera.lookat, d->subtree_com + 3 * g.track_body);
  }

  g.MakeCurrent(width_, height_);  // another renderer may have been current in this thread
  mjr_setBuffer(mjFB_OFFSCREEN, &g.context);
  mjv_updateScene(m, d, &g.option, nullptr, &g.camera, mjCAT_ALL, &g.scene);
  const mjrRect viewport{0, 0, width_, height_};
  mjr_render(viewport, &g.scene, &g.context);
  mjr_readPixels(rgb_.data(), nullptr, viewport, &g.context);
  if (const int error = mjr_getError()) {
    throw std::runtime_error("OffscreenRenderer: OpenGL error " + std::to_string(error));
  }
  // OpenGL reads bottom-up; images are stored top-down
  const std::size_t row = static_cast<std::size_t>(width_) * 3;
  for (int top = 0, bottom = height_ - 1; top < bottom; ++top, --bottom) {
    std::swap_ranges(rgb_.begin() + top * row, rgb_.begin() + (top + 1) * row,
                     rgb_.begin() + bottom * row);
  }
  return rgb_;
}

}  // namespace exo
