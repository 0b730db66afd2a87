// Statics of trot stages: can the diagonal that stands while the other steps hold the robot, within
// the actuators' torque and the feet's friction? (PlanReachChecker::checkSupport)
#include <algorithm>
#include <cmath>
#include <limits>

#include "gecco/core/error.hpp"
#include "gecco/eval/plan_reach.hpp"
#include "gecco/robot/leg_kinematics.hpp"

#include "suite_plans.hpp"

namespace gecco::eval {
namespace {

constexpr double kGravity = 9.81;
constexpr double kMoved = 1e-3;  // m: a target that moves less than this has stayed

bool diagonal(const robot::QuadrupedKinematics& kin, int a, int b) {
  return kin.isFront(a) != kin.isFront(b) && kin.isLeft(a) != kin.isLeft(b);
}

}  // namespace

DiagonalStatics PlanReachChecker::diagonalStatics(const Iso3& T_WB, const VecX& q, int a, int b,
                                                  const SupportLimits& L) const {
  DiagonalStatics out;
  const Mat3& R = T_WB.linear();
  const Vec3 com = T_WB * kin_->centerOfMass(q);
  const Vec3 pa = T_WB * kin_->footPosition(a, kin_->legJoints(a, q));
  const Vec3 pb = T_WB * kin_->footPosition(b, kin_->legJoints(b, q));
  const Vec2 ab = (pa - pb).head<2>();
  if (ab.squaredNorm() < 1e-8) return out;
  // Three forces in equilibrium (two feet and the weight) lie in one plane: the weight's line must
  // meet the feet's line, i.e. the centre of mass stands over it. Its place along the line then
  // fixes the vertical shares, and the one free parameter is a squeeze s along the line (equal and
  // opposite at the two feet: no net force, no moment).
  const double t = ab.dot((com - pb).head<2>()) / ab.squaredNorm();
  const Vec2 normal(-ab.y(), ab.x());
  const double off = normal.normalized().dot((com - pb).head<2>());
  if (std::abs(off) > 2e-3 || t <= 0.0 || t >= 1.0) return out;
  out.balanced = true;
  out.share_a = t;
  const double W = kin_->totalMass() * kGravity;
  const Vec3 u = (pa - pb).normalized();
  const Vec3 g_B = R.transpose() * Vec3(0, 0, -1);
  const int legs[2] = {a, b};
  Vec3 qleg[2], grav[2];
  Mat3 JtR[2];  // J^T R^T: world force on the foot -> joint torque
  for (int k = 0; k < 2; ++k) {
    qleg[k] = kin_->legJoints(legs[k], q);
    grav[k] = kin_->legGravityTorque(legs[k], qleg[k], g_B, kGravity);
    JtR[k] = kin_->footJacobian(legs[k], qleg[k]).transpose() * R.transpose();
  }
  // Joint torques that hold the leg against its own weight and the ground's push f.
  auto torques = [&](int k, const Vec3& f) -> Vec3 { return -grav[k] - JtR[k] * f; };
  auto forces = [&](double s, Vec3* fa, Vec3* fb) {
    *fa = Vec3(0, 0, t * W) + s * u;
    *fb = Vec3(0, 0, (1.0 - t) * W) - s * u;
  };
  auto inCone = [&](const Vec3& f) { return f.z() >= 0.0 && f.head<2>().norm() <= L.friction * f.z() + 1e-9; };
  // The largest |torque| / limit: convex in s (a maximum of absolute values of affine functions),
  // and the cones' feasible s form an interval: a coarse scan, then a fine one around its best.
  auto cost = [&](double s, int* worst) {
    Vec3 fa, fb;
    forces(s, &fa, &fb);
    if (!inCone(fa) || !inCone(fb)) return std::numeric_limits<double>::infinity();
    double m = 0.0;
    for (int k = 0; k < 2; ++k) {
      const Vec3 tau = torques(k, k == 0 ? fa : fb);
      for (int j = 0; j < 3; ++j)
        if (std::abs(tau[j]) > m) m = std::abs(tau[j]), *worst = kin_->jointIndices(legs[k])[j];
    }
    return m / L.effort_limit;
  };
  double best = std::numeric_limits<double>::infinity(), best_s = 0.0;
  int worst = -1;
  const double span = W, coarse = span / 50.0;
  for (int i = -50; i <= 50; ++i) {
    int w = -1;
    const double c = cost(i * coarse, &w);
    if (c < best) best = c, best_s = i * coarse, worst = w;
  }
  if (!std::isfinite(best)) return out;  // the cones hold no squeeze the scan saw (not with the weight vertical)
  const double centre = best_s;
  for (int i = -50; i <= 50; ++i) {
    int w = -1;
    const double s = centre + i * coarse / 50.0;
    const double c = cost(s, &w);
    if (c < best) best = c, best_s = s, worst = w;
  }
  out.torque_ratio = best;
  out.worst_joint = worst;
  forces(best_s, &out.force_W[0], &out.force_W[1]);
  for (int k = 0; k < 2; ++k) out.torque[k] = torques(k, out.force_W[k]);
  return out;
}

StageSupport PlanReachChecker::checkSupport(const plan::Stage& before, const plan::Stage& stage,
                                            const terrain::SurfaceMap& map, const SupportLimits& L) const {
  const int n = kin_->numLegs();
  if (static_cast<int>(stage.feet.size()) != n || static_cast<int>(before.feet.size()) != n)
    throw Error("plan support: a stage has " + std::to_string(stage.feet.size()) + " feet, the robot " +
                std::to_string(n));
  if (L.effort_limit <= 0 || L.friction <= 0 || L.max_pitch < 0 || L.max_leg < 0 || L.pitch_step <= 0 || L.fore_aft_step <= 0 || L.height_step <= 0 ||
      L.height_max < L.height_min)
    throw Error("plan support: limits and search steps must be positive and height_max >= height_min");
  StageSupport out;
  std::vector<int> stay;
  for (int i = 0; i < n; ++i)
    if ((stage.feet[i].center_W - before.feet[i].center_W).norm() <= kMoved && stage.feet[i].mode == before.feet[i].mode)
      stay.push_back(i);
  if (n != 4 || stay.size() != 2 || !diagonal(*kin_, stay[0], stay[1]) ||
      stage.feet[stay[0]].mode != plan::ContactMode::Ground || stage.feet[stay[1]].mode != plan::ContactMode::Ground)
    return out;
  if (!kin_->isFront(stay[0])) std::swap(stay[0], stay[1]);
  out.applicable = true;
  out.stance = {stay[0], stay[1]};
  out.torque_ratio = std::numeric_limits<double>::infinity();

  Vec3 centre = Vec3::Zero(), fore = Vec3::Zero(), hind = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    centre += stage.feet[i].center_W;
    (kin_->isFront(i) ? fore : hind) += stage.feet[i].center_W;
  }
  centre /= n;
  const Vec3 axis = 0.5 * (fore - hind);
  const double yaw = stage.base ? stage.base->yaw : std::atan2(axis.y(), axis.x());
  const double slope = std::atan2(-axis.z(), axis.head<2>().norm());
  const Vec3 fwd(std::cos(yaw), std::sin(yaw), 0.0), left(-std::sin(yaw), std::cos(yaw), 0.0);
  // Where the standing diagonal's line runs: the lateral shift that puts the centre of mass over it.
  const Vec2 pa = stage.feet[stay[0]].center_W.head<2>(), pb = stage.feet[stay[1]].center_W.head<2>();
  Vec2 normal(-(pa - pb).y(), (pa - pb).x());
  normal.normalize();
  const double lat_gain = normal.dot(left.head<2>());
  if (std::abs(lat_gain) < 0.1) return out;  // a diagonal along the heading's normal: not a trot's

  VecX q = kin_->defaultJointPos();
  // The standing legs must reach their feet; the stepping ones take their new targets, or the
  // nearest place on their branch (their mass counts in the centre of mass either way).
  auto solveLegs = [&](const Iso3& T_WB, bool* stepping_reach) {
    *stepping_reach = true;
    const Iso3 T_BW = T_WB.inverse();
    for (int i = 0; i < n; ++i) {
      const Vec3 p_B = T_BW * stage.feet[i].center_W;
      const robot::LegIk ik = kin_->inverse(i, p_B);
      const bool reach = ik.reachable && (kin_->footPosition(i, ik.q) - p_B).norm() <= 1e-3;
      const bool stands = i == stay[0] || i == stay[1];
      if (stands && !reach) return false;
      if (stands && L.max_leg > 0 && (kin_->linkPoses(i, ik.q)[1].translation() - p_B).norm() > L.max_leg) return false;
      if (!stands) *stepping_reach = *stepping_reach && reach;
      kin_->setLegJoints(i, ik.q, &q);
    }
    return true;
  };
  out.torque_ratio_reaching = std::numeric_limits<double>::infinity();
  const double pmin = std::max(-L.max_pitch, slope - L.pitch_range), pmax = std::min(L.max_pitch, slope + L.pitch_range);
  const int np = static_cast<int>(std::floor((pmax - pmin) / L.pitch_step + 1e-9));
  const int nx = static_cast<int>(std::floor(L.fore_aft_range / L.fore_aft_step + 1e-9));
  const int nz = static_cast<int>(std::floor((L.height_max - L.height_min) / L.height_step + 1e-9));
  for (int ip = 0; ip <= np; ++ip) {
    const double pitch = pmin + ip * L.pitch_step;
    const Mat3 R = quatFromRpy(0.0, pitch, yaw).toRotationMatrix();
    for (int ix = -nx; ix <= nx; ++ix) {
      const double dx = ix * L.fore_aft_step;
      for (int iz = 0; iz <= nz; ++iz) {
        const double hz = L.height_min + iz * L.height_step;
        Iso3 T_WB = Iso3::Identity();
        T_WB.linear() = R;
        // The centre of mass follows the base sideways almost one for one (the legs re-solve
        // under it): a few steps of the lateral shift, at unit slope, put it over the line.
        double lat = 0.0;
        bool ok = false, stepping_reach = false;
        for (int it = 0; it < 4; ++it) {
          T_WB.translation() = centre + dx * fwd + lat * left + Vec3(0.0, 0.0, hz);
          if (!solveLegs(T_WB, &stepping_reach)) break;
          const Vec3 com = T_WB * kin_->centerOfMass(q);
          const double off = normal.dot(com.head<2>() - pb);
          if (std::abs(off) < 5e-4) {
            ok = true;
            break;
          }
          lat -= off / lat_gain;
        }
        if (!ok) continue;
        if (!clear(body_points_B_, T_WB, map) || !legClear(stay[0], kin_->legJoints(stay[0], q), T_WB, map) ||
            !legClear(stay[1], kin_->legJoints(stay[1], q), T_WB, map))
          continue;
        const DiagonalStatics st = diagonalStatics(T_WB, q, stay[0], stay[1], L);
        if (!st.balanced) continue;
        out.balanced = true;
        if (st.worst_joint < 0) continue;
        if (stepping_reach) out.torque_ratio_reaching = std::min(out.torque_ratio_reaching, st.torque_ratio);
        if (st.torque_ratio >= out.torque_ratio) continue;
        out.torque_ratio = st.torque_ratio;
        out.worst_joint = st.worst_joint;
        out.hind_share = 1.0 - st.share_a;
        out.pitch = pitch;
        out.height = hz;
        out.fore_aft = dx;
        out.lateral = lat;
        out.stepping_reach = stepping_reach;
      }
    }
  }
  return out;
}

std::vector<StageSupport> PlanReachChecker::checkSupport(const plan::ContactPlan& plan, const terrain::SurfaceMap& map,
                                                         const SupportLimits& limits) const {
  std::vector<StageSupport> out(plan.stages.size());
  for (std::size_t k = 1; k < plan.stages.size(); ++k)
    out[k] = checkSupport(plan.stages[k - 1], plan.stages[k], map, limits);
  return out;
}

std::vector<TrialSupport> checkSuiteSupport(const Suite& suite, const robot::Robot& robot, int threads,
                                            const SupportLimits& limits) {
  const PlanReachChecker checker(robot);
  std::vector<TrialSupport> out(suiteTrials(suite).size());
  forEachTrialPlan(suite, robot, threads,
                   [&](std::size_t k, SuiteTrialPlan t, const terrain::Terrain& tr, const plan::ContactPlan& p) {
                     static_cast<SuiteTrialPlan&>(out[k]) = std::move(t);
                     out[k].stages = checker.checkSupport(p, tr.surface, limits);
                   });
  return out;
}

}  // namespace gecco::eval
