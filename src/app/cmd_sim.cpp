// gecco-bench sim stand: drop the robot in its default pose onto flat ground, hold the pose, and
// print how still it stands.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "command.hpp"
#include "gecco/core/error.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/sim/stand.hpp"
#include "gecco/sim/world.hpp"

namespace gecco::app {
namespace {

struct StandArgs {
  std::string robot = "robots/anymal_c/robot.yaml";
  std::string actuator;  // empty: robot.yaml's
  std::string network;   // empty: robot.yaml's, else the shared ANYdrive network
  double kp = NAN, kd = NAN;
  double seconds = 10.0;
  double rate = 5.0;
  int iterations = 0;
  std::string friction = "cone";
  bool no_anchors = false;
  bool rigid_contact = false;
  std::string engine = "bullet";
};

// The ANYdrive network is data beside the project (../shared), not part of it: look for it beside the
// project root, or under $GECCO_SHARED_DIR.
std::filesystem::path sharedLstmNetwork() {
  const std::filesystem::path rel = "actuators/anydrive_v3_lstm/anydrive_v3_lstm.onnx";
  if (const char* env = std::getenv("GECCO_SHARED_DIR"); env && *env) return std::filesystem::path(env) / rel;
  return findProjectFile(std::filesystem::path("../shared") / rel);
}

void stand(const StandArgs& a) {
  robot::Robot robot = robot::loadRobot(findProjectFile(a.robot));
  auto& act = robot.config.actuator;
  if (!a.actuator.empty()) {
    if (a.actuator != act.type) {
      // Switching model: take that model's reference gains, not the other model's.
      if (a.actuator == "dc_motor") {
        act.kp = 40.0;  // IsaacLab ANYDRIVE_3_SIMPLE_ACTUATOR_CFG
        act.kd = 5.0;
      } else if (a.actuator == "pd") {
        act.kp = 80.0;  // legged_gym's ANYmal C PD fallback
        act.kd = 2.0;
      }
    }
    act.type = a.actuator;
  }
  if (act.type == "lstm") {
    if (!a.network.empty()) act.network = findProjectFile(a.network);
    if (act.network.empty()) act.network = sharedLstmNetwork();
  }
  if (!std::isnan(a.kp)) act.kp = a.kp;
  if (!std::isnan(a.kd)) act.kd = a.kd;
  if (!(a.seconds > 0)) throw Error("sim stand: --seconds must be positive");

  sim::WorldOptions opt;
  const auto engine = sim::engineFromName(a.engine);
  if (!engine) throw Error("sim stand: --engine " + a.engine + ": unknown engine (known: bullet, mujoco)");
  opt.engine = *engine;
  if (opt.engine != sim::Engine::Bullet && (a.iterations > 0 || a.friction != "cone" || a.no_anchors || a.rigid_contact))
    throw Error("sim stand: --iterations, --friction, --no-anchors and --rigid-contact are Bullet options; --engine " +
                a.engine + " does not have them");
  if (a.iterations > 0) opt.bullet.solver_iterations = a.iterations;
  opt.bullet.friction_model = a.friction == "pyramid"         ? sim::BulletOptions::Friction::Pyramid
                              : a.friction == "one_direction" ? sim::BulletOptions::Friction::OneDirection
                                                              : sim::BulletOptions::Friction::Cone;
  opt.bullet.friction_anchors = !a.no_anchors;
  if (a.rigid_contact) opt.bullet.contact_stiffness = opt.bullet.contact_damping = 0.0;
  sim::World world(robot, opt);
  terrain::Geometry ground;
  terrain::Box floor;
  floor.center = Vec3(0, 0, -0.5);
  floor.half_extents = Vec3(50, 50, 0.5);
  ground.boxes.push_back(floor);
  world.addTerrain(ground);

  std::printf("# robot %s, %.2f kg, %d joints\n", robot.config.file.string().c_str(), robot.model.totalMass(),
              world.numJoints());
  std::printf("# actuator %s\n", world.actuator().describe().c_str());
  std::printf("# world %s\n", opt.describe().c_str());
  std::printf("# dropped from z = %.3f m in the default pose onto a flat box ground (top at z = 0)\n",
              robot.config.spawn_height);
  std::printf("%8s %10s %9s %9s %9s %10s %10s\n", "time_s", "height_m", "roll_deg", "pitch_deg", "feet", "foot_N",
              "other_N");
  sim::StandOptions so;
  so.seconds = a.seconds;
  so.settle_seconds = std::min(5.0, 0.5 * a.seconds);
  so.steady_seconds = std::min(2.0, 0.2 * a.seconds);
  so.sample_rate = a.rate;
  const double deg = 180.0 / M_PI;
  const auto rep = sim::runStand(world, so, [&](const sim::StandSample& s) {
    std::printf("%8.2f %10.4f %9.3f %9.3f %9d %10.1f %10.1f\n", s.time, s.base_height, s.roll * deg, s.pitch * deg,
                s.feet_in_contact, s.foot_force, s.other_force);
  });
  const bool ok = rep.height_band <= 0.02 && rep.max_tilt * deg <= 2.0 && rep.max_other_force <= 1e-6;
  std::printf("summary: actuator %s steady height %.4f m, band +-%.4f m over [%.1f, %.1f] s, max tilt %.3f deg, "
              "feet slide %.2f mm, max non-foot contact %.3g N, lowest non-foot body %.3f m, feet carry %.1f N (m g = %.1f N): %s\n",
              act.type.c_str(), rep.steady_height, rep.height_band, so.settle_seconds, so.seconds, rep.max_tilt * deg,
              rep.foot_slide * 1e3, rep.max_other_force, rep.min_body_height, rep.final_foot_force, robot.model.totalMass() * opt.gravity,
              ok ? "stands" : "DOES NOT STAND STILL");
  if (!ok) exitCode() = 1;
}

RegisterCommand reg(40, [](CLI::App& root) {
  auto* sim = root.add_subcommand("sim", "Physics checks of the simulated robot");
  sim->require_subcommand(1);
  auto* cmd = sim->add_subcommand("stand", "Drop the robot in its default pose, hold it, print the base height");
  auto args = std::make_shared<StandArgs>();
  cmd->add_option("--robot", args->robot, "robot.yaml (default robots/anymal_c/robot.yaml)");
  cmd->add_option("--actuator", args->actuator, "pd | dc_motor | lstm (default: robot.yaml's)")
      ->check(CLI::IsMember({"pd", "dc_motor", "lstm"}));
  cmd->add_option("--network", args->network, "ONNX actuator network for --actuator lstm (default: robot.yaml's, else ../shared/actuators/anydrive_v3_lstm/anydrive_v3_lstm.onnx beside the project or under $GECCO_SHARED_DIR)");
  cmd->add_option("--kp", args->kp, "override the PD / DC-motor stiffness, N m/rad");
  cmd->add_option("--kd", args->kd, "override the PD / DC-motor damping, N m s/rad");
  cmd->add_option("--seconds", args->seconds, "simulated seconds (default 10)");
  cmd->add_option("--rate", args->rate, "printed samples per second (default 5)");
  cmd->add_option("--engine", args->engine, "physics engine: bullet (default) or mujoco");
  cmd->add_option("--iterations", args->iterations, "solver iterations (default: WorldOptions')");
  cmd->add_option("--friction", args->friction, "friction model: cone (default) | pyramid | one_direction")
      ->check(CLI::IsMember({"cone", "pyramid", "one_direction"}));
  cmd->add_flag("--no-anchors", args->no_anchors, "no friction anchors on the robot's colliders");
  cmd->add_flag("--rigid-contact", args->rigid_contact, "Bullet's rigid (ERP) contact instead of the default compliant one");
  cmd->callback([args] { stand(*args); });
});

}  // namespace
}  // namespace gecco::app
