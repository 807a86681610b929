#pragma once
// The OpenSim normative gait table (resources/gait/opensim_normal_gait.mot, CC BY 3.0, OpenSim
// team, Delp et al.), used to validate the reference trajectory.

#include <string>
#include <vector>

namespace exo {

/// Sagittal curves over one normalised cycle (equally spaced in phase), clinical convention:
/// flexion positive, rad.
struct NormativeGait {
  std::vector<double> right_hip_flexion;
  std::vector<double> left_hip_flexion;
  std::vector<double> right_knee_flexion;
  std::vector<double> left_knee_flexion;

  /// Reads an OpenSim .mot table (degrees); knee_angle (negative in flexion) is negated.
  /// Throws std::runtime_error naming the file and the missing column.
  static NormativeGait LoadMot(const std::string& path);
};

/// Pearson correlation of a and b after the best circular shift of b (the phase alignment);
/// `shift` receives that shift in samples. a and b must have equal, non-zero size.
double AlignedCorrelation(const std::vector<double>& a, const std::vector<double>& b,
                          int* shift = nullptr);

}  // namespace exo
