#pragma once
// The reward curve of training stages as a PNG (the paper's Figure 2), drawn with QPainter on a
// QImage (no display needed).

#include <string>
#include <vector>

namespace exo::app {

/// One stage's curve: total steps and mean episode return per iteration.
struct RewardCurve {
  std::string label;
  std::vector<double> steps;
  std::vector<double> mean_return;
};

/// Reads a training CSV written by `exobalance-cli train` (columns iteration, total_steps,
/// mean_episode_return, ...). Rows whose return is NaN are skipped. Throws std::runtime_error
/// naming the file if it cannot be read or lacks the columns.
RewardCurve ReadRewardCurve(const std::string& csv_path, const std::string& label);

/// Draws the curves (one colour each) against environment steps and writes `png_path`.
/// Throws std::runtime_error if the file cannot be written.
void WriteRewardPlot(const std::vector<RewardCurve>& curves, const std::string& png_path,
                     const std::string& title);

}  // namespace exo::app
