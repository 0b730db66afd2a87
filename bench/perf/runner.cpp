// The runner's physics steps per second against bare Bullet stepping of the same robot, terrain and
// motion, measured in the same run, and the speed-up from a second worker thread; and Bullet against
// MuJoCo on the same trials in one run (BM_Engines*).
//
// Every episode's World is built with profile_physics, so the time spent inside Bullet's
// stepSimulation is known for the very trials the runner ran: harness overhead =
// 1 - (time in stepSimulation) / (threads x wall time of the run); busy_overhead_pct is the same
// over the workers' CPU time instead (without waiting and descheduled time). Items per second is
// wall-clock physics steps per second (the thread-scaling figure: /2 over /1). Run it on a quiet
// machine; cpu_per_thread_pct and loadavg_1min say whether it was. A trial is the real IsaacLab flat policy
// (ONNX, LSTM actuator, or PD to separate the network's cost) walking at 0.5 m/s for 10 s (2000
// physics steps); success is disabled so that every trial runs its full length.
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "gecco/eval/episode.hpp"
#include "gecco/eval/runner.hpp"
#include "gecco/eval/suite.hpp"

using namespace gecco;
using namespace gecco::eval;
namespace fs = std::filesystem;

namespace {

/// The whole process so far: CPU seconds (user + system), and minor page faults (memory the
/// allocator gave back to the kernel and took again: Worlds are built and torn down per trial).
struct Usage {
  double cpu_seconds;
  long minor_faults;
};
Usage processUsage() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return {static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
              1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec),
          u.ru_minflt};
}

/// The shipped IsaacLab flat policy file, or the same with a PD actuator (Kp 80, Kd 2: it walks too,
/// see README "The real policy walks"), which separates the actuator network's cost from the harness's.
std::string policyFile(const fs::path& dir, bool pd) {
  const std::string shipped = std::string(GECCO_SOURCE_DIR) + "/policies/isaaclab_anymal_c_flat.yaml";
  if (!pd) return shipped;
  const fs::path p = dir / "isaaclab_flat_pd.yaml";
  std::ofstream(p) << "name: isaaclab_flat_pd\nkind: onnx\n"
                   << "checkpoint: ${GECCO_SHARED_DIR}/checkpoints/isaaclab_anymal_c_flat/physx_anymal.onnx\n"
                   << "layout: " << GECCO_SOURCE_DIR << "/policies/layouts/isaaclab_velocity_flat_48.yaml\n"
                   << "command: velocity\naction: {scale: 0.5, offset: default_pose}\n"
                   << "joint_order: [LF_HAA, LH_HAA, RF_HAA, RH_HAA, LF_HFE, LH_HFE, RF_HFE, RH_HFE, LF_KFE, "
                      "LH_KFE, RF_KFE, RH_KFE]\n"
                   << "actuator: {type: pd, kp: 80, kd: 2, effort_limit: 80}\n";
  return p.string();
}

// A trial is 10 s: what a successful trial at the suites' 0.5 m/s takes for 5 m.
Suite benchSuite(const std::string& terrain, int trials, int batch, bool pd, const std::string& engine = "bullet") {
  setenv("GECCO_SHARED_DIR", GECCO_SHARED_DIR, 0);
  const fs::path dir = fs::temp_directory_path() / "gecco_perf_runner";
  fs::create_directories(dir);
  const fs::path p = dir / ("suite_" + terrain + (pd ? "_pd" : "") + "_" + std::to_string(batch) + "_" + engine + ".yaml");
  std::ofstream(p) << "name: perf\nseed: 1\nseeds: 1\ntrials: " << trials << "\nrobot: " << GECCO_SOURCE_DIR
                   << "/robots/anymal_c/robot.yaml\nterrains: [" << terrain << "]\npolicies:\n  isaac: "
                   << policyFile(dir, pd) << "\n"
                   << "engine: " << engine << "\ntime_limit: 10.0\nsuccess_distance: 1000\nbatch_size: " << batch
                   << "\nvelocity_command:\n  speed: 0.5\n";
  return loadSuite(p);
}

void runnerBench(benchmark::State& state, const std::string& terrain, bool pd = false) {
  const int threads = static_cast<int>(state.range(0));
  // The paper suite's batch is 16 (bench/paper.yaml), the smoke suite's 8.
  const int batch = static_cast<int>(state.range(1));
  // Twelve batches per worker: refills and the tail of the last batch included, as in a real run,
  // but not as a large share of it. The tail is where one worker waits for the other to finish its
  // last batch; in a 27,000-trial run it is nothing, in a run of two batches per worker it was up to
  // 10 % of the workers' time (this machine's two vCPUs do not always run at the same speed).
  const int trials = 12 * batch * threads;
  const Suite suite = benchSuite(terrain, trials, batch, pd);
  EpisodeSettings settings;
  settings.world.profile_physics = true;
  // Loading the robot, terrains and policies happens once per run, not per trial: outside the timing.
  SuiteEnvironmentFactory factory(suite, settings);
  double wall = 0.0, cpu = 0.0;
  long faults = 0;
  double load = -1.0;
  getloadavg(&load, 1);
  for (auto _ : state) {
    RunnerOptions o;
    o.threads = threads;
    o.batch_size = suite.batch_size;
    const Usage u0 = processUsage();
    const auto t0 = std::chrono::steady_clock::now();
    runTrials(enumerateTrials(suite), factory, o);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const Usage u1 = processUsage();
    cpu += u1.cpu_seconds - u0.cpu_seconds;
    faults += u1.minor_faults - u0.minor_faults;
  }
  const auto t = factory.totals();
  const long long steps = t.physics_steps;
  const double bullet = t.physics_seconds, actuator = t.actuator_seconds;
  state.SetItemsProcessed(steps);
  // Bullet's share of the workers' time; the rest is the harness (actuator, state, observation,
  // policy, tracker, terminations, episode set-up, scheduling).
  // Wall time on both sides (cheap clocks); run it on a quiet machine, or the time other processes
  // take from the workers counts as overhead.
  state.counters["bullet_steps_per_s"] = static_cast<double>(steps) / bullet * threads;
  state.counters["harness_overhead_pct"] = 100.0 * (1.0 - bullet / (wall * threads));
  // The same without the actuator network (which a bare-Bullet loop of this robot would need too).
  state.counters["overhead_excl_actuator_pct"] = 100.0 * (1.0 - (bullet + actuator) / (wall * threads));
  // The same over the time the workers were on a CPU (process CPU time): without the time a worker
  // waited for the other at the end, or was descheduled. What is left is the harness's own cost.
  state.counters["busy_overhead_pct"] = 100.0 * (1.0 - bullet / cpu);
  // Is the measurement trustworthy? The workers' CPU time over their wall time: well below 100 %
  // means other processes took cores from them (or threads idled), which inflates the overhead and
  // spoils the thread scaling. The 1-minute load average at the start says the same from outside
  // (about the number of threads on a quiet machine, since the previous benchmark just ran).
  state.counters["cpu_per_thread_pct"] = 100.0 * cpu / (wall * threads);
  state.counters["loadavg_1min"] = load;
  state.counters["batch"] = batch;
  state.counters["page_faults_per_trial"] = static_cast<double>(faults) / static_cast<double>(state.iterations() * trials);
}

void BM_RunnerFlat(benchmark::State& s) { runnerBench(s, "flat"); }
void BM_RunnerFlatPd(benchmark::State& s) { runnerBench(s, "flat", true); }
void BM_RunnerStairs(benchmark::State& s) { runnerBench(s, "stairs_up"); }
void BM_RunnerStones(benchmark::State& s) { runnerBench(s, "stepping_stones"); }

// Bullet and MuJoCo (its defaults: Euler, pyramidal cone, Newton) on the same trials, in one run, one
// worker thread: each engine's physics steps per second inside its own step (profile_physics), their
// ratio, and the harness overhead on each (1 - time in the engine's step / wall time). Both engines'
// runs alternate within one benchmark so that a change of the shared machine's speed hits both.
void engineRatioBench(benchmark::State& state, const std::string& terrain) {
  const int trials = static_cast<int>(state.range(0)), batch = 8;
  const Suite bullet = benchSuite(terrain, trials, batch, false, "bullet");
  const Suite mujoco = benchSuite(terrain, trials, batch, false, "mujoco");
  EpisodeSettings settings;
  settings.world.profile_physics = true;
  SuiteEnvironmentFactory fb(bullet, settings), fm(mujoco, settings);
  double wall_b = 0.0, wall_m = 0.0, cpu_b = 0.0, cpu_m = 0.0;
  double load = -1.0;
  getloadavg(&load, 1);
  auto timed = [](const Suite& s, SuiteEnvironmentFactory& f, double& wall, double& cpu) {
    RunnerOptions o;
    o.threads = 1;
    o.batch_size = s.batch_size;
    const Usage u0 = processUsage();
    const auto t0 = std::chrono::steady_clock::now();
    runTrials(enumerateTrials(s), f, o);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu += processUsage().cpu_seconds - u0.cpu_seconds;
  };
  for (auto _ : state) {
    timed(bullet, fb, wall_b, cpu_b);
    timed(mujoco, fm, wall_m, cpu_m);
  }
  const auto tb = fb.totals(), tm = fm.totals();
  const double b_sps = static_cast<double>(tb.physics_steps) / tb.physics_seconds;
  const double m_sps = static_cast<double>(tm.physics_steps) / tm.physics_seconds;
  state.SetItemsProcessed(tb.physics_steps + tm.physics_steps);
  state.counters["bullet_steps_per_s"] = b_sps;
  state.counters["mujoco_steps_per_s"] = m_sps;
  state.counters["mujoco_over_bullet"] = m_sps / b_sps;
  state.counters["bullet_harness_overhead_pct"] = 100.0 * (1.0 - tb.physics_seconds / wall_b);
  state.counters["mujoco_harness_overhead_pct"] = 100.0 * (1.0 - tm.physics_seconds / wall_m);
  // Runner steps per second with everything (policy, actuator, harness) on each engine.
  state.counters["bullet_runner_steps_per_s"] = static_cast<double>(tb.physics_steps) / wall_b;
  state.counters["mujoco_runner_steps_per_s"] = static_cast<double>(tm.physics_steps) / wall_m;
  // Trials that fall end early, so the engines' step counts differ off flat ground; a MuJoCo trial
  // also compiles its terrain's model, which counts as harness time and weighs more in short trials.
  state.counters["bullet_steps"] = static_cast<double>(tb.physics_steps);
  state.counters["mujoco_steps"] = static_cast<double>(tm.physics_steps);
  // The run's CPU time over its wall time: well below 100 % means other processes took the core.
  state.counters["bullet_cpu_per_wall_pct"] = 100.0 * cpu_b / wall_b;
  state.counters["mujoco_cpu_per_wall_pct"] = 100.0 * cpu_m / wall_m;
  state.counters["loadavg_1min"] = load;
}

void BM_EnginesFlat(benchmark::State& s) { engineRatioBench(s, "flat"); }
void BM_EnginesRough(benchmark::State& s) { engineRatioBench(s, "rough"); }

}  // namespace

BENCHMARK(BM_RunnerFlat)->ArgsProduct({{1, 2}, {16, 8}})->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_RunnerFlatPd)->ArgsProduct({{1, 2}, {16, 8}})->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_RunnerStairs)->ArgsProduct({{1, 2}, {16, 8}})->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_RunnerStones)->ArgsProduct({{1, 2}, {16, 8}})->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(1);
// 16 trials of up to 10 s per engine: 32,000 physics steps each on flat ground, where nothing falls;
// rough is the heightfield case (trials that fall end early, on each engine at its own time).
BENCHMARK(BM_EnginesFlat)->Arg(16)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_EnginesRough)->Arg(16)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_MAIN();
