#include "core/learn/trpo_trainer.h"

#include <time.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <future>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include "core/learn/gae.h"
#include "core/learn/rollout.h"
#include "core/learn/seed.h"
#include "core/learn/trpo_update.h"

namespace exo {
namespace {

// wall and process CPU time at one instant, for the iteration's profile
struct Clock {
  double wall = 0, cpu = 0;
  static Clock Now() {
    timespec cpu{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpu);
    return {std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(),
            static_cast<double>(cpu.tv_sec) + 1e-9 * static_cast<double>(cpu.tv_nsec)};
  }
};

}  // namespace

TrpoTrainer::TrpoTrainer(const TrpoConfig& config, EnvironmentFactory factory)
    : config_(config), factory_(std::move(factory)) {
  config_.Validate();
  for (int w = 0; w < config_.workers; ++w) {
    std::unique_ptr<Environment> env = factory_ ? factory_(w) : nullptr;
    if (!env) {
      throw std::invalid_argument(
          "TrpoTrainer: the environment factory returned no environment "
          "for worker " +
          std::to_string(w));
    }
    const auto obs = static_cast<int>(env->ObservationSize());
    const auto act = static_cast<int>(env->ActionSize());
    if (w == 0) {
      observation_size_ = obs;
      action_size_ = act;
    } else if (obs != observation_size_ || act != action_size_) {
      throw std::invalid_argument(
          "TrpoTrainer: worker " + std::to_string(w) + "'s environment has " + std::to_string(obs) +
          " observations / " + std::to_string(act) + " actions, worker 0's " +
          std::to_string(observation_size_) + " / " + std::to_string(action_size_));
    }
    environments_.push_back(std::move(env));
  }
  if (observation_size_ <= 0 || action_size_ <= 0) {
    throw std::invalid_argument("TrpoTrainer: environment has " +
                                std::to_string(observation_size_) + " observations and " +
                                std::to_string(action_size_) + " actions, expected > 0");
  }
  std::mt19937_64 rng(
      DeriveSeed({config_.seed, 0, static_cast<uint64_t>(RandomStream::kInitialization), 0}));
  GaussianPolicy::Options policy_options;
  policy_options.hidden = config_.policy_hidden;
  policy_options.hidden_activation = config_.hidden_activation;
  policy_options.initial_log_std = config_.initial_log_std;
  policy_ = GaussianPolicy(observation_size_, action_size_, policy_options, rng);
  ResetValueNetwork();
  normalizer_ = RunningNormalizer(observation_size_, config_.observation_clip);
}

TrpoTrainer::~TrpoTrainer() = default;

void TrpoTrainer::FinishValueFit() const {
  if (value_fit_.valid()) finished_fit_ = value_fit_.get();
}

void TrpoTrainer::ResetValueNetwork() {
  FinishValueFit();
  std::mt19937_64 rng(
      DeriveSeed({config_.seed, 0, static_cast<uint64_t>(RandomStream::kInitialization), 1}));
  value_ = ValueNetwork(observation_size_, {config_.value_hidden, config_.hidden_activation}, rng);
  Adam::Options adam_options;
  adam_options.learning_rate = static_cast<float>(config_.value_learning_rate);
  value_adam_ = Adam(value_.network().NumParameters(), adam_options);
}

IterationStats TrpoTrainer::Iterate() {
  const Clock start = Clock::Now();
  const auto it = static_cast<uint64_t>(iteration_);
  const int workers = config_.workers;

  std::vector<RolloutBatch> parts(static_cast<std::size_t>(workers));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(workers));
  {
    std::vector<std::thread> threads;
    for (int w = 0; w < workers; ++w) {
      RolloutSettings settings;
      settings.steps =
          config_.batch_steps / workers + (w + 1 == workers ? config_.batch_steps % workers : 0);
      settings.max_episode_steps = config_.max_episode_steps;
      settings.seed = DeriveSeed({config_.seed, it, static_cast<uint64_t>(RandomStream::kRollout),
                                  static_cast<uint64_t>(w)});
      const auto k = static_cast<std::size_t>(w);
      threads.emplace_back([this, settings, k, &parts, &errors] {
        try {
          parts[k] = CollectRollout(*environments_[k], policy_, normalizer_, settings);
        } catch (...) {
          errors[k] = std::current_exception();
        }
      });
    }
    for (std::thread& t : threads) {
      t.join();
    }
  }
  for (const std::exception_ptr& e : errors) {
    if (e) {
      std::rethrow_exception(e);
    }
  }
  const Clock rolled_out = Clock::Now();
  FinishValueFit();  // the previous batch's
  const std::optional<ValueFitResult> fitted = std::exchange(finished_fit_, std::nullopt);
  RolloutBatch batch = ConcatenateRollouts(parts);
  parts.clear();
  const Eigen::Index n = batch.size();

  // advantages: GAE on the value network's predictions, bootstrapping truncated episodes
  const Eigen::VectorXd values = value_.Predict(batch.observations).cast<double>();
  Eigen::VectorXd bootstrap = Eigen::VectorXd::Zero(n);
  if (!batch.truncated_steps.empty()) {
    const Eigen::VectorXf v = value_.Predict(batch.bootstrap_observations);
    for (std::size_t k = 0; k < batch.truncated_steps.size(); ++k) {
      bootstrap[batch.truncated_steps[k]] = v[static_cast<Eigen::Index>(k)];
    }
  }
  const GaeResult gae =
      ComputeGae(batch.rewards, values, bootstrap, batch.ends, config_.gamma, config_.lambda);
  Eigen::VectorXd advantages = gae.advantages;
  if (config_.normalize_advantages && n > 1) {
    const double mean = advantages.mean();
    const double std = std::sqrt((advantages.array() - mean).square().mean());
    advantages = (advantages.array() - mean) / (std + 1e-8);
  }

  const Clock advantaged = Clock::Now();
  const PolicyStepResult step = TrpoPolicyStep(
      policy_, batch.observations, batch.actions, advantages, config_,
      DeriveSeed({config_.seed, it, static_cast<uint64_t>(RandomStream::kFvpSubsample)}));
  const Clock stepped = Clock::Now();
  // the value fit runs beside the next rollout, on its own copy of the batch
  value_fit_ = std::async(
      std::launch::async,
      [this, observations = std::move(batch.observations), returns = gae.returns,
       seed = DeriveSeed({config_.seed, it, static_cast<uint64_t>(RandomStream::kValueMinibatch)})] {
        const Clock start = Clock::Now();
        timespec cpu0{}, cpu1{};
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu0);
        ValueFitResult r;
        r.loss = FitValue(value_, value_adam_, observations, returns, config_.value_epochs,
                          config_.value_minibatch, seed);
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu1);
        r.seconds = Clock::Now().wall - start.wall;
        r.cpu_seconds = static_cast<double>(cpu1.tv_sec - cpu0.tv_sec) +
                        1e-9 * static_cast<double>(cpu1.tv_nsec - cpu0.tv_nsec);
        return r;
      });
  normalizer_.Merge(batch.raw_statistics);
  const Clock end = Clock::Now();
  ++iteration_;
  total_steps_ += n;

  IterationStats stats;
  stats.iteration = iteration_;
  stats.total_steps = total_steps_;
  stats.episodes_finished = static_cast<int>(batch.episode_returns.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double episodes = static_cast<double>(stats.episodes_finished);
  stats.mean_episode_return =
      stats.episodes_finished == 0
          ? nan
          : std::accumulate(batch.episode_returns.begin(), batch.episode_returns.end(), 0.0) /
                episodes;
  stats.mean_episode_length =
      stats.episodes_finished == 0
          ? nan
          : std::accumulate(batch.episode_lengths.begin(), batch.episode_lengths.end(), 0.0) /
                episodes;
  stats.kl = step.kl;
  stats.surrogate_improvement = step.surrogate_improvement;
  stats.step_accepted = step.accepted;
  stats.entropy = policy_.Entropy();
  stats.value_loss = fitted ? fitted->loss : nan;
  stats.value_fit_seconds = fitted ? fitted->seconds : 0;
  stats.value_fit_cpu_seconds = fitted ? fitted->cpu_seconds : 0;
  stats.rollout_seconds = rolled_out.wall - start.wall;
  stats.advantage_seconds = advantaged.wall - rolled_out.wall;
  stats.policy_step_seconds = end.wall - advantaged.wall;
  stats.rollout_cpu_seconds = rolled_out.cpu - start.cpu;
  stats.advantage_cpu_seconds = advantaged.cpu - rolled_out.cpu;
  stats.policy_step_cpu_seconds = stepped.cpu - advantaged.cpu;
  stats.seconds = end.wall - start.wall;
  stats.steps_per_second = static_cast<double>(n) / stats.seconds;
  return stats;
}

PolicyModel TrpoTrainer::MakePolicyModel(bool include_value) const {
  FinishValueFit();
  std::optional<ValueNetwork> value;
  if (include_value) {
    value = value_;
  }
  return PolicyModel(config_.observation_spec_version, policy_, normalizer_, std::move(value));
}

void TrpoTrainer::ExportPolicyModel(const std::string& path, bool include_value) const {
  MakePolicyModel(include_value).Save(path);
}

void TrpoTrainer::CheckSizes(int observation_size, int action_size, const std::string& what) const {
  if (observation_size != observation_size_ || action_size != action_size_) {
    throw std::invalid_argument(what + " has " + std::to_string(observation_size) +
                                " observations / " + std::to_string(action_size) +
                                " actions, the environment " + std::to_string(observation_size_) +
                                " / " + std::to_string(action_size_));
  }
}

void TrpoTrainer::InitializeFrom(const PolicyModel& previous_stage, ValueInit value) {
  FinishValueFit();
  CheckSizes(previous_stage.ObservationSize(), previous_stage.ActionSize(),
             "TrpoTrainer::InitializeFrom: the previous stage's model");
  policy_ = previous_stage.policy();
  normalizer_ = previous_stage.normalizer();
  ResetValueNetwork();
  if (value == ValueInit::kKeep && previous_stage.value()) {
    value_ = *previous_stage.value();
    value_adam_ = Adam(value_.network().NumParameters(), value_adam_.options());
  }
  iteration_ = 0;
  total_steps_ = 0;
}

}  // namespace exo
