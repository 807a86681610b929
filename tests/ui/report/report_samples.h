#pragma once
// Synthetic trials for the report tests: values chosen so that every summary is known by hand.

#include <cmath>
#include <string>
#include <vector>

#include "ui/report/trial_comparison.h"

namespace exo::test {

/// A trial of `n` samples at 50 Hz. The first `inside_20` samples have the ZMP gauge 0.1 (in
/// every domain), the next `inside_100` 0.9 (only in the 100 % domain), the rest 1.5 (outside).
/// q = q_ref + error on every joint. A perturbation acts on samples [10, 15) with |F| = 40 N
/// then 30, 20, 14, 6, 0 N: it settles at t = 0.35 s, 0.15 s after the start (0.20 s).
inline report::TrialInput SyntheticTrial(int64_t id, const std::string& controller, int n, int inside_20,
                                 int inside_100, double error, bool fell = false) {
  report::TrialInput t;
  t.session_id = id;
  t.controller = controller;
  t.protocol = "Synthetic";
  t.patient = "P001";
  t.status = "completed";
  t.fell = fell;
  for (int i = 0; i < n; ++i) {
    Sample s;
    s.time_s = 0.02 * i;
    s.phase = std::fmod(0.02 * i, 1.0);
    for (std::size_t e = 0; e < kExoJointCount; ++e) {
      s.q_ref[e] = 0.3 * std::sin(0.1 * i + static_cast<double>(e));
      s.q[e] = s.q_ref[e] + error;
      s.command[e] = s.q_ref[e];
    }
    s.support_points = 4;
    // Table 11 (the CoP): inside_20 samples in the 20 % domain, inside_100 more in the 100 %;
    // the cart-table ZMP: the first inside_20 in the 100 % polygon only, none in the 20 %
    s.cop_support_scale = i < inside_20 ? 0.1 : (i < inside_20 + inside_100 ? 0.9 : 1.5);
    s.zmp_support_scale = i < inside_20 ? 0.9 : 1.5;
    if (s.cop_support_scale <= 1) s.flags |= kSampleBalanced | kSampleZmpInside;
    s.zmp = {0.01 * i, 0.0};
    s.support_centre = {0.01 * i, 0.01};
    s.pelvis_x_m = 0.02 * i;
    if (i >= 10 && i < 15) {
      s.flags |= kSamplePerturbed;
      s.force_n = 40;
      s.force_leg = ForceLeg::kLeftThigh;
    } else if (i >= 15 && i < 20) {
      constexpr double kRelease[] = {30, 20, 14, 6, 0};  // crosses 10 N half-way 17 -> 18
      s.force_n = kRelease[i - 15];
      s.force_leg = ForceLeg::kLeftThigh;
    }
    s.force = {-s.force_n, 0, 0};
    t.samples.push_back(s);
  }
  return t;
}

}  // namespace exo::test
