#pragma once
// Writes PNG frames of a simulated session (the CLI's --frames). Batch mode only: it renders
// synchronously inside PushSample, which a real-time loop must not do.

#include <memory>
#include <string>
#include <vector>

#include "core/render/offscreen_renderer.h"
#include "core/session/sample_sink.h"
#include "core/sim/exo_simulation.h"

namespace exo::app {

/// Renders every `every`-th sample's state of `sim` to `dir`/frame_NNNNN.png, 640×480, camera
/// following the pelvis. Creates `dir`; throws std::runtime_error if it cannot.
class FrameWriter final : public SampleSink {
 public:
  FrameWriter(const ExoSimulation& sim, std::string dir, int every);
  bool PushSample(const Sample& s) noexcept override;
  bool PushEvent(const SessionEvent&) noexcept override { return true; }
  const std::vector<std::string>& Frames() const { return frames_; }
  /// The first error met while writing, empty if none.
  const std::string& Error() const { return error_; }

 private:
  const ExoSimulation& sim_;
  std::string dir_;
  int every_;
  long count_ = 0;
  std::unique_ptr<OffscreenRenderer> renderer_;
  std::vector<std::string> frames_;
  std::string error_;
};

}  // namespace exo::app
