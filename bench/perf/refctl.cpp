// The reference controllers' per-step cost (one thread): contact-trot's step for a standing robot
// with and without the reach placement active (items: controller steps; the runner makes one per
// environment and policy step), and the placement's pose search alone.
#include <benchmark/benchmark.h>

#include "gecco/policy/reference/common.hpp"
#include "gecco/policy/reference/contact_trot.hpp"
#include "gecco/policy/reference/leg_kinematics.hpp"
#include "gecco/robot/config.hpp"

namespace ref = gecco::policy::reference;
using gecco::Vec3;
using gecco::VecX;

namespace {

const ref::QuadrupedKinematics& kin() {
  static const gecco::robot::Robot robot = gecco::robot::loadRobot(std::string(GECCO_SOURCE_DIR) + "/robots/anymal_c/robot.yaml");
  static const ref::QuadrupedKinematics k(robot);
  return k;
}

// A standing robot whose front targets lie `drop` m below its feet (0.35: out of reach, the
// placement searches every step).
ref::ContactTrotInput standing(double drop) {
  ref::ContactTrotInput in;
  const int n = kin().numLegs();
  in.q = kin().defaultJointPos();
  in.qd = VecX::Zero(in.q.size());
  in.contact.assign(n, true);
  in.satisfied.assign(n, true);
  for (int i = 0; i < n; ++i) {
    in.foot_B.push_back(kin().footPosition(i, kin().legJoints(i, in.q)));
    in.error_B.push_back(Vec3(0.1, 0, kin().isFront(i) ? -drop : 0.0));
  }
  return in;
}

void BM_ContactTrotStep(benchmark::State& st, bool placement, double drop) {
  ref::ContactTrotParams p;
  p.reach_placement = placement;
  ref::ContactTrotController c(kin(), p);
  const ref::ContactTrotInput in = standing(drop);
  for (auto _ : st) benchmark::DoNotOptimize(c.step(in));
  st.SetItemsProcessed(st.iterations());
}

// The search's pitch range, nose up and nose down: 0.5 / 0.5 rad, the controller's default (41
// pitches); 0.7 / 0.5 rad, policies/contact_ref_stairs.yaml (49).
void BM_ReachPlacementSearch(benchmark::State& st, double up, double down) {
  ref::ReachQuery q = ref::defaultReachQuery(kin());
  q.max_pitch = down;
  q.max_pitch_up = up;
  for (int i = 0; i < kin().numLegs(); ++i)
    if (kin().isFront(i)) q.feet_H[i].z() -= 0.35;
  for (auto _ : st) benchmark::DoNotOptimize(ref::reachPlacement(q));
  st.SetItemsProcessed(st.iterations());
}

}  // namespace

BENCHMARK_CAPTURE(BM_ContactTrotStep, level, false, 0.0);
BENCHMARK_CAPTURE(BM_ContactTrotStep, placement_idle, true, 0.0);
BENCHMARK_CAPTURE(BM_ContactTrotStep, placement_searching, true, 0.35);
BENCHMARK_CAPTURE(BM_ReachPlacementSearch, pitch_0_5, 0.5, 0.5);
BENCHMARK_CAPTURE(BM_ReachPlacementSearch, up_0_7_down_0_5, 0.7, 0.5);

BENCHMARK_MAIN();
