#pragma once
// The stepwise curriculum of paper §2.4: reward weights (Table 2), discount and friction
// (Table 10) per training stage.

#include <stdexcept>
#include <string>

namespace exo {

/// One training stage.
struct StageConfig {
  int stage = 1;
  double w_h = 0, w_f = 0, w_b = 0, w_s = 0;  ///< weights of r_h, r_f, r_b, r_s (Table 2)
  double gamma = 0.98;                        ///< discount (Table 10)
  double friction = 1.0;                      ///< ground friction (Table 10)
  double force_init_probability = 0;          ///< per control step (§5.2: 3 % in stage 4)
  long long paper_steps = 0;                  ///< environment steps of the paper (Table 10)
  /// Training assist (SimConfig::assist) at the stage's first and last step, faded linearly.
  /// Not in the paper: the open-loop model falls in 1 s, and a policy that only ever falls
  /// learns slowly (model card). Stages 3 and 4 train without it.
  double assist_from = 0, assist_to = 0;
};

/// Stage 1..4. Throws std::invalid_argument for another number.
inline StageConfig Stage(int n) {
  switch (n) {
    case 1: return {1, 1.75, 0.75, 0.0, 0.0, 0.98, 1.0, 0.0, 665748, 0.6, 0.3};
    case 2: return {2, 1.75, 0.7, 0.325, 0.0, 0.98, 1.0, 0.0, 3556328, 0.3, 0.0};
    case 3: return {3, 1.75, 0.7, 0.325, 0.0, 0.99, 1.7, 0.0, 2024392};
    case 4: return {4, 0.75, 0.75, 0.5, 0.5, 0.99, 1.7, 0.03, 8844696};
    default:
      throw std::invalid_argument("training stage " + std::to_string(n) + " does not exist (1-4)");
  }
}

}  // namespace exo
