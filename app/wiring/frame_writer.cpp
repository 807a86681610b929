#include "app/wiring/frame_writer.h"

#include <cstdio>
#include <filesystem>

#include "core/render/png_writer.h"

namespace exo::app {

FrameWriter::FrameWriter(const ExoSimulation& sim, std::string dir, int every)
    : sim_(sim), dir_(std::move(dir)), every_(std::max(1, every)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("cannot create frames directory '" + dir_ + "': " + ec.message());
  renderer_ = std::make_unique<OffscreenRenderer>(sim.Model(), 640, 480);
  renderer_->TrackBody("pelvis");
}

bool FrameWriter::PushSample(const Sample&) noexcept {
  if (count_++ % every_ != 0 || !error_.empty()) return true;
  try {
    const auto& rgb = renderer_->RenderFromQpos(sim_.Data()->qpos);
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%05zu.png", frames_.size());
    const std::string path = dir_ + "/" + name;
    WritePng(path, rgb, renderer_->width(), renderer_->height());
    frames_.push_back(path);
  } catch (const std::exception& e) {
    error_ = e.what();
  }
  return true;
}

}  // namespace exo::app
