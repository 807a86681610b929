#pragma once
// Offscreen rendering of a MuJoCo model through OSMesa (software OpenGL), for session videos,
// report figures and the UI's live view (DESIGN.md "Threading": rendering).
//
// Thread rule: an OSMesa context is current in one thread only. An OffscreenRenderer belongs to
// the thread that constructed it: every member function that draws or changes the view, and the
// destructor, must be called from that thread (checked on every call; a call from another thread
// throws std::logic_error). The const getters only read plain members.
// The renderer never touches the simulation's mjData: it owns a private mjData and draws a copy
// of the pose (qpos), so a UI or recorder thread copies qpos under a short lock, releases the
// lock, and calls RenderFromQpos() — as MuJoCo's `simulate` does.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace exo {

/// What the renderer draws and how. Shadows and reflections dominate the cost of software
/// rendering (DESIGN.md: 640x480 from ~6 to ~27 frames/s when both are off).
struct RenderOptions {
  bool shadows = false;      ///< mjRND_SHADOW
  bool reflections = false;  ///< mjRND_REFLECTION (reflective materials, e.g. a floor)
  bool skybox = true;        ///< mjRND_SKYBOX
  /// Multisamples of the offscreen buffer (anti-aliasing); -1 keeps the model's
  /// visual/quality/offsamples (MuJoCo's default is 4). Each sample multiplies the fill cost.
  int multisamples = -1;
  int max_geoms = 2000;  ///< capacity of the abstract scene (mjv_makeScene)
  /// Body the camera follows (mjCAMERA_TRACKING on the body's subtree centre of mass). Empty: a
  /// free camera looking at the model's centre (m->stat.center).
  std::string track_body = "pelvis";
  double azimuth_deg = 90;     ///< 90: camera on the -y side looking +y, i.e. the sagittal view
  double elevation_deg = -15;  ///< negative: camera above the look-at point, looking down
  double distance_m = 3.0;     ///< camera distance from the look-at point
};

/// Renders a model into an RGB image in memory. Owns an OSMesa context, a private copy of the
/// model (with the offscreen buffer sized for the image), a private mjData, and MuJoCo's
/// abstract scene and GPU context. Not copyable, not movable: it is bound to its thread.
class OffscreenRenderer final {
 public:
  /// Creates the OSMesa context (RGBA, 24-bit depth, 8-bit stencil), makes it current in the
  /// calling thread, copies `model` (the caller's model is not modified and may be freed after
  /// construction) and builds MuJoCo's rendering context on an offscreen framebuffer of at least
  /// width x height pixels. Throws std::invalid_argument for a null model, a non-positive size
  /// or an unknown `options.track_body` (the message names the value), std::runtime_error when
  /// OSMesa or the offscreen framebuffer cannot be created.
  OffscreenRenderer(const mjModel* model, int width, int height, RenderOptions options = {});
  /// Frees the MuJoCo context, the scene and the OSMesa context. Owner thread only (a call from
  /// another thread is reported on stderr; the GL objects are then released from that thread).
  ~OffscreenRenderer();

  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;
  OffscreenRenderer(OffscreenRenderer&&) = delete;
  OffscreenRenderer& operator=(OffscreenRenderer&&) = delete;

  /// Renders the pose held by `data`: copies data->qpos, mocap_pos, mocap_quat and time into the
  /// private mjData (nothing else of `data` is read; `data` must belong to a model with the same
  /// nq and nmocap as the one given at construction). The caller makes sure no other thread
  /// writes those arrays during the call. Returns width*height*3 bytes, RGB, rows top-down; the
  /// reference stays valid until the next Render* call. Owner thread only. Throws
  /// std::runtime_error on an OpenGL error.
  const std::vector<uint8_t>& Render(const mjData* data);
  /// Renders the pose `qpos` (model->nq values, copied) with the mocap bodies at their model
  /// positions: the path for a UI thread holding a copied qpos. Same result and rules as Render().
  const std::vector<uint8_t>& RenderFromQpos(const double* qpos);

  /// Camera placement around the look-at point (degrees, metres). Owner thread only.
  void SetCameraView(double azimuth_deg, double elevation_deg, double distance_m);
  /// Follows the named body (empty: free camera at the model's centre). Throws
  /// std::invalid_argument naming the body if the model has none of that name. Owner thread only.
  void TrackBody(std::string_view body);
  /// Switches shadows and reflections on or off. Owner thread only.
  void SetEffects(bool shadows, bool reflections);

  int width() const { return width_; }
  int height() const { return height_; }
  /// The last rendered image (see Render()).
  const std::vector<uint8_t>& rgb() const { return rgb_; }
  /// The renderer's private copy of the model (offscreen size adjusted).
  const mjModel* model() const;

 private:
  struct Gl;  // OSMesa + MuJoCo rendering handles, defined in the .cpp
  void CheckThread(const char* what) const;
  const std::vector<uint8_t>& Draw();

  int width_;
  int height_;
  RenderOptions options_;
  std::unique_ptr<Gl> gl_;
  std::vector<uint8_t> rgb_;
};

}  // namespace exo
