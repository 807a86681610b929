#include "core/learn/split_policy.h"

#include <exception>
#include <stdexcept>
#include <thread>

namespace exo {

SplitPolicy::SplitPolicy(const GaussianPolicy& policy, int threads) {
  if (threads < 1) {
    throw std::invalid_argument("SplitPolicy: threads = " + std::to_string(threads) +
                                ", expected >= 1");
  }
  parts_.assign(static_cast<std::size_t>(threads), policy);
}

template <typename Task>
void SplitPolicy::ForEachShare(const Task& task) {
  std::vector<std::thread> threads;
  std::vector<std::exception_ptr> errors(parts_.size());
  for (std::size_t k = 1; k < parts_.size(); ++k) {
    if (count_[k] == 0) continue;
    threads.emplace_back([&task, &errors, k] {
      try {
        task(k);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    });
  }
  try {
    task(0);
  } catch (...) {
    errors[0] = std::current_exception();
  }
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

void SplitPolicy::SetParameters(const Eigen::VectorXf& parameters) {
  for (GaussianPolicy& p : parts_) p.SetParameters(parameters);
}

const Eigen::MatrixXf& SplitPolicy::ForwardMean(const Eigen::MatrixXf& observations) {
  const Eigen::Index n = observations.cols();
  const auto shares = static_cast<Eigen::Index>(parts_.size());
  begin_.assign(parts_.size(), 0);
  count_.assign(parts_.size(), 0);
  for (Eigen::Index k = 0, begin = 0; k < shares; ++k) {
    const Eigen::Index count = n / shares + (k < n % shares ? 1 : 0);
    begin_[static_cast<std::size_t>(k)] = begin;
    count_[static_cast<std::size_t>(k)] = count;
    begin += count;
  }
  means_.resize(parts_.front().ActionSize(), n);
  ForEachShare([&](std::size_t k) {
    means_.middleCols(begin_[k], count_[k]) =
        parts_[k].ForwardMean(observations.middleCols(begin_[k], count_[k]));
  });
  return means_;
}

Eigen::VectorXf SplitPolicy::LogProbGradient(const Eigen::MatrixXf& actions,
                                             const Eigen::VectorXd& weights) {
  std::vector<Eigen::VectorXf> parts(parts_.size());
  ForEachShare([&](std::size_t k) {
    parts[k] = parts_[k].LogProbGradient(actions.middleCols(begin_[k], count_[k]),
                                         weights.segment(begin_[k], count_[k]));
  });
  Eigen::VectorXf sum = parts[0];
  for (std::size_t k = 1; k < parts.size(); ++k) {
    if (count_[k] > 0) sum += parts[k];
  }
  return sum;
}

Eigen::VectorXf SplitPolicy::FisherVectorProduct(const Eigen::VectorXf& v) {
  std::vector<Eigen::VectorXf> parts(parts_.size());
  ForEachShare([&](std::size_t k) { parts[k] = parts_[k].FisherVectorProduct(v); });
  if (parts_.size() == 1) return parts[0];
  Eigen::Index n = 0;
  for (Eigen::Index c : count_) n += c;
  Eigen::VectorXf sum = Eigen::VectorXf::Zero(v.size());
  for (std::size_t k = 0; k < parts.size(); ++k) {
    if (count_[k] > 0) sum += (static_cast<float>(count_[k]) / static_cast<float>(n)) * parts[k];
  }
  return sum;
}

}  // namespace exo
