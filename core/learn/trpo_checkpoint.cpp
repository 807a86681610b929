// TrpoTrainer checkpoints: one versioned file (core/nn/binary_io.h envelope, magic "EXOTRPOC")
// with the config, counters, policy, value network, its Adam state and the normalizer.
// Format 2 adds the update's thread count and the run's settings (a JSON text the caller
// owns: the environment's options, so that --resume needs nothing else). Format 1 files load
// with one update thread and no settings, as they were trained.

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/learn/trpo_trainer.h"
#include "core/nn/binary_io.h"
#include "core/nn/model_file.h"
#include "core/nn/serialization.h"

namespace exo {
namespace {

constexpr std::string_view kMagic = "EXOTRPOC";
constexpr uint32_t kOldestFormatVersion = 1;
constexpr uint32_t kFormatVersion = 2;
constexpr std::string_view kKind = "TRPO checkpoint";
constexpr std::size_t kMaxSettingsLength = 1 << 20;

void WriteSizes(BinaryWriter& out, const std::vector<int>& sizes) {
  out.U32(static_cast<uint32_t>(sizes.size()));
  for (int s : sizes) {
    out.U32(static_cast<uint32_t>(s));
  }
}

std::vector<int> ReadSizes(BinaryReader& in) {
  const uint32_t n = in.U32();
  if (n > 64) {
    in.Fail("shape mismatch: " + std::to_string(n) + " hidden layers, at most 64");
  }
  std::vector<int> sizes;
  for (uint32_t i = 0; i < n; ++i) {
    sizes.push_back(static_cast<int>(in.U32()));
  }
  return sizes;
}

void WriteConfig(BinaryWriter& out, const TrpoConfig& c) {
  out.I64(c.batch_steps);
  out.F64(c.gamma);
  out.F64(c.lambda);
  out.F64(c.max_kl);
  out.I64(c.cg_iterations);
  out.F64(c.cg_damping);
  out.F64(c.fvp_fraction);
  out.I64(c.line_search_steps);
  out.U8(c.normalize_advantages ? 1 : 0);
  out.I64(c.value_epochs);
  out.F64(c.value_learning_rate);
  out.I64(c.value_minibatch);
  out.I64(c.workers);
  out.I64(c.max_episode_steps);
  out.U64(c.seed);
  out.F32(c.initial_log_std);
  WriteSizes(out, c.policy_hidden);
  WriteSizes(out, c.value_hidden);
  out.U32(static_cast<uint32_t>(c.hidden_activation));
  out.F32(c.observation_clip);
  out.U32(c.observation_spec_version);
  out.I64(c.update_threads);
}

TrpoConfig ReadConfig(BinaryReader& in, uint32_t format_version) {
  TrpoConfig c;
  c.batch_steps = static_cast<int>(in.I64());
  c.gamma = in.F64();
  c.lambda = in.F64();
  c.max_kl = in.F64();
  c.cg_iterations = static_cast<int>(in.I64());
  c.cg_damping = in.F64();
  c.fvp_fraction = in.F64();
  c.line_search_steps = static_cast<int>(in.I64());
  c.normalize_advantages = in.U8() != 0;
  c.value_epochs = static_cast<int>(in.I64());
  c.value_learning_rate = in.F64();
  c.value_minibatch = static_cast<int>(in.I64());
  c.workers = static_cast<int>(in.I64());
  c.max_episode_steps = static_cast<int>(in.I64());
  c.seed = in.U64();
  c.initial_log_std = in.F32();
  c.policy_hidden = ReadSizes(in);
  c.value_hidden = ReadSizes(in);
  const uint32_t activation = in.U32();
  if (!IsValidActivation(activation)) {
    in.Fail("unknown activation " + std::to_string(activation) + " in the config");
  }
  c.hidden_activation = static_cast<Activation>(activation);
  c.observation_clip = in.F32();
  c.observation_spec_version = in.U32();
  c.update_threads = format_version >= 2 ? static_cast<int>(in.I64()) : 1;
  try {
    c.Validate();
  } catch (const std::invalid_argument& e) {
    in.Fail(std::string("invalid config: ") + e.what());
  }
  return c;
}

}  // namespace

struct TrpoTrainer::CheckpointState {
  TrpoConfig config;
  int observation_size = 0;
  int action_size = 0;
  int iteration = 0;
  int64_t total_steps = 0;
  GaussianPolicy policy;
  ValueNetwork value;
  Adam value_adam;
  RunningNormalizer normalizer;
  std::string settings;
  double value_loss = std::numeric_limits<double>::quiet_NaN();  // of the last fit, not reported
};

void TrpoTrainer::SaveCheckpoint(const std::string& path) const {
  FinishValueFit();
  BinaryWriter out;
  WriteConfig(out, config_);
  out.U32(static_cast<uint32_t>(observation_size_));
  out.U32(static_cast<uint32_t>(action_size_));
  out.I64(iteration_);
  out.I64(total_steps_);
  WritePolicy(out, policy_);
  WriteMlp(out, value_.network());
  WriteAdam(out, value_adam_);
  WriteNormalizer(out, normalizer_);
  out.String(settings_);
  out.F64(finished_fit_ ? finished_fit_->loss : std::numeric_limits<double>::quiet_NaN());
  WriteEnvelopedFile(path, kMagic, kFormatVersion, out.bytes());
}

TrpoTrainer::CheckpointState TrpoTrainer::ReadCheckpoint(const std::string& path) {
  uint32_t version = 0;
  const std::string payload =
      ReadEnvelopedFile(path, kMagic, kOldestFormatVersion, kFormatVersion, kKind, &version);
  BinaryReader in(payload, FileContext(kKind, path));
  CheckpointState s;
  s.config = ReadConfig(in, version);
  s.observation_size = static_cast<int>(in.U32());
  s.action_size = static_cast<int>(in.U32());
  s.iteration = static_cast<int>(in.I64());
  s.total_steps = in.I64();
  if (s.iteration < 0 || s.total_steps < 0) {
    in.Fail("negative iteration " + std::to_string(s.iteration) + " or step count " +
            std::to_string(s.total_steps));
  }
  s.policy = ReadPolicy(in);
  Mlp value = ReadMlp(in);
  s.value_adam = ReadAdam(in);
  s.normalizer = ReadNormalizer(in);
  if (version >= 2) {
    s.settings = in.String(kMaxSettingsLength);
    s.value_loss = in.F64();
  }
  in.ExpectEnd();
  auto check = [&](const char* what, Eigen::Index found, Eigen::Index expected) {
    if (found != expected) {
      in.Fail(std::string("shape mismatch: ") + what + " is " + std::to_string(found) +
              ", expected " + std::to_string(expected));
    }
  };
  check("policy input size", s.policy.ObservationSize(), s.observation_size);
  check("policy output size", s.policy.ActionSize(), s.action_size);
  check("value network input size", value.InputSize(), s.observation_size);
  check("value network output size", value.OutputSize(), 1);
  check("value optimiser size", s.value_adam.size(), value.NumParameters());
  check("normalizer size", s.normalizer.size(), s.observation_size);
  s.value = ValueNetwork(std::move(value));
  return s;
}

std::string TrpoTrainer::CheckpointSettings(const std::string& path) {
  return ReadCheckpoint(path).settings;
}

std::unique_ptr<TrpoTrainer> TrpoTrainer::FromCheckpoint(const std::string& path,
                                                         EnvironmentFactory factory) {
  CheckpointState s = ReadCheckpoint(path);
  auto trainer = std::make_unique<TrpoTrainer>(s.config, std::move(factory));
  try {
    trainer->CheckSizes(s.observation_size, s.action_size, "the checkpoint");
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(FileContext(kKind, path) + ": shape mismatch: " + e.what());
  }
  trainer->iteration_ = s.iteration;
  trainer->total_steps_ = s.total_steps;
  trainer->policy_ = std::move(s.policy);
  trainer->value_ = std::move(s.value);
  trainer->value_adam_ = std::move(s.value_adam);
  trainer->normalizer_ = std::move(s.normalizer);
  trainer->settings_ = std::move(s.settings);
  if (!std::isnan(s.value_loss)) trainer->finished_fit_ = ValueFitResult{s.value_loss, 0, 0};
  return trainer;
}

int TrpoTrainer::InitializeFromCheckpoint(const std::string& path, ValueInit value) {
  FinishValueFit();
  CheckpointState s = ReadCheckpoint(path);
  const int extra = observation_size_ - s.observation_size;
  const bool upgrade = extra > 0 && s.action_size == action_size_ &&
                       s.config.observation_spec_version < config_.observation_spec_version;
  if (!upgrade) {
    CheckSizes(s.observation_size, s.action_size,
               "TrpoTrainer::InitializeFromCheckpoint: checkpoint '" + path + "'");
  }
  if (upgrade) {  // the widening a model file of an older appended spec gets on load
    const PolicyModel wide =
        PolicyModel(s.config.observation_spec_version, std::move(s.policy), std::move(s.normalizer),
                    std::move(s.value))
            .WithExtraObservations(extra, config_.observation_spec_version);
    s.policy = wide.policy();
    s.normalizer = wide.normalizer();
    s.value = *wide.value();
  }
  policy_ = std::move(s.policy);
  normalizer_ = std::move(s.normalizer);
  ResetValueNetwork();
  if (value == ValueInit::kKeep) {
    value_ = std::move(s.value);
    if (!upgrade) value_adam_ = std::move(s.value_adam);
  }
  iteration_ = 0;
  total_steps_ = 0;
  return s.observation_size;
}

}  // namespace exo
