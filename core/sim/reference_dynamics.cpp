#include "core/sim/reference_dynamics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string_view>
#include <vector>

#include <mujoco/mujoco.h>

#include "core/geometry/convex_polygon.h"
#include "core/sim/mujoco_handles.h"

namespace exo {
namespace {

bool Contains(std::string_view name, std::string_view part) { return name.find(part) != std::string_view::npos; }

bool Held(std::string_view joint, const ReferenceDynamicsOptions& o) {
  if (o.hold_arms && (Contains(joint, "shoulder") || Contains(joint, "elbow") || Contains(joint, "wrist"))) return true;
  if (o.hold_trunk && (Contains(joint, "chest") || Contains(joint, "neck"))) return true;
  return o.hold_leg_frontal && (Contains(joint, "hip_x") || Contains(joint, "hip_z") ||
                                Contains(joint, "ankle_x") || Contains(joint, "ankle_z"));
}

Quantiles QuantilesOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const auto at = [&v](double p) { return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))]; };
  return {at(0.5), at(0.75), at(0.9)};
}

}  // namespace

ReferenceDynamics AnalyseReferenceDynamics(const std::string& model_path, const ReferenceGait& gait,
                                           const ReferenceDynamicsOptions& o) {
  if (o.samples < 8) throw std::invalid_argument("reference dynamics needs at least 8 samples, got " + std::to_string(o.samples));
  MjModelPtr model = LoadModel(model_path);
  const mjModel* m = model.get();
  MjDataPtr data = MakeData(m);
  mjData* d = data.get();
  const double gravity = -m->opt.gravity[2];

  std::vector<int> adr(kJointCount);
  std::vector<bool> held(kJointCount);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const std::string name(kJointNames[j]);
    const int id = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (id < 0) throw std::runtime_error(model_path + " has no joint " + name);
    adr[j] = m->jnt_qposadr[id];
    held[j] = Held(kJointNames[j], o);
  }
  std::vector<int> corners;
  for (int i = 0; i < m->nsite; ++i) {
    const std::string_view name = mj_id2name(m, mjOBJ_SITE, i);
    if (Contains(name, "heel") || Contains(name, "toe")) corners.push_back(i);
  }
  if (corners.size() < 3) throw std::runtime_error(model_path + " has no heel and toe sites on its soles");

  const int n = o.samples;
  // the cycle's samples, each interpolated once (every sample's pose is read three times)
  std::vector<GaitState> states(n);
  std::vector<Eigen::Quaterniond> rotations(n);
  std::array<double, kJointCount> mean{};
  for (int k = 0; k < n; ++k) {
    const double phase = static_cast<double>(k) / n;
    states[k] = gait.At(phase);
    rotations[k] = o.hold_root_rotation && k > 0 ? rotations[0] : gait.SmoothRootRotation(phase);
    for (std::size_t j = 0; j < kJointCount; ++j) mean[j] += states[k].q[j] / n;
  }
  // qpos of sample k, k from -1 to n (the loop unrolled by whole strides)
  const auto pose = [&](int k, mjtNum* qpos) {
    const int wrapped = (k % n + n) % n;
    const GaitState& s = states[wrapped];
    const Eigen::Quaterniond& r = rotations[wrapped];
    mju_copy(qpos, m->qpos0, m->nq);
    qpos[0] = s.root_pos.x() + std::floor(static_cast<double>(k) / n) * gait.StrideLength();
    qpos[1] = s.root_pos.y();
    qpos[2] = s.root_pos.z();
    qpos[3] = r.w(), qpos[4] = r.x(), qpos[5] = r.y(), qpos[6] = r.z();
    for (std::size_t j = 0; j < kJointCount; ++j) qpos[adr[j]] = held[j] ? mean[j] : s.q[j];
  };

  // per sample: centre of mass, angular momentum about it, loaded sole corners
  const double dt = gait.CycleDuration() / n;
  std::vector<Eigen::Vector3d> com(n + 2), momentum(n + 2);
  std::vector<ConvexPolygon> support(n + 2);
  std::vector<mjtNum> before(m->nq), after(m->nq);
  for (int k = -1; k <= n; ++k) {
    pose(k - 1, before.data());
    pose(k + 1, after.data());
    mj_differentiatePos(m, d->qvel, 2 * dt, before.data(), after.data());
    pose(k, d->qpos);
    mj_forward(m, d);
    mj_subtreeVel(m, d);
    const int i = k + 1;
    com[i] = Eigen::Vector3d(d->subtree_com[3], d->subtree_com[4], d->subtree_com[5]);
    momentum[i] = Eigen::Vector3d(d->subtree_angmom[3], d->subtree_angmom[4], d->subtree_angmom[5]);
    double lowest = INFINITY;
    for (int c : corners) lowest = std::min(lowest, d->site_xpos[3 * c + 2]);
    std::vector<Eigen::Vector2d> loaded;
    for (int c : corners) {
      if (d->site_xpos[3 * c + 2] <= lowest + o.contact_height_m) loaded.emplace_back(d->site_xpos[3 * c], d->site_xpos[3 * c + 1]);
    }
    support[i] = ConvexPolygon::Hull(loaded.data(), loaded.size());
  }

  ReferenceDynamics r;
  for (int b = 1; b < m->nbody; ++b) r.mass_kg += m->body_mass[b];
  std::vector<double> offset, sagittal, lateral, cart_margin, dynamic_margin;
  int cart_inside = 0, dynamic_inside = 0;
  for (int i = 1; i <= n; ++i) {
    const Eigen::Vector3d acc = (com[i + 1] - 2 * com[i] + com[i - 1]) / (dt * dt);
    const Eigen::Vector3d rate = (momentum[i + 1] - momentum[i - 1]) / (2 * dt);
    const double vertical = r.mass_kg * (gravity + acc.z());
    const Eigen::Vector2d cart_table = com[i].head<2>() - com[i].z() * acc.head<2>() / (gravity + acc.z());
    const Eigen::Vector2d shift(-rate.y() / vertical, rate.x() / vertical);
    offset.push_back(shift.norm());
    sagittal.push_back(std::abs(shift.x()));
    lateral.push_back(std::abs(shift.y()));
    cart_inside += support[i].Contains(cart_table);
    dynamic_inside += support[i].Contains(cart_table + shift);
    cart_margin.push_back(support[i].SignedDistance(cart_table));
    dynamic_margin.push_back(support[i].SignedDistance(cart_table + shift));
  }
  r.offset_m = QuantilesOf(offset);
  r.sagittal_m = QuantilesOf(sagittal);
  r.lateral_m = QuantilesOf(lateral);
  r.cart_table_margin_m = QuantilesOf(cart_margin);
  r.dynamic_margin_m = QuantilesOf(dynamic_margin);
  r.cart_table_inside_pct = 100.0 * cart_inside / n;
  r.dynamic_inside_pct = 100.0 * dynamic_inside / n;
  return r;
}

}  // namespace exo
