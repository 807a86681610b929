#include "core/gait/exo_trajectory.h"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace exo {
namespace {

constexpr std::size_t kMinBins = 8;
constexpr int kFormat = 1;

double Wrap(double phase) {
  const double w = phase - std::floor(phase);
  return w >= 1.0 ? 0.0 : w;
}

}  // namespace

ExoTrajectory::ExoTrajectory(std::vector<ExoJointValues> q, std::vector<ExoJointValues> qd,
                             std::string provenance)
    : q_(std::move(q)), qd_(std::move(qd)), provenance_(std::move(provenance)) {
  if (q_.size() < kMinBins || q_.size() != qd_.size()) {
    throw std::invalid_argument("exo trajectory: need at least " + std::to_string(kMinBins) +
                                " bins and as many velocities as angles (got " +
                                std::to_string(q_.size()) + " and " + std::to_string(qd_.size()) +
                                ")");
  }
  for (std::size_t k = 0; k < q_.size(); ++k) {
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      if (!std::isfinite(q_[k][e]) || !std::isfinite(qd_[k][e])) {
        throw std::invalid_argument("exo trajectory: bin " + std::to_string(k) + ", joint " +
                                    std::string(kExoJointKeys[e]) + " is not finite");
      }
    }
  }
}

void ExoTrajectory::At(double phase, ExoJointValues* q, ExoJointValues* qd) const noexcept {
  const double x = Wrap(phase) * static_cast<double>(q_.size());
  const auto k = static_cast<std::size_t>(x) % q_.size();
  const std::size_t next = (k + 1) % q_.size();
  const double a = x - std::floor(x);
  for (std::size_t e = 0; e < kExoJointCount; ++e) {
    (*q)[e] = (1 - a) * q_[k][e] + a * q_[next][e];
    (*qd)[e] = (1 - a) * qd_[k][e] + a * qd_[next][e];
  }
}

ExoTrajectory ExoTrajectory::Load(const std::string& path) {
  const std::string context = "learned gait '" + path + "'";
  std::ifstream in(path);
  if (!in) throw std::runtime_error(context + ": cannot open");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(context + ": not JSON: " + e.what());
  }
  try {
    if (j.at("format").get<int>() != kFormat) {
      throw std::runtime_error(context + ": format " + j.at("format").dump() + ", supported " +
                               std::to_string(kFormat));
    }
    const auto joints = j.at("joints").get<std::vector<std::string>>();
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      if (joints.size() != kExoJointCount || joints[e] != kExoJointKeys[e]) {
        throw std::runtime_error(context + ": \"joints\" must be the exo joints in ExoJoint order");
      }
    }
    auto q = j.at("q").get<std::vector<ExoJointValues>>();
    auto qd = j.at("qd").get<std::vector<ExoJointValues>>();
    return ExoTrajectory(std::move(q), std::move(qd), j.at("provenance").get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(context + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(context + ": " + e.what());
  }
}

void ExoTrajectory::Save(const std::string& path) const {
  nlohmann::json j;
  j["format"] = kFormat;
  j["provenance"] = provenance_;
  j["bins"] = q_.size();
  std::vector<std::string> joints(kExoJointKeys.begin(), kExoJointKeys.end());
  j["joints"] = joints;
  j["q"] = q_;
  j["qd"] = qd_;
  std::ofstream out(path);
  out << j.dump(1) << '\n';
  if (!out) throw std::runtime_error("learned gait '" + path + "': cannot write");
}

ExoTrajectoryBuilder::ExoTrajectoryBuilder(std::size_t bins)
    : q_sum_(bins, ExoJointValues{}), count_(bins, 0) {
  if (bins < kMinBins) {
    throw std::invalid_argument("exo trajectory: need at least " + std::to_string(kMinBins) +
                                " bins, got " + std::to_string(bins));
  }
}

void ExoTrajectoryBuilder::Add(double phase, const ExoJointValues& q) {
  const auto k = static_cast<std::size_t>(Wrap(phase) * static_cast<double>(count_.size())) %
                 count_.size();
  for (std::size_t e = 0; e < kExoJointCount; ++e) q_sum_[k][e] += q[e];
  ++count_[k];
}

std::size_t ExoTrajectoryBuilder::FewestSamples() const {
  std::size_t fewest = count_.front();
  for (std::size_t c : count_) fewest = std::min(fewest, c);
  return fewest;
}

ExoTrajectory ExoTrajectoryBuilder::Build(std::string provenance, double cycle_duration_s) const {
  const std::size_t n = count_.size();
  std::vector<ExoJointValues> mean(n), q(n), qd(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (count_[k] == 0) {
      throw std::runtime_error("exo trajectory: phase bin " + std::to_string(k) + " of " +
                               std::to_string(n) + " has no sample; walk longer");
    }
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      mean[k][e] = q_sum_[k][e] / static_cast<double>(count_[k]);
    }
  }
  const double dphase = 1.0 / static_cast<double>(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t prev = (k + n - 1) % n;
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      // bin means sit at bin centres; the trajectory's bin k is at its start
      q[k][e] = 0.5 * (mean[prev][e] + mean[k][e]);
      qd[k][e] = (mean[k][e] - mean[prev][e]) / dphase / cycle_duration_s;
    }
  }
  return ExoTrajectory(std::move(q), std::move(qd), std::move(provenance));
}

}  // namespace exo
