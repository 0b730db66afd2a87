#include "gecco/eval/plan_reach.hpp"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "gecco/core/error.hpp"
#include "gecco/eval/episode.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/terrain/terrain.hpp"
#include "gecco/robot/leg_kinematics.hpp"

#include "suite_plans.hpp"

namespace gecco::eval {
namespace {

constexpr double kFootZone = 0.07;  // m around the foot point left out of the leg's link samples

// A lattice over a box of full extents `size` centred in its frame, faces included.
void boxLattice(const Iso3& T, const Vec3& size, int nx, int ny, int nz, std::vector<Vec3>* out) {
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        const Vec3 u(nx > 1 ? double(i) / (nx - 1) - 0.5 : 0.0, ny > 1 ? double(j) / (ny - 1) - 0.5 : 0.0,
                     nz > 1 ? double(k) / (nz - 1) - 0.5 : 0.0);
        out->push_back(T * Vec3(u.cwiseProduct(size)));
      }
}

// Samples `spacing` apart or closer along every side, so that a nosing cannot pass between them.
std::vector<Vec3> sampleShapes(const std::vector<robot::Shape>& shapes, double spacing) {
  std::vector<Vec3> pts;
  auto n = [&](double len) { return std::max(2, static_cast<int>(std::ceil(len / spacing)) + 1); };
  for (const auto& s : shapes) {
    switch (s.type) {
      case robot::ShapeType::Box:
        boxLattice(s.T_BS, s.size, n(s.size.x()), n(s.size.y()), n(s.size.z()), &pts);
        break;
      case robot::ShapeType::Cylinder: {
        // Its bounding box: conservative by the corners, at most (sqrt 2 - 1) x the radius.
        const Vec3 bb(2 * s.size.x(), 2 * s.size.x(), s.size.y());
        boxLattice(s.T_BS, bb, n(bb.x()), n(bb.y()), n(bb.z()), &pts);
        break;
      }
      case robot::ShapeType::Sphere:
        for (int a = 0; a < 3; ++a)
          for (double sg : {-1.0, 1.0}) pts.push_back(s.T_BS * Vec3(sg * s.size.x() * Vec3::Unit(a)));
        break;
      case robot::ShapeType::ConvexHull:
        for (const auto& p : s.points) pts.push_back(s.T_BS * p);
        break;
    }
  }
  return pts;
}

}  // namespace

int PlanReach::unreachable() const {
  return static_cast<int>(std::count_if(stages.begin(), stages.end(), [](const StageReach& s) { return !s.reachable; }));
}

int PlanReach::firstUnreachable() const {
  for (std::size_t i = 0; i < stages.size(); ++i)
    if (!stages[i].reachable) return static_cast<int>(i);
  return -1;
}

PlanReachChecker::PlanReachChecker(const robot::Robot& robot, ReachSearch search)
    : kin_(std::make_unique<robot::QuadrupedKinematics>(robot)), search_(search) {
  if (search_.pitch_step <= 0 || search_.fore_aft_step <= 0 || search_.height_step <= 0 ||
      search_.height_max < search_.height_min)
    throw Error("plan reach: search steps must be positive and height_max >= height_min");
  for (const auto& f : robot.config.feet) foot_radius_ = std::max(foot_radius_, f.radius);
  for (const auto& name : robot.config.termination_bodies) {
    const int b = robot.model.bodyIndex(name);
    if (b != 0)
      throw Error("plan reach: termination body '" + name +
                  "' is not the base; only the base's shape is fixed in the base frame");
    const auto pts = sampleShapes(robot.model.bodies[0].collisions, 0.05);
    body_points_B_.insert(body_points_B_.end(), pts.begin(), pts.end());
  }
  // The legs' links, without the foot's own contact region (the sphere stands on the surface, and
  // the lower end of the shin tube sits on it).
  link_points_.resize(static_cast<std::size_t>(kin_->numLegs()));
  for (int i = 0; i < kin_->numLegs(); ++i) {
    const auto T0 = kin_->linkPoses(i, Vec3::Zero());
    const Vec3 foot_K = T0[2].inverse() * kin_->footPosition(i, Vec3::Zero());
    for (int k = 0; k < 3; ++k) {
      auto pts = sampleShapes(robot.model.bodies[kin_->linkBodies(i)[k]].collisions, 0.05);
      if (k == 2)
        pts.erase(std::remove_if(pts.begin(), pts.end(),
                                 [&](const Vec3& p) { return (p - foot_K).norm() < kFootZone; }),
                  pts.end());
      link_points_[i][k] = std::move(pts);
    }
  }
}

PlanReachChecker::~PlanReachChecker() = default;

bool PlanReachChecker::clear(const std::vector<Vec3>& pts_B, const Iso3& T_WB, const terrain::SurfaceMap& map) const {
  for (const Vec3& q : pts_B) {
    const Vec3 w = T_WB * q;
    const auto h = map.heightAt(w.x(), w.y());
    if (h && w.z() < *h + search_.body_clearance) return false;
  }
  return true;
}

bool PlanReachChecker::legClear(int leg, const Vec3& q_leg, const Iso3& T_WB, const terrain::SurfaceMap& map) const {
  const auto T = kin_->linkPoses(leg, q_leg);
  for (int k = 0; k < 3; ++k)
    if (!clear(link_points_[leg][k], T_WB * T[k], map)) return false;
  return true;
}

StageReach PlanReachChecker::checkStage(const plan::Stage& stage, const terrain::SurfaceMap& map) const {
  const int n = kin_->numLegs();
  if (static_cast<int>(stage.feet.size()) != n)
    throw Error("plan reach: a stage has " + std::to_string(stage.feet.size()) + " feet, the robot " +
                std::to_string(n));
  const ReachSearch& S = search_;

  // Each foot's candidate places: its region's centre and two rings, on the centre's surface.
  std::vector<std::vector<Vec3>> cand(n);
  Vec3 centre = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const plan::FootTarget& t = stage.feet[i];
    centre += t.center_W;
    const bool ground = t.mode == plan::ContactMode::Ground;
    const auto h0 = ground ? map.heightAt(t.center_W.x(), t.center_W.y()) : std::nullopt;
    for (int ring = 0; ring < 3; ++ring) {
      const int m = ring == 0 ? 1 : 8;
      const double rho = 0.5 * ring * S.region_use * t.radius;
      for (int k = 0; k < m; ++k) {
        const double a = 2.0 * M_PI * k / m;
        Vec3 p = t.center_W + Vec3(rho * std::cos(a), rho * std::sin(a), 0.0);
        if (ground) {
          // The foot stands on the surface under the point, and that must be the centre's surface.
          const auto h = map.heightAt(p.x(), p.y());
          if (!h || !h0 || std::abs(*h - *h0) > 0.01) continue;
          p.z() = *h + foot_radius_;
          if ((p - t.center_W).norm() > t.radius) continue;
        }
        cand[i].push_back(p);
      }
    }
  }
  centre /= n;
  // The targets' hind-to-fore axis: the heading when the stage has no base target, and the slope
  // the pitch search starts from.
  Vec3 fore = Vec3::Zero(), hind = Vec3::Zero();
  int nf = 0, nh = 0;
  for (int i = 0; i < n; ++i) (kin_->isFront(i) ? (++nf, fore) : (++nh, hind)) += stage.feet[i].center_W;
  const Vec3 axis = nf > 0 && nh > 0 ? Vec3(fore / nf - hind / nh) : Vec3::Zero();
  const double yaw = stage.base ? stage.base->yaw : std::atan2(axis.y(), axis.x());
  const double slope = std::atan2(-axis.z(), axis.head<2>().norm());
  const Vec3 fwd(std::cos(yaw), std::sin(yaw), 0.0);

  // Joint solutions of the leg's candidate places at a base pose.
  auto solutions = [&](int i, const Mat3& R, const Vec3& b, std::vector<std::pair<Vec3, Vec3>>* qs) {
    qs->clear();
    for (const Vec3& p : cand[i]) {
      const Vec3 p_B = R.transpose() * (p - b);
      const robot::LegIk ik = kin_->inverse(i, p_B);
      // The analytic inverse hangs the foot below the hip; FK(IK) catches points it cannot hang.
      if (ik.reachable && (kin_->footPosition(i, ik.q) - p_B).norm() < 1e-3) qs->emplace_back(ik.q, p);
    }
    return !qs->empty();
  };
  StageReach out;
  std::vector<bool> leg_ok(n, false);
  std::vector<std::vector<std::pair<Vec3, Vec3>>> qs(n);
  std::vector<int> chosen(n, 0);
  const int np = static_cast<int>(std::floor(S.max_pitch / S.pitch_step + 1e-9));
  const int nx = static_cast<int>(std::floor(S.fore_aft_range / S.fore_aft_step + 1e-9));
  const int nz = static_cast<int>(std::floor((S.height_max - S.height_min) / S.height_step + 1e-9));
  // The targets' own slope first, then pitches farther and farther from it: the pose found is the
  // one nearest the plan's slope (and on stairs the search ends sooner).
  const int p0 = static_cast<int>(std::lround(std::clamp(slope, -S.max_pitch, S.max_pitch) / S.pitch_step));
  for (int ip = 0; ip <= 4 * np; ++ip) {
    const int k = p0 + (ip % 2 ? 1 : -1) * ((ip + 1) / 2);
    if (std::abs(k) > np) continue;
    const double pitch = k * S.pitch_step;
    const Mat3 R = quatFromRpy(0.0, pitch, yaw).toRotationMatrix();
    for (int ix = 0; ix <= 2 * nx; ++ix) {
      const double dx = (ix % 2 ? 1.0 : -1.0) * ((ix + 1) / 2) * S.fore_aft_step;
      for (int iz = 0; iz <= nz; ++iz) {
        const double hz = S.height_min + iz * S.height_step;
        const Vec3 b = centre + dx * fwd + Vec3(0.0, 0.0, hz);
        Iso3 T_WB = Iso3::Identity();
        T_WB.linear() = R;
        T_WB.translation() = b;
        // Cheapest first: reach, then the base, then each leg's links.
        bool all = true;
        for (int i = 0; i < n; ++i) all = solutions(i, R, b, &qs[i]) && all;
        bool missing = false;
        for (int i = 0; i < n; ++i) missing = missing || (!leg_ok[i] && !qs[i].empty());
        if (!all && !missing) continue;
        if (!clear(body_points_B_, T_WB, map)) continue;
        bool every = true;
        for (int i = 0; i < n; ++i) {
          bool ok = false;
          for (std::size_t c = 0; c < qs[i].size() && !ok; ++c)
            if (legClear(i, qs[i][c].first, T_WB, map)) ok = true, chosen[i] = static_cast<int>(c);
          if (ok) leg_ok[i] = true;
          every = every && ok;
        }
        if (!all || !every) continue;
        out.reachable = true;
        out.pitch = pitch;
        out.height = hz;
        out.fore_aft = dx;
        out.p_WB = b;
        out.q_WB = Quat(R);
        out.q = kin_->defaultJointPos();
        for (int i = 0; i < n; ++i) {
          kin_->setLegJoints(i, qs[i][chosen[i]].first, &out.q);
          out.feet_W.push_back(qs[i][chosen[i]].second);
        }
        return out;
      }
    }
  }
  for (int i = 0; i < n; ++i)
    if (!leg_ok[i]) out.legs_out_of_reach.push_back(i);
  return out;
}

PlanReach PlanReachChecker::check(const plan::ContactPlan& plan, const terrain::SurfaceMap& map) const {
  for (int i = 0; i < kin_->numLegs(); ++i)
    if (i >= static_cast<int>(plan.foot_names.size()) || plan.foot_names[i] != kin_->footName(i))
      throw Error("plan reach: the plan's feet are not the robot's feet in robot.yaml order (foot " +
                  std::to_string(i) + " should be " + kin_->footName(i) + ")");
  PlanReach out;
  out.stages.reserve(plan.stages.size());
  for (const auto& st : plan.stages) out.stages.push_back(checkStage(st, map));
  return out;
}

std::vector<SuiteTrialPlan> suiteTrials(const Suite& suite) {
  std::vector<SuiteTrialPlan> out;
  for (std::size_t ti = 0; ti < suite.terrains.size(); ++ti)
    for (int s = 0; s < suite.num_seeds; ++s)
      for (int t = 0; t < suite.trials_per_seed; ++t) {
        SuiteTrialPlan r;
        r.terrain_index = static_cast<int>(ti);
        r.seed = s;
        r.trial = t;
        out.push_back(std::move(r));
      }
  return out;
}

void forEachTrialPlan(const Suite& suite, const robot::Robot& robot, int threads,
                      const std::function<void(std::size_t, SuiteTrialPlan, const terrain::Terrain&,
                                               const plan::ContactPlan&)>& fn) {
  std::vector<std::string> foot_names;
  for (const auto& f : robot.config.feet) foot_names.push_back(f.name);
  std::vector<terrain::TerrainSpec> specs;
  for (const auto& t : suite.terrains) specs.push_back(terrain::loadTerrainSpec(t.spec));
  const std::vector<SuiteTrialPlan> trials = suiteTrials(suite);
  // An arena of its own: the thread count holds for this call only, not for the whole process.
  tbb::task_arena arena(std::max(1, threads));
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, trials.size(), [&](std::size_t k) {
      SuiteTrialPlan r = trials[k];
      const auto ti = static_cast<std::size_t>(r.terrain_index);
      const TrialKey key{suite.seed, suite.terrains[ti].name, static_cast<std::uint32_t>(r.seed),
                         static_cast<std::uint32_t>(r.trial)};
      const terrain::Terrain tr = terrain::generate(specs[ti], key);
      const plan::ContactPlan p = trialPlan(suite, key, tr, foot_names);
      for (const auto& st : p.stages) r.progress.push_back(st.base ? plan::courseProgress(tr.course, st.base->p_W) : 0.0);
      fn(k, std::move(r), tr, p);
    });
  });
}

std::vector<TrialReach> checkSuitePlans(const Suite& suite, const robot::Robot& robot, int threads,
                                        const ReachSearch& search) {
  const PlanReachChecker checker(robot, search);
  std::vector<TrialReach> out(suiteTrials(suite).size());
  forEachTrialPlan(suite, robot, threads,
                   [&](std::size_t k, SuiteTrialPlan t, const terrain::Terrain& tr, const plan::ContactPlan& p) {
                     static_cast<SuiteTrialPlan&>(out[k]) = std::move(t);
                     out[k].reach = checker.check(p, tr.surface);
                   });
  return out;
}

bool PlanLengths::followsPlan(const std::string& policy) const {
  return std::find(plan_policies.begin(), plan_policies.end(), policy) != plan_policies.end();
}

PlanLengths planLengths(const Suite& suite, const robot::Robot& robot, int threads) {
  PlanLengths out;
  for (const auto& p : suite.policies)
    if (policy::loadPolicySpec(p.file).command == policy::CommandKind::ContactPlan) out.plan_policies.push_back(p.name);
  if (out.plan_policies.empty()) return out;
  const std::vector<SuiteTrialPlan> trials = suiteTrials(suite);
  std::vector<int> counts(trials.size(), 0);
  forEachTrialPlan(suite, robot, threads,
                   [&](std::size_t k, SuiteTrialPlan, const terrain::Terrain&, const plan::ContactPlan& p) {
                     counts[k] = static_cast<int>(p.stages.size());
                   });
  for (std::size_t k = 0; k < trials.size(); ++k) {
    const auto& t = trials[k];
    const std::string& name = suite.terrains[static_cast<std::size_t>(t.terrain_index)].name;
    const TrialKey key{suite.seed, name, static_cast<std::uint32_t>(t.seed), static_cast<std::uint32_t>(t.trial)};
    out.stages[{name, key.hash()}] = counts[k];
  }
  return out;
}

}  // namespace gecco::eval
