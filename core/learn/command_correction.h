#pragma once
// The abnormal command corrector's offline part (paper §4): the PSO sample generation optimiser
// over §4.1's box Ω between the BDMG command X and the reference's extreme point Y, scored by
// the recognizer's networks, and the supervised corrector (Table 7: 256/512/128 -> 4, L1 loss,
// Adam, batch 128) trained on its results.
//
// Objective (§4.1): f_z = 0.5 R_b + 0.5 R_s with
//   R_b = P(balanced at the next step | M_B, Z)      (softmax of the balance network)
//   R_s = r_s(f_Z, f_max of the loaded segment)      (§2.2's compliance reward)
// maximised by PSO (Table 6) until f_z ≥ 0.95 or 200 iterations. f_Z is, by ComplianceObjective:
//   kStrapModel (the default): §5.2's strap force with the loaded joint at Z
//               (StrapForceAtCommand: the wearer's aim from the measured force);
//   kNetwork:   the compliance network's predicted next-step force f̂(M_S, Z), the paper's
//               "prediction network as the objective function".
// Decision (docs/decisions/command-corrector.md): the next-step prediction cannot tell Ω's
// corners apart. Within one 20 ms step a position command hardly moves the strap (the network's
// accuracy is below persistence's), so f̂ is about the force now wherever Z lies, and the PSO
// followed R_b alone.
// The strap force at Z measures where the command leads the segment, from M_S alone
// (models/corrector/MODEL_CARD.md has both objectives' results).
// The corrector predicts, per joint, the share of the way from X to Y at which the PSO's Z lies
// (0 = X, the identity correction, 1 = Y; Kind::kCorrector, clamped to [0, 1] at run time).
// Decision: not Z − X, because the PSO's Z for a loaded thigh is often Y's end of Ω and Y − X
// changes sign with the swing (docs/decisions/command-corrector.md).

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/control/supervised_model.h"
#include "core/learn/process_sample.h"
#include "core/learn/pso.h"
#include "core/learn/supervised_training.h"

namespace exo {

/// f_z and its terms for one command.
struct CommandScore {
  double objective = 0;  ///< 0.5 R_b + 0.5 R_s
  double r_b = 0;
  double r_s = 0;
};

/// Where R_s's force comes from (file comment).
enum class ComplianceObjective { kStrapModel, kNetwork };

/// Name in metadata and on the command line: "strap" / "network".
const char* ComplianceObjectiveName(ComplianceObjective c);

/// Scores candidate commands for one state with the recognizer's networks (batch forward).
/// Holds copies of the networks (Mlp's batch pass keeps a cache): one thread per instance.
class CommandObjective {
 public:
  CommandObjective(const SupervisedModel& balance, const SupervisedModel& compliance,
                   ComplianceObjective compliance_term = ComplianceObjective::kStrapModel);
  /// Scores of the candidates `commands` (4 x N, ExoJoint order, rad) in state `input`
  /// (its X is ignored). Writes objectives to `objective` (N) and, if given, the terms.
  void Score(const RecognizerInput& input, const Eigen::MatrixXd& commands,
             Eigen::Ref<Eigen::VectorXd> objective, Eigen::VectorXd* r_b = nullptr,
             Eigen::VectorXd* r_s = nullptr);
  /// Score of one command.
  CommandScore Score(const RecognizerInput& input,
                     const std::array<double, kExoJointCount>& command);

 private:
  const SupervisedModel& balance_;
  const SupervisedModel& compliance_;
  ComplianceObjective compliance_term_;
  Mlp balance_net_, compliance_net_;
  Eigen::MatrixXf balance_x_, compliance_x_;
};

/// One PSO-corrected sample.
struct CorrectionOutcome {
  std::array<double, kExoJointCount> z{};  ///< best command found, inside Ω
  CommandScore best;                       ///< its score
  CommandScore original;                   ///< the BDMG command's score
  int iterations = 0;
  int64_t evaluations = 0;
  bool terminated = false;  ///< reached the termination value
};

/// §4.1's search: PSO over Ω = [min(X, Y), max(X, Y)] per joint. `seed` seeds this sample's
/// swarm (options.seed is replaced by it).
CorrectionOutcome OptimizeCommand(CommandObjective& objective, const RecognizerInput& input,
                                  PsoOptions options, uint64_t seed);

/// Joints whose box Ω is narrower than this get the target share 0 (X): any share is the same
/// command there, and the PSO's share of a tiny box is noise, rad.
inline constexpr double kNarrowBoxRad = 0.005;

/// The corrector's data: features (62 x N, raw), targets the share (Z − X) / (Y − X) in [0, 1]
/// (0 where the box is narrower than kNarrowBoxRad) (4 x N), episode keys.
struct CorrectorDataset {
  Eigen::MatrixXf features;
  Eigen::MatrixXf targets;
  std::vector<int64_t> episode_keys;
  Eigen::Index size() const { return features.cols(); }
};
/// Builds the data set from samples and their PSO results (same length).
CorrectorDataset MakeCorrectorDataset(std::span<const ProcessSample> samples,
                                      std::span<const std::array<double, kExoJointCount>> z,
                                      std::span<const int64_t> keys);

/// Table 7's schedule: 30 epochs, batch 128 (Adam's rate: SupervisedOptions).
inline SupervisedOptions CorrectorOptimiserDefaults() {
  SupervisedOptions o;
  o.epochs = 30;
  o.batch_size = 128;
  return o;
}

/// How to train the corrector.
struct CorrectorTrainingOptions {
  std::vector<int> hidden = {256, 512, 128};                   ///< Table 7
  SupervisedOptions optimiser = CorrectorOptimiserDefaults();  ///< Table 7: 30 epochs, batch 128
  double test_fraction = 0.2;
  uint64_t split_seed = 1;
  double validation_fraction = 0.1;
  uint64_t init_seed = 1;
};

/// Result: the model (metadata records options, split and held-out figures) and held-out error.
struct CorrectorTrainingResult {
  SupervisedModel model;
  SupervisedReport report;
  double test_mae_rad = 0;           ///< mean |Ẑ − Z| over joints and held-out samples, rad
  double test_identity_mae_rad = 0;  ///< the same for Ẑ = X (no correction), for scale
  int64_t train_samples = 0, validation_samples = 0, test_samples = 0;
};

/// Trains the corrector with the L1 loss of §4.2 on the training episodes (minus validation),
/// keeps the best validation epoch, reports the held-out error.
CorrectorTrainingResult TrainCorrector(const CorrectorDataset& data,
                                       const CorrectorTrainingOptions& options,
                                       const std::string& extra_metadata = "{}",
                                       const SupervisedProgress& progress = {});

}  // namespace exo
