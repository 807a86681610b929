#include "core/learn/trpo_config.h"

#include <stdexcept>
#include <string>

namespace exo {
namespace {

template <typename T>
void Require(bool ok, const char* field, T value, const char* range) {
  if (!ok) {
    throw std::invalid_argument(std::string("TrpoConfig.") + field + " = " + std::to_string(value) +
                                ", expected " + range);
  }
}

}  // namespace

void TrpoConfig::Validate() const {
  Require(workers >= 1 && workers <= 64, "workers", workers, "1..64");
  Require(update_threads >= 1 && update_threads <= 64, "update_threads", update_threads, "1..64");
  Require(batch_steps >= workers, "batch_steps", batch_steps, ">= workers");
  Require(gamma > 0 && gamma <= 1, "gamma", gamma, "(0, 1]");
  Require(lambda >= 0 && lambda <= 1, "lambda", lambda, "[0, 1]");
  Require(max_kl > 0, "max_kl", max_kl, "> 0");
  Require(cg_iterations >= 1, "cg_iterations", cg_iterations, ">= 1");
  Require(cg_damping >= 0, "cg_damping", cg_damping, ">= 0");
  Require(fvp_fraction > 0 && fvp_fraction <= 1, "fvp_fraction", fvp_fraction, "(0, 1]");
  Require(line_search_steps >= 1, "line_search_steps", line_search_steps, ">= 1");
  Require(value_epochs >= 0, "value_epochs", value_epochs, ">= 0");
  Require(value_learning_rate > 0, "value_learning_rate", value_learning_rate, "> 0");
  Require(value_minibatch >= 1, "value_minibatch", value_minibatch, ">= 1");
  Require(max_episode_steps >= 0, "max_episode_steps", max_episode_steps, ">= 0");
  Require(observation_clip > 0, "observation_clip", observation_clip, "> 0");
  Require(initial_log_std > -20 && initial_log_std < 5, "initial_log_std", initial_log_std,
          "(-20, 5)");
  for (int h : policy_hidden) {
    Require(h >= 1, "policy_hidden[i]", h, ">= 1");
  }
  for (int h : value_hidden) {
    Require(h >= 1, "value_hidden[i]", h, ">= 1");
  }
}

}  // namespace exo
