#include "core/learn/rollout.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "core/learn/seed.h"

namespace exo {
namespace {

bool AllFinite(const Eigen::VectorXf& v) { return v.allFinite(); }

}  // namespace

RolloutBatch CollectRollout(Environment& env, const GaussianPolicy& policy,
                            const RunningNormalizer& normalizer, const RolloutSettings& settings) {
  const int obs_size = policy.ObservationSize();
  const int act_size = policy.ActionSize();
  const int steps = settings.steps;
  RolloutBatch batch;
  batch.observations.resize(obs_size, steps);
  batch.actions.resize(act_size, steps);
  batch.rewards.reserve(static_cast<std::size_t>(steps));
  batch.ends.reserve(static_cast<std::size_t>(steps));
  batch.raw_statistics = RunningNormalizer(obs_size, normalizer.clip());
  std::vector<float> bootstrap;  // normalised next observations of truncated steps

  std::mt19937_64 rng(DeriveSeed({settings.seed, 0}));
  Mlp::Workspace workspace = policy.MakeWorkspace();
  Eigen::VectorXf raw(obs_size);
  Eigen::VectorXf next_raw(obs_size);
  Eigen::VectorXf normalized(obs_size);
  Eigen::VectorXf action(act_size);
  uint64_t episode = 0;
  double episode_return = 0;
  int episode_length = 0;
  env.Reset(DeriveSeed({settings.seed, 1, episode}), raw.data());

  for (int t = 0; t < steps; ++t) {
    if (!AllFinite(raw)) {
      throw std::runtime_error("CollectRollout: non-finite observation at step " +
                               std::to_string(t) + " of episode " + std::to_string(episode));
    }
    normalizer.Normalize(raw.data(), normalized.data());
    batch.raw_statistics.Update(raw.data());
    policy.Sample(normalized, rng, workspace, action);
    batch.observations.col(t) = normalized;
    batch.actions.col(t) = action;

    const StepResult result = env.Step(action.data(), next_raw.data());
    if (!std::isfinite(result.reward)) {
      throw std::runtime_error("CollectRollout: non-finite reward at step " + std::to_string(t));
    }
    episode_return += result.reward;
    ++episode_length;
    StepEnd end = StepEnd::kNone;
    if (result.terminated) {
      end = StepEnd::kTerminated;
    } else if (result.truncated ||
               (settings.max_episode_steps > 0 && episode_length >= settings.max_episode_steps)) {
      end = StepEnd::kTruncated;
    }
    const bool episode_finished = end != StepEnd::kNone;
    if (!episode_finished && t + 1 == steps) {
      end = StepEnd::kTruncated;  // cut by the batch: bootstraps, but is no finished episode
    }
    batch.rewards.push_back(result.reward);
    batch.ends.push_back(end);
    if (end == StepEnd::kTruncated) {
      batch.truncated_steps.push_back(t);
      const auto k = bootstrap.size();
      bootstrap.resize(k + static_cast<std::size_t>(obs_size));
      normalizer.Normalize(next_raw.data(), bootstrap.data() + k);
    }
    if (episode_finished) {
      batch.episode_returns.push_back(episode_return);
      batch.episode_lengths.push_back(episode_length);
      episode_return = 0;
      episode_length = 0;
      ++episode;
      if (t + 1 < steps) {
        env.Reset(DeriveSeed({settings.seed, 1, episode}), next_raw.data());
      }
    }
    std::swap(raw, next_raw);
  }
  batch.bootstrap_observations = Eigen::Map<const Eigen::MatrixXf>(
      bootstrap.data(), obs_size, static_cast<Eigen::Index>(batch.truncated_steps.size()));
  return batch;
}

RolloutBatch ConcatenateRollouts(const std::vector<RolloutBatch>& parts) {
  if (parts.empty()) {
    throw std::invalid_argument("ConcatenateRollouts: no parts");
  }
  Eigen::Index steps = 0;
  Eigen::Index truncated = 0;
  for (const RolloutBatch& p : parts) {
    steps += p.size();
    truncated += static_cast<Eigen::Index>(p.truncated_steps.size());
  }
  RolloutBatch out;
  out.observations.resize(parts[0].observations.rows(), steps);
  out.actions.resize(parts[0].actions.rows(), steps);
  out.bootstrap_observations.resize(parts[0].observations.rows(), truncated);
  out.raw_statistics =
      RunningNormalizer(parts[0].raw_statistics.size(), parts[0].raw_statistics.clip());
  Eigen::Index offset = 0;
  Eigen::Index bootstrap_offset = 0;
  for (const RolloutBatch& p : parts) {
    out.observations.middleCols(offset, p.size()) = p.observations;
    out.actions.middleCols(offset, p.size()) = p.actions;
    out.rewards.insert(out.rewards.end(), p.rewards.begin(), p.rewards.end());
    out.ends.insert(out.ends.end(), p.ends.begin(), p.ends.end());
    for (Eigen::Index i : p.truncated_steps) {
      out.truncated_steps.push_back(offset + i);
    }
    out.bootstrap_observations.middleCols(bootstrap_offset, p.bootstrap_observations.cols()) =
        p.bootstrap_observations;
    out.episode_returns.insert(out.episode_returns.end(), p.episode_returns.begin(),
                               p.episode_returns.end());
    out.episode_lengths.insert(out.episode_lengths.end(), p.episode_lengths.begin(),
                               p.episode_lengths.end());
    out.raw_statistics.Merge(p.raw_statistics);
    offset += p.size();
    bootstrap_offset += p.bootstrap_observations.cols();
  }
  return out;
}

}  // namespace exo
