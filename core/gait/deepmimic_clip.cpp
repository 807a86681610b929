// Loader of the DeepMimic walking clip (resources/gait/humanoid3d_walk.txt, MIT) and its
// conversion to the model's joints. Facts from resources/gait/README.md:
// DeepMimic is y-up with z lateral; to z-up: p (x, y, z) -> (x, -z, y), quaternion (w, x, y, z)
// -> (w, x, -z, y). A spherical joint becomes three hinges x, y, z with R = Rx(a) Ry(b) Rz(c).
// Knees and elbows are single angles about DeepMimic's lateral z, i.e. about -y here: they flip
// sign. The clip has no wrists: they stay 0.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/gait/reference_gait.h"

namespace exo {
namespace {

constexpr std::size_t kFrameValues = 44;

Eigen::Quaterniond ToZUp(const std::vector<double>& f, std::size_t at) {
  return Eigen::Quaterniond(f[at], f[at + 1], -f[at + 3], f[at + 2]).normalized();
}

// a, b, c of R = Rx(a) Ry(b) Rz(c)
void ToHinges(const Eigen::Quaterniond& q, double* abc) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  abc[0] = std::atan2(-r(1, 2), r(2, 2));
  abc[1] = std::asin(std::clamp(r(0, 2), -1.0, 1.0));
  abc[2] = std::atan2(-r(0, 1), r(0, 0));
}

// A correction of the clip's channels that the seam closers spread over frames: joints, root
// lateral and vertical position, root rotation (world frame).
struct Correction {
  std::array<double, kJointCount> q{};
  Eigen::Vector2d pos_yz = Eigen::Vector2d::Zero();
  Eigen::Quaterniond rot = Eigen::Quaterniond::Identity();
};

// Adds the share w (any sign) of `c` to frame `f`.
void AddShare(GaitFrame& f, double w, const Correction& c) {
  for (std::size_t j = 0; j < kJointCount; ++j) f.q[j] += w * c.q[j];
  f.root_pos.y() += w * c.pos_yz[0];
  f.root_pos.z() += w * c.pos_yz[1];
  const Eigen::Quaterniond part = Eigen::Quaterniond::Identity().slerp(std::abs(w), c.rot);
  f.root_quat = ((w >= 0 ? part : part.conjugate()) * f.root_quat).normalized();
}

// The clip's last frame does not repeat the first exactly (up to 0.24 rad at a shoulder, 0.06 rad
// at the legs, and a small yaw drift): spread that closure error linearly over the cycle, so the
// loop has no jump and the clip's shape is kept.
void CloseLoop(std::vector<GaitFrame>& frames) {
  const std::size_t n = frames.size() - 1;
  const GaitFrame& first = frames.front();
  const GaitFrame& last = frames.back();
  Correction error;
  for (std::size_t j = 0; j < kJointCount; ++j) error.q[j] = first.q[j] - last.q[j];
  error.pos_yz = first.root_pos.tail<2>() - last.root_pos.tail<2>();
  error.rot = first.root_quat * last.root_quat.conjugate();
  for (std::size_t i = 1; i <= n; ++i) AddShare(frames[i], static_cast<double>(i) / n, error);
}

// Change of a channel across interval k (frames k-1 -> k) beyond what its neighbours' changes
// predict: the jump a seam adds.
double Jump(double before2, double before, double after, double after2) {
  return (after - before) - 0.5 * ((before - before2) + (after2 - after));
}

double JointJump(const std::vector<GaitFrame>& f, std::size_t k, std::size_t j) {
  return Jump(f[k - 2].q[j], f[k - 1].q[j], f[k].q[j], f[k + 1].q[j]);
}

// The clip is half a cycle followed by its mirror image, and the half does not end where its
// mirror begins: at that seam the pelvis yaw jumps 0.12 rad and the chest twist 0.11 rad within
// one frame (33 ms), which the servos turn into a yaw kick at every step. Find the seam (the
// interval whose joint jump stands out at least 4x from the median interval's) and take the jump
// out with a ramp on each side: the frames before it rise to +J/2, those after it start at -J/2,
// and both ramps are zero at the loop's ends, so the loop stays closed. Runs after CloseLoop.
void CloseMirrorSeam(std::vector<GaitFrame>& frames) {
  const std::size_t n = frames.size() - 1;
  std::vector<double> bend(n + 1, 0.0);  // per interval: sum of the joints' |Jump|
  for (std::size_t k = 2; k + 1 <= n; ++k) {
    for (std::size_t j = 0; j < kJointCount; ++j) bend[k] += std::abs(JointJump(frames, k, j));
  }
  std::vector<double> sorted(bend.begin() + 2, bend.end() - 1);
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const std::size_t k = static_cast<std::size_t>(std::max_element(bend.begin(), bend.end()) - bend.begin());
  if (bend[k] < 4 * sorted[sorted.size() / 2]) return;

  Correction jump;
  for (std::size_t j = 0; j < kJointCount; ++j) jump.q[j] = JointJump(frames, k, j);
  for (int a = 1; a <= 2; ++a) {
    jump.pos_yz[a - 1] = Jump(frames[k - 2].root_pos[a], frames[k - 1].root_pos[a],
                              frames[k].root_pos[a], frames[k + 1].root_pos[a]);
  }
  auto step = [&](std::size_t i) { return frames[i].root_quat * frames[i - 1].root_quat.conjugate(); };
  const Eigen::Quaterniond expected = step(k - 1).slerp(0.5, step(k + 1));
  jump.rot = (step(k) * expected.conjugate()).normalized();

  for (std::size_t i = 0; i <= n; ++i) {
    // +1/2 of the jump just before the seam, -1/2 just after, 0 at both ends of the loop
    const double w = i < k ? 0.5 * i / (k - 1.0) : -0.5 * (n - i) / static_cast<double>(n - k);
    AddShare(frames[i], w, jump);
  }
}

}  // namespace

ReferenceGait ReferenceGait::LoadDeepMimic(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open reference gait clip '" + path + "'");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("reference gait clip '" + path + "' is not valid JSON: " + e.what());
  }
  if (!doc.contains("Frames") || !doc["Frames"].is_array()) {
    throw std::runtime_error("reference gait clip '" + path + "' has no \"Frames\" array");
  }
  std::vector<GaitFrame> frames;
  double duration = 0;
  for (std::size_t i = 0; i < doc["Frames"].size(); ++i) {
    const auto& jf = doc["Frames"][i];
    if (!jf.is_array() || jf.size() != kFrameValues) {
      throw std::runtime_error("reference gait clip '" + path + "': frame " + std::to_string(i) +
                               " must hold " + std::to_string(kFrameValues) + " numbers");
    }
    const std::vector<double> f = jf.get<std::vector<double>>();
    duration += f[0];
    GaitFrame g;
    g.root_pos = Eigen::Vector3d(f[1], -f[3], f[2]);
    g.root_quat = ToZUp(f, 4);
    // DeepMimic order: chest 8, neck 12, r hip 16, r knee 20, r ankle 21, r shoulder 25,
    // r elbow 29, l hip 30, l knee 34, l ankle 35, l shoulder 39, l elbow 43
    auto sph = [&](std::size_t at, std::size_t joint) { ToHinges(ToZUp(f, at), &g.q[joint]); };
    sph(8, 0);    // chest_x..z
    sph(12, 3);   // neck
    sph(25, 6);   // right shoulder
    g.q[9] = -f[29];  // right elbow
    sph(39, 11);  // left shoulder
    g.q[14] = -f[43];
    sph(16, 16);  // right hip
    g.q[19] = -f[20];
    sph(21, 20);  // right ankle
    sph(30, 23);  // left hip
    g.q[26] = -f[34];
    sph(35, 27);  // left ankle
    // keep consecutive root quaternions in one hemisphere so slerp takes the short way
    if (!frames.empty() && frames.back().root_quat.dot(g.root_quat) < 0) {
      g.root_quat.coeffs() = -g.root_quat.coeffs();
    }
    frames.push_back(g);
  }
  if (frames.size() < 4) {
    throw std::runtime_error("reference gait clip '" + path + "' has fewer than 4 frames");
  }
  CloseLoop(frames);
  CloseMirrorSeam(frames);
  return ReferenceGait(std::move(frames), duration);
}

}  // namespace exo
