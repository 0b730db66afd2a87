// Physics steps per second of the standing ANYmal C on one thread (items per second = steps/s):
// flat box ground with the PD and the LSTM actuator, and ~200 static boxes under the robot.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "gecco/robot/config.hpp"
#include "gecco/sim/world.hpp"

using namespace gecco;
namespace fs = std::filesystem;

namespace {

const robot::Robot& anymal() {
  static const robot::Robot r = robot::loadRobot(fs::path(GECCO_SOURCE_DIR) / "robots/anymal_c/robot.yaml");
  return r;
}

robot::Robot withActuator(const std::string& type, double armature = 0.0) {
  robot::Robot r = anymal();
  r.config.actuator.type = type;
  if (type == "pd") {
    r.config.actuator.kp = 80.0;
    r.config.actuator.kd = 2.0;
  }
  if (type == "implicit_pd") {  // the MuJoCo Warp policy's drive (policies/mjw_anymal_c_flat.yaml)
    r.config.actuator.kp = 300.0;
    r.config.actuator.kd = 10.0;
  }
  r.config.joint_dynamics.armature.setConstant(armature);
  const char* env = std::getenv("GECCO_SHARED_DIR");  // overrides the build-time ../shared
  r.config.actuator.network =
      fs::path(env && *env ? env : GECCO_SHARED_DIR) / "actuators/anydrive_v3_lstm/anydrive_v3_lstm.onnx";
  return r;
}

terrain::Geometry flat() {
  terrain::Geometry g;
  terrain::Box b;
  b.center = Vec3(0, 0, -0.5);
  b.half_extents = Vec3(50, 50, 0.5);
  g.boxes.push_back(b);
  return g;
}

// A 14 x 14 grid of 0.4 m stepping boxes (196) around the robot, tops at 0 to 4 cm.
terrain::Geometry boxes() {
  terrain::Geometry g;
  for (int i = 0; i < 14; ++i)
    for (int j = 0; j < 14; ++j) {
      terrain::Box b;
      const double top = 0.01 * ((i * 7 + j * 3) % 5);
      b.half_extents = Vec3(0.2, 0.2, 0.5);
      b.center = Vec3(-2.8 + 0.4 * i + 0.2, -2.8 + 0.4 * j + 0.2, top - 0.5);
      g.boxes.push_back(b);
    }
  return g;
}

void standingSteps(benchmark::State& state, const std::string& actuator, const terrain::Geometry& g, int iterations,
                   bool rigid = false, double armature = 0.0) {
  sim::WorldOptions opt;
  opt.bullet.solver_iterations = iterations;
  if (rigid) opt.bullet.contact_stiffness = opt.bullet.contact_damping = 0.0;
  sim::World w(withActuator(actuator, armature), opt);
  w.addTerrain(g);
  const auto& cfg = w.robot().config;
  w.reset(Vec3(0, 0, cfg.spawn_height), Quat::Identity(), cfg.default_joint_pos);
  for (int k = 0; k < 400; ++k) w.step();  // land and settle first: measure standing, not falling
  for (auto _ : state) w.step();
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(w.actuator().describe().substr(0, actuator.size()) + ", " + std::to_string(iterations) + " iterations" +
                 (rigid ? ", rigid contact" : "") + (armature > 0 ? ", armature rows" : ""));
}

void BM_StandFlatPd(benchmark::State& s) { standingSteps(s, "pd", flat(), 10); }
void BM_StandFlatLstm(benchmark::State& s) { standingSteps(s, "lstm", flat(), 10); }
void BM_StandFlatPdRigidContact(benchmark::State& s) { standingSteps(s, "pd", flat(), 10, true); }
void BM_StandOn196BoxesPdRigidContact(benchmark::State& s) { standingSteps(s, "pd", boxes(), 10, true); }
void BM_StandFlatPd50Iterations(benchmark::State& s) { standingSteps(s, "pd", flat(), 50); }
void BM_StandOn196BoxesPd(benchmark::State& s) { standingSteps(s, "pd", boxes(), 10); }
void BM_StandOn196BoxesLstm(benchmark::State& s) { standingSteps(s, "lstm", boxes(), 10); }
// The joint-space rows: 12 armature rows (explicit PD), and 12 armature + 12 drive rows (implicit PD).
void BM_StandFlatPdArmature(benchmark::State& s) { standingSteps(s, "pd", flat(), 10, false, 0.06); }
void BM_StandFlatImplicitPdArmature(benchmark::State& s) { standingSteps(s, "implicit_pd", flat(), 10, false, 0.06); }

// A reset rebuilds the Bullet scene (for determinism): what one costs.
void BM_ResetFlat(benchmark::State& state) {
  sim::World w(withActuator("pd"));
  w.addTerrain(boxes());
  const auto& cfg = w.robot().config;
  for (auto _ : state) w.reset(Vec3(0, 0, cfg.spawn_height), Quat::Identity(), cfg.default_joint_pos);
  state.SetItemsProcessed(state.iterations());
}

// MuJoCo (Menagerie's elliptic cone and impratio 100, under which it stands like Bullet; under its
// default pyramidal cone the feet creep apart and the robot ends on its knees, tests/sim/test_world.cpp).
void BM_StandFlatPdMujoco(benchmark::State& state) {
  sim::WorldOptions opt;
  opt.engine = sim::Engine::Mujoco;
  opt.mujoco.cone = sim::MujocoOptions::Cone::Elliptic;
  opt.mujoco.impratio = 100.0;
  sim::World w(withActuator("pd"), opt);
  w.addTerrain(flat());
  const auto& cfg = w.robot().config;
  w.reset(Vec3(0, 0, cfg.spawn_height), Quat::Identity(), cfg.default_joint_pos);
  for (int k = 0; k < 400; ++k) w.step();
  for (auto _ : state) w.step();
  state.SetItemsProcessed(state.iterations());
}

// What a trial's World costs before its first step (built, terrain added, reset), on each engine:
// part of the runner's harness time. MuJoCo compiles its model (robot and terrain MJCF) here.
void newWorld(benchmark::State& state, sim::Engine engine, const terrain::Geometry& g) {
  sim::WorldOptions opt;
  opt.engine = engine;
  const robot::Robot r = withActuator("pd");
  for (auto _ : state) {
    sim::World w(r, opt);
    w.addTerrain(g);
    w.reset(Vec3(0, 0, r.config.spawn_height), Quat::Identity(), r.config.default_joint_pos);
    benchmark::DoNotOptimize(w.state());
  }
  state.SetItemsProcessed(state.iterations());
}
void BM_NewWorldOn196BoxesBullet(benchmark::State& s) { newWorld(s, sim::Engine::Bullet, boxes()); }
void BM_NewWorldOn196BoxesMujoco(benchmark::State& s) { newWorld(s, sim::Engine::Mujoco, boxes()); }

}  // namespace

BENCHMARK(BM_StandFlatPd)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StandFlatLstm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StandFlatPdRigidContact)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StandOn196BoxesPdRigidContact)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StandFlatPd50Iterations)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StandOn196BoxesPd)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StandOn196BoxesLstm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StandFlatPdArmature)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StandFlatImplicitPdArmature)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ResetFlat)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StandFlatPdMujoco)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NewWorldOn196BoxesBullet)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NewWorldOn196BoxesMujoco)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
