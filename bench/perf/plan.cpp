// Contact plans: how fast the evaluation planner builds a trial's plan, how many tracker updates
// (one per environment and policy step) a core does, and how many stages the reach check
// (`gecco-bench plan reach`) gets through.
#include <benchmark/benchmark.h>

#include "gecco/eval/plan_reach.hpp"
#include "gecco/plan/evaluation_planner.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/plan/tracker.hpp"
#include "gecco/terrain/terrain.hpp"

using namespace gecco;

static void BM_EvaluationPlan(benchmark::State& st, const char* name) {
  const auto spec = terrain::loadTerrainSpec(name);
  const TrialKey key{1, name, 0, 0};
  const auto t = terrain::generate(spec, key);
  for (auto _ : st) benchmark::DoNotOptimize(plan::planForTrial(key, t.course, t.surface));
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK_CAPTURE(BM_EvaluationPlan, flat, "flat");
BENCHMARK_CAPTURE(BM_EvaluationPlan, stepping_stones, "stepping_stones");
BENCHMARK_CAPTURE(BM_EvaluationPlan, stairs_up, "stairs_up");

static void BM_TrackerUpdate(benchmark::State& st) {
  const auto t = terrain::generate(terrain::loadTerrainSpec("flat"), TrialKey{1, "flat", 0, 0});
  const auto p = plan::planForTrial(TrialKey{1, "flat", 0, 0}, t.course, t.surface);
  plan::ContactTracker tr(p);
  std::vector<Vec3> feet(4);
  std::vector<bool> contact(4, true);
  long i = 0;
  for (auto _ : st) {
    // Feet on their targets: the plan progresses, which exercises every branch.
    const auto& o = tr.output();
    for (std::size_t f = 0; f < 4; ++f) feet[f] = o.target_W.empty() ? Vec3::Zero() : o.target_W[f];
    benchmark::DoNotOptimize(tr.update(feet, contact, Vec3(0, 0, 0.55), Quat::Identity()));
    if (tr.output().finished || ++i % 5000 == 0) tr.reset();
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_TrackerUpdate);

// A trial's trot plan on a terrain, and the checker.
struct CheckedPlan {
  robot::Robot robot;
  eval::PlanReachChecker checker;
  terrain::Terrain terrain;
  plan::ContactPlan plan;
  static plan::EvaluationPlannerParams trot() {
    plan::EvaluationPlannerParams params;
    params.gait = plan::Gait::Trot;
    return params;
  }
  explicit CheckedPlan(const char* name)
      : robot(robot::loadRobot(std::string(GECCO_SOURCE_DIR) + "/robots/anymal_c/robot.yaml")),
        checker(robot),
        terrain(terrain::generate(terrain::loadTerrainSpec(name), TrialKey{1, name, 0, 0})),
        plan(plan::planForTrial(TrialKey{1, name, 0, 0}, terrain.course, terrain.surface, trot())) {}
};

// Per stage of a trial's plan, cycling through the plan (items: stages checked).
static void BM_PlanReachStage(benchmark::State& st, const char* name) {
  const CheckedPlan c(name);
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(c.checker.checkStage(c.plan.stages[k], c.terrain.surface));
    k = (k + 1) % c.plan.stages.size();
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK_CAPTURE(BM_PlanReachStage, flat, "flat")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanReachStage, stairs_up, "stairs_up")->Unit(benchmark::kMillisecond);

// Per trot stage of a trial's plan (items: stages checked; the first stage has no predecessor).
static void BM_PlanSupportStage(benchmark::State& st, const char* name) {
  const CheckedPlan c(name);
  const eval::SupportLimits limits;
  std::size_t k = 1;
  for (auto _ : st) {
    benchmark::DoNotOptimize(c.checker.checkSupport(c.plan.stages[k - 1], c.plan.stages[k], c.terrain.surface, limits));
    k = k + 1 < c.plan.stages.size() ? k + 1 : 1;
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK_CAPTURE(BM_PlanSupportStage, flat, "flat")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanSupportStage, stairs_up, "stairs_up")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
