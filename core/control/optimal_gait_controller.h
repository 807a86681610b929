#pragma once
// The paper's optimal gait controller (§3-§4, Figure 1): BDMG → abnormal command recognizer →
// (if flagged) abnormal command corrector.
//
// Each tick: the BDMG's exo command X; the recognizer predicts, from M_B + X, the probability
// that the system is balanced at the next step and, from M_S + X, the interaction force at the
// next step (core/control/recognizer_input.h). The command is abnormal when
//   P(balanced) < balance_threshold    or    PredictedOverload(predicted force, segment).
// balance_threshold 0 leaves the balance check out (app/wiring does so for a balance network no
// better than its majority class, and Note() tells the session record).
// An abnormal command is replaced by the corrector's Z (a network forward of M_B, M_S, X, Y,
// distilled from the offline PSO of §4.1), which lies in §4.1's search box Ω between X and the
// reference's extreme point Y: the network gives, per joint, the share of the way from X to Y
// (docs/decisions/command-corrector.md).
// Flags: kControlAbnormal on every flagged tick, kControlCorrected when Z replaced X (the
// session runner turns both into events).
// Fallbacks: non-finite BDMG output → kHold; non-finite recognizer output → no flag, the BDMG
// command stands; non-finite corrector output → kControlAbnormal only, the BDMG command stands.
// A corrected joint's velocity target lies as far between the BDMG's and the reference's at Y
// as Z lies between X and Y.

#include <array>
#include <memory>
#include <string>

#include "core/control/bdmg_controller.h"
#include "core/control/controller.h"
#include "core/control/recognizer_input.h"
#include "core/control/supervised_model.h"
#include "core/gait/reference_gait.h"

namespace exo {

/// The recognizer's verdict on one command.
struct RecognizerVerdict {
  double p_balanced = 1;    ///< predicted P(b = 1 at the next step)
  double force_next_n = 0;  ///< predicted |F| at the next step, N
  bool imbalance = false;   ///< p_balanced < threshold
  bool overload = false;    ///< PredictedOverload(force_next_n, loaded segment)
  bool finite = true;       ///< both networks gave finite outputs
  bool Abnormal() const { return finite && (imbalance || overload); }
};

/// The two prediction networks (§3) with their preallocated buffers. Construct off the control
/// thread; Assess never allocates or throws. One thread at a time (owns its workspaces).
class AbnormalCommandRecognizer {
 public:
  /// Throws std::invalid_argument if a model is null, of the wrong kind or shape.
  AbnormalCommandRecognizer(std::shared_ptr<const SupervisedModel> balance,
                            std::shared_ptr<const SupervisedModel> compliance,
                            double balance_threshold = 0.5);
  RecognizerVerdict Assess(const RecognizerInput& input) noexcept;
  double balance_threshold() const { return balance_threshold_; }

 private:
  std::shared_ptr<const SupervisedModel> balance_, compliance_;
  SupervisedModel::Workspace balance_ws_, compliance_ws_;
  std::array<float, kBalanceFeatureCount> balance_in_{};
  std::array<float, kComplianceFeatureCount> compliance_in_{};
  double balance_threshold_;
};

/// The corrector network (§4.2) with its buffers; Correct never allocates or throws.
class AbnormalCommandCorrector {
 public:
  /// Throws std::invalid_argument if the model is null, of the wrong kind or shape.
  explicit AbnormalCommandCorrector(std::shared_ptr<const SupervisedModel> corrector);
  /// Writes Z = X + s (Y − X) per joint to `z`, s = net(features) clamped to [0, 1], so Z lies
  /// in Ω. Returns false (z untouched) if the network output is not finite.
  bool Correct(const RecognizerInput& input, std::array<double, kExoJointCount>* z) noexcept;

 private:
  std::shared_ptr<const SupervisedModel> corrector_;
  SupervisedModel::Workspace ws_;
  std::array<float, kCorrectorFeatureCount> in_{};
};

/// Settings of the optimal gait controller.
struct OptimalGaitOptions {
  double balance_threshold = 0.5;  ///< flag when P(balanced) is below this; 0 = balance check off
  std::string note;                ///< Controller::Note(), e.g. why the balance check is off
  /// Not the paper's method (off by default): on a predicted overload, the loaded segment's
  /// joint is commanded to the wearer's aim, estimated from the measured strap force as the
  /// segment centre plus F/k, with zero target velocity. §4.1's Ω lets a correction move only
  /// between the BDMG's command and the reference, which in Experiments 1–2 both lead away
  /// from the aim (models/corrector/MODEL_CARD.md).
  bool yield_on_overload = false;
};

/// BDMG + recognizer + corrector as a Controller ("optimal"). Construct off the control thread
/// (allocates every workspace); Compute never allocates or throws.
class OptimalGaitController final : public Controller {
 public:
  /// Throws std::invalid_argument on a null part or a model of the wrong kind/shape.
  OptimalGaitController(std::shared_ptr<BdmgPolicy> policy,
                        std::shared_ptr<const ReferenceGait> gait,
                        std::shared_ptr<const SupervisedModel> balance,
                        std::shared_ptr<const SupervisedModel> compliance,
                        std::shared_ptr<const SupervisedModel> corrector,
                        OptimalGaitOptions options = {});
  std::string_view Name() const override { return "optimal"; }
  std::string_view Note() const override { return note_; }
  ControlStatus Compute(const ControlInput& in, JointTargets* targets,
                        uint32_t* flags) noexcept override;

  /// The last tick's verdict, inputs and commands (for tests, benchmarks and diagnostics).
  const RecognizerVerdict& LastVerdict() const { return verdict_; }
  const RecognizerInput& LastInput() const { return input_; }
  const std::array<double, kExoJointCount>& LastCorrection() const { return z_; }

 private:
  std::shared_ptr<BdmgPolicy> policy_;
  std::shared_ptr<const ReferenceGait> gait_;
  AbnormalCommandRecognizer recognizer_;
  AbnormalCommandCorrector corrector_;
  JointTargets scratch_;
  RecognizerInput input_;
  RecognizerVerdict verdict_;
  std::array<double, kExoJointCount> z_{};
  std::string note_;
  bool yield_on_overload_ = false;
};

/// Loads a model file with the expectations of `kind` under spec kRecognizerSpecVersion; files
/// of older specs whose vector of `kind` is unchanged load too (kBalanceSpecSince ...).
/// Throws std::runtime_error naming the file.
std::shared_ptr<const SupervisedModel> LoadRecognizerModel(const std::string& path,
                                                           SupervisedModel::Kind kind);

}  // namespace exo
