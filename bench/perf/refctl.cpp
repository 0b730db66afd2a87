// The reference controllers' per-step cost (one thread): contact_ref's step for a standing robot,
// and contact_ref_stairs' with its reach placement idle and searching (items: controller steps; the runner makes one per
// environment and policy step), and the placement's pose search alone.
#include <benchmark/benchmark.h>

#include "gecco/policy/reference/contact_ref.hpp"
#include "gecco/policy/reference/trot_core.hpp"
#include "gecco/robot/leg_kinematics.hpp"
#include "gecco/robot/config.hpp"

namespace ref = gecco::policy::reference;
using gecco::Vec3;
using gecco::VecX;

namespace {

const gecco::robot::QuadrupedKinematics& kin() {
  static const gecco::robot::Robot robot = gecco::robot::loadRobot(std::string(GECCO_SOURCE_DIR) + "/robots/anymal_c/robot.yaml");
  static const gecco::robot::QuadrupedKinematics k(robot);
  return k;
}

// A standing robot whose front targets lie `drop` m below its feet (0.35: out of reach, the
// placement searches every step).
ref::ReferenceInput standing(double drop) {
  ref::ReferenceInput in;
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

template <class Controller>
void BM_ContactRefStep(benchmark::State& st, double drop) {
  Controller c(kin(), ref::ContactRefParams{}, ref::ControlTiming{0.02, 9.81});
  const ref::ReferenceInput in = standing(drop);
  for (auto _ : st) benchmark::DoNotOptimize(c.step(in));
  st.SetItemsProcessed(st.iterations());
}
void BM_ContactRefLevel(benchmark::State& st) { BM_ContactRefStep<ref::ContactRefController>(st, 0.0); }
void BM_StairsIdle(benchmark::State& st) { BM_ContactRefStep<ref::ContactRefStairsController>(st, 0.0); }
void BM_StairsSearching(benchmark::State& st) { BM_ContactRefStep<ref::ContactRefStairsController>(st, 0.35); }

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

BENCHMARK(BM_ContactRefLevel);
BENCHMARK(BM_StairsIdle);
BENCHMARK(BM_StairsSearching);
BENCHMARK_CAPTURE(BM_ReachPlacementSearch, pitch_0_5, 0.5, 0.5);
BENCHMARK_CAPTURE(BM_ReachPlacementSearch, up_0_7_down_0_5, 0.7, 0.5);

BENCHMARK_MAIN();
