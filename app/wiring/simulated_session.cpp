#include "app/wiring/simulated_session.h"

#include <chrono>
#include <cmath>

#include "app/wiring/frame_writer.h"
#include "app/wiring/sample_buffer.h"
#include "core/sim/sim_backend.h"

namespace exo::app {

SimulatedSessionResult RunSimulatedSession(const SimulatedSessionOptions& o,
                                           std::shared_ptr<const ReferenceGait> gait) {
  o.sim.Validate();
  o.session.Validate();
  ControllerSet controllers = MakeControllers(o.controller, o.model_path, o.wearer, o.yield_on_overload, o.trajectory);
  auto sim = std::make_unique<ExoSimulation>(o.sim, gait);
  if (o.protocol) sim->SetProtocol(*o.protocol, o.seed);
  SimBackend backend(std::move(sim), o.session.start_phase);

  const double duration = o.session.duration_s > 0
                              ? o.session.duration_s
                              : o.session.gait_cycles * gait->CycleDuration();
  const double rate = 1.0 / backend.ControlPeriod();
  MetricsAccumulator metrics(MetricsAccumulator::CapacityFor(duration, rate), o.metrics);
  std::vector<SampleSink*> sinks = o.sinks;
  std::unique_ptr<SampleBuffer> buffer;
  if (o.keep_samples) {
    buffer = std::make_unique<SampleBuffer>(MetricsAccumulator::CapacityFor(duration, rate));
    sinks.push_back(buffer.get());
  }
  std::unique_ptr<FrameWriter> frames;
  if (o.frames_dir) {
    frames = std::make_unique<FrameWriter>(backend.Simulation(), *o.frames_dir, o.frame_every);
    sinks.push_back(frames.get());
  }
  SessionRunner runner(o.session, backend, *controllers.wearer, *controllers.controller, gait,
                       sinks, &metrics);
  const auto t0 = std::chrono::steady_clock::now();
  SimulatedSessionResult r;
  r.outcome = runner.Run();
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.metrics = metrics.Finish();
  r.seconds_simulated = backend.Simulation().Time();
  r.fell = backend.Simulation().Fallen();
  r.touchdowns = backend.Simulation().Touchdowns();
  if (buffer) r.samples = std::move(buffer->Samples());
  if (frames) {
    if (!frames->Error().empty()) throw std::runtime_error("writing frames: " + frames->Error());
    r.frames = frames->Frames();
  }
  return r;
}

}  // namespace exo::app
