#include "core/sim/balance.h"

#include <array>
#include <cmath>

namespace exo {

BalanceEstimator::BalanceEstimator(const mjModel* m, BalanceConfig config)
    : config_(config),
      total_mass_(mj_getTotalmass(const_cast<mjModel*>(m))),
      zmp_inside_(config.debounce_ticks),
      balanced_(config.debounce_ticks) {
  has_sole_cells_ = true;
  for (std::size_t f = 0; f < kSoleCellSites.size(); ++f) {
    for (std::size_t c = 0; c < kSoleCellSites[f].size(); ++c) {
      const int site = mj_name2id(m, mjOBJ_SITE, kSoleCellSites[f][c]);
      int adr = -1;
      for (int i = 0; site >= 0 && i < m->nsensor; ++i) {
        if (m->sensor_type[i] == mjSENS_TOUCH && m->sensor_objid[i] == site) adr = m->sensor_adr[i];
      }
      sole_site_[f][c] = site;
      sole_sensor_[f][c] = adr;
      has_sole_cells_ = has_sole_cells_ && adr >= 0;
    }
  }
}

void BalanceEstimator::Reset() {
  zmp_inside_.Reset();
  balanced_.Reset();
}

const BalanceState& BalanceEstimator::Update(const mjModel* m, mjData* d,
                                             const Eigen::Vector3d& applied_force) {
  BalanceState& s = state_;
  mj_subtreeVel(m, d);  // subtree_linvel is not kept current by mj_step
  // subtree of body 1 is the whole floating system in our models; sum over all bodies otherwise
  Eigen::Vector3d com = Eigen::Vector3d::Zero(), mom = Eigen::Vector3d::Zero();
  for (int b = 1; b < m->nbody; ++b) {
    if (m->body_parentid[b] != 0) continue;
    const double mass = m->body_subtreemass[b];
    com += mass * Eigen::Vector3d(d->subtree_com + 3 * b);
    mom += mass * Eigen::Vector3d(d->subtree_linvel + 3 * b);
  }
  s.com = com / total_mass_;
  s.com_vel = mom / total_mass_;

  // contacts with the ground: force on the system, CoP, loaded points
  std::array<Eigen::Vector2d, ConvexPolygon::kMaxVertices> points;
  std::size_t npoints = 0;
  Eigen::Vector3d contact_force = Eigen::Vector3d::Zero();
  Eigen::Vector2d cop_sum = Eigen::Vector2d::Zero();
  double normal_sum = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const bool g1 = m->geom_bodyid[c.geom1] == 0, g2 = m->geom_bodyid[c.geom2] == 0;
    if (g1 == g2) continue;  // not a ground contact
    mjtNum f6[6];
    mj_contactForce(m, d, i, f6);
    // contact frame rows: normal (from geom1 to geom2), then two tangents; the force acts on
    // geom2 along +normal, so the force on the system flips when the system is geom1
    const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> frame(c.frame);
    Eigen::Vector3d f = frame.transpose() * Eigen::Vector3d(f6[0], f6[1], f6[2]);
    if (g2) f = -f;
    contact_force += f;
    const double fn = f6[0];
    normal_sum += fn;
    cop_sum += fn * Eigen::Vector2d(c.pos[0], c.pos[1]);
    if (fn > config_.load_threshold_n && npoints < points.size()) {
      points[npoints++] = Eigen::Vector2d(c.pos[0], c.pos[1]);
    }
  }
  const Eigen::Vector3d g(m->opt.gravity[0], m->opt.gravity[1], m->opt.gravity[2]);
  s.com_acc = (contact_force + applied_force) / total_mass_ + g;
  const double gz = -g.z();
  const double denom = s.com_acc.z() + gz;
  // cart-table ZMP; with no vertical support (free fall) it is undefined: keep the CoM
  s.zmp = std::abs(denom) > 1e-6 ? Eigen::Vector2d(s.com.head<2>() - s.com.z() * s.com_acc.head<2>() / denom)
                                 : Eigen::Vector2d(s.com.head<2>());
  s.normal_force = normal_sum;
  s.cop = normal_sum > 1e-9 ? Eigen::Vector2d(cop_sum / normal_sum) : Eigen::Vector2d(s.com.head<2>());
  const double omega0 = std::sqrt(gz / std::max(s.com.z(), 0.05));
  s.xcom = s.com.head<2>() + s.com_vel.head<2>() / omega0;

  s.support = ConvexPolygon::Hull(points.data(), npoints);
  s.support_points = static_cast<int>(npoints);
  s.support_centre = s.support.Centroid();
  s.zmp_margin = s.support.SignedDistance(s.zmp);
  s.xcom_margin = s.support.SignedDistance(s.xcom);
  s.support_scale = s.support.SupportScale(s.zmp, s.support_centre);
  s.zmp_inside_raw = s.support.Contains(s.zmp);
  s.zmp_inside = zmp_inside_.Update(s.zmp_inside_raw);
  s.capture_distance = CaptureDistance(omega0, config_.capture);
  s.balanced_raw = Capturable(s.support, s.xcom_margin, omega0, config_.capture);
  s.balanced = balanced_.Update(s.balanced_raw);

  // Table 11: the sole cells' pressure (touch sensors, computed by the same mj_step/mj_forward
  // as the contacts above) at the cells' ground positions
  if (has_sole_cells_) {
    SolePair feet;
    for (std::size_t f = 0; f < feet.size(); ++f) {
      feet[f].count = sole_site_[f].size();
      for (std::size_t c = 0; c < sole_site_[f].size(); ++c) {
        const mjtNum* at = d->site_xpos + 3 * sole_site_[f][c];
        feet[f].position[c] = Eigen::Vector2d(at[0], at[1]);
        feet[f].load[c] = d->sensordata[sole_sensor_[f][c]];
      }
    }
    const SoleSupport sole = EstimateSoleSupport(feet, config_.load_threshold_n);
    s.sole_cop = sole.loaded ? sole.cop : Eigen::Vector2d(s.com.head<2>());
    s.sole_support = sole.domain;
    s.sole_support_centre = sole.centre;
    s.cop_support_scale = sole.cop_scale;
  } else {
    s.sole_cop = s.cop;
    s.sole_support = s.support;
    s.sole_support_centre = s.support_centre;
    s.cop_support_scale = s.support.SupportScale(s.cop, s.support_centre);
  }
  return s;
}

}  // namespace exo
