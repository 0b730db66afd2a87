// gecco-bench policy info|check|contract|walk <policy.yaml>: what the harness makes of a policy file,
// one observation through it (compared with the checkpoint's reference_io.json when one is beside
// it), what the checkpoint will get before any trial (the contract), and a walk on flat ground.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "command.hpp"
#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/eval/contract.hpp"
#include "gecco/eval/episode.hpp"
#include "gecco/eval/flat_walk.hpp"
#include "gecco/policy/check.hpp"
#include "gecco/policy/policy.hpp"
#include "gecco/robot/config.hpp"

namespace gecco::app {
namespace {

struct PolicyArgs {
  std::string file;
  std::string robot = "robots/anymal_c/robot.yaml";
  std::string checkpoint;
  std::string reference;
  double tolerance = 1e-5;
  // walk
  std::string actuator;
  double kp = -1, kd = -1;
  double yaw_deg = 0.0, seconds = 10.0;
  double heading_stiffness = 0.0;
  std::vector<double> command = {1.0, 0.0, 0.0};
  int decimation = 4;
  // contract
  std::vector<double> contract_command = {0.0, 0.0, 0.0};
  // walk and contract
  std::string engine = "bullet";
  // walk on mujoco: documented alternatives to MuJoCo's defaults, measured, never shipped silently
  std::string mujoco_integrator, mujoco_cone;
  double mujoco_impratio = -1, mujoco_tolerance = -1, mujoco_solref_timeconst = -1;
  int mujoco_iterations = -1, mujoco_noslip = -1;
};

// The --mujoco-* flags of `policy walk`: empty/negative = MuJoCo's default (sim::MujocoOptions).
void applyMujocoFlags(const PolicyArgs& a, sim::WorldOptions& w) {
  const bool any = !a.mujoco_integrator.empty() || !a.mujoco_cone.empty() || a.mujoco_impratio >= 0 || a.mujoco_tolerance >= 0 ||
                   a.mujoco_iterations >= 0 || a.mujoco_solref_timeconst >= 0 || a.mujoco_noslip >= 0;
  if (!any) return;
  if (w.engine != sim::Engine::Mujoco)
    throw Error("--mujoco-* options need --engine mujoco (engine " + a.engine + " does not have them)");
  sim::MujocoOptions& m = w.mujoco;
  if (a.mujoco_integrator == "euler") m.integrator = sim::MujocoOptions::Integrator::Euler;
  else if (a.mujoco_integrator == "implicit") m.integrator = sim::MujocoOptions::Integrator::Implicit;
  else if (a.mujoco_integrator == "rk4") m.integrator = sim::MujocoOptions::Integrator::Rk4;
  else if (!a.mujoco_integrator.empty())
    throw Error("--mujoco-integrator " + a.mujoco_integrator + ": unknown (known: euler, implicit, rk4)");
  if (a.mujoco_cone == "pyramidal") m.cone = sim::MujocoOptions::Cone::Pyramidal;
  else if (a.mujoco_cone == "elliptic") m.cone = sim::MujocoOptions::Cone::Elliptic;
  else if (!a.mujoco_cone.empty()) throw Error("--mujoco-cone " + a.mujoco_cone + ": unknown (known: pyramidal, elliptic)");
  if (a.mujoco_impratio >= 0) m.impratio = a.mujoco_impratio;
  if (a.mujoco_tolerance >= 0) m.tolerance = a.mujoco_tolerance;
  if (a.mujoco_iterations >= 0) m.iterations = a.mujoco_iterations;
  if (a.mujoco_solref_timeconst >= 0) m.solref[0] = a.mujoco_solref_timeconst;
  if (a.mujoco_noslip >= 0) m.noslip_iterations = a.mujoco_noslip;
}

sim::Engine engineOf(const PolicyArgs& a) {
  const auto e = sim::engineFromName(a.engine);
  if (!e) throw Error("--engine " + a.engine + ": unknown engine (known: bullet, mujoco)");
  return *e;
}

policy::LoadedPolicy load(const PolicyArgs& a, robot::Robot* robot_out) {
  *robot_out = robot::loadRobot(findProjectFile(a.robot));
  policy::LoadOptions opt;
  if (!a.checkpoint.empty()) opt.checkpoint = std::filesystem::path(a.checkpoint);
  // The runner's world at this command's decimation: what a reference controller is run with.
  const eval::EpisodeSettings es;
  opt.run = policy::RunSettings{es.world.dt * a.decimation, es.world.gravity};
  return policy::loadPolicy(findProjectFile(a.file), *robot_out, opt);
}

std::string range(double lo, double hi) {
  if (!std::isfinite(lo) && !std::isfinite(hi)) return "none";
  char b[64];
  std::snprintf(b, sizeof b, "[%g, %g]", lo, hi);
  return b;
}

std::string vecSummary(const VecX& v) {
  if (v.size() == 0) return "-";
  if ((v.array() == v[0]).all()) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v[0]);
    return b;
  }
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    char b[32];
    std::snprintf(b, sizeof b, "%s%g", i ? ", " : "", v[i]);
    s += b;
  }
  return s + "]";
}

void info(const PolicyArgs& a) {
  robot::Robot robot;
  const policy::LoadedPolicy lp = load(a, &robot);
  const auto& s = lp.spec;
  std::printf("policy %s (%s)\n", s.name.c_str(), s.file.string().c_str());
  std::printf("  kind %s, follows a %s command, robot %s\n", s.kind.c_str(),
              policy::commandKindName(s.command), robot.config.name.c_str());
  std::printf("  network: %s\n", lp.policy->describe().c_str());
  std::printf("  checked sizes: %d observation values -> %d actions (batch up to %d per call)\n",
              lp.policy->inputSize(), lp.policy->outputSize(), lp.policy->maxBatch());
  const auto& L = s.layout;
  std::printf("observation layout %s (%s), %d values; y = scale * clip(raw - offset):\n",
              L.name.c_str(), L.file.string().c_str(), L.size());
  for (std::size_t i = 0; i < L.terms.size(); ++i) {
    const auto& t = L.terms[i];
    const int o = L.offsetOf(i);
    std::printf("  [%3d, %3d) %-28s size %3d  scale %s  offset %s  clip %s", o, o + t.size,
                t.name.c_str(), t.size, vecSummary(t.scale).c_str(), vecSummary(t.offset).c_str(),
                range(t.clip_lo, t.clip_hi).c_str());
    if (t.name == "height_scan")
      std::printf("  grid %.2f x %.2f m every %.2f m, yaw-aligned, x fastest, rays from +%.1f m",
                  t.extent.x(), t.extent.y(), t.resolution, t.ray_start_height);
    std::printf("\n");
  }
  const auto& am = lp.action_map;
  std::printf("action map: q_des[robot joint] = offset + scale * %s\n",
              am.hasClip() ? ("clip(a, " + range(am.clipLo(), am.clipHi()) + ")").c_str() : "a");
  std::printf("  joint order: checkpoint %s\n",
              s.joint_order.empty()  ? "= robot policy order"
              : lp.metadata_supplied.joint_order ? "given by the checkpoint's metadata (joint_names), mapped by name"
                                    : "given by the policy file, mapped by name");
  const auto& names = robot.config.joint_order;
  for (int i = 0; i < am.size(); ++i) {
    const int r = am.checkpointToRobot()[i];
    std::printf("  action %2d %-8s -> robot joint %2d %-8s scale %g  offset %+.4f\n", i,
                s.joint_order.empty() ? names[r].c_str() : s.joint_order[i].c_str(), r,
                names[r].c_str(), am.scale()[i], am.offset()[i]);
  }
  const auto& act = lp.actuator;
  const char* actuator_source = lp.metadata_supplied.actuator
                                    ? (s.actuator_node ? "checkpoint metadata over the policy file over robot.yaml"
                                                       : "checkpoint metadata over robot.yaml")
                                    : (s.actuator_node ? "policy file over robot.yaml" : "robot.yaml");
  std::printf("actuator (%s): %s", actuator_source, act.type.c_str());
  if (act.type == "lstm")
    std::printf(" network %s, inputs x (%g, %g), output x %g, then DC clip %g/%g N m at %g rad/s\n",
                act.network.string().c_str(), act.input_scale_pos, act.input_scale_vel,
                act.output_scale, act.saturation_effort, act.effort_limit, act.velocity_limit);
  else
    std::printf(" kp %g kd %g, effort limit %g N m%s\n", act.kp, act.kd, act.effort_limit,
                act.type == "dc_motor" ? " (DC torque-speed clip)" : "");
  if (act.effort_limits.size() > 0)
    std::printf("  effort limit per joint (robot order, N m): %s\n", act.describeEffort(names).c_str());
  if (lp.metadata.empty()) {
    std::printf("checkpoint metadata: none\n");
  } else {
    std::printf("checkpoint metadata (%zu entries):\n", lp.metadata.props.size());
    for (const auto& kv : lp.metadata.props) std::printf("  %s = %s\n", kv.first.c_str(), kv.second.c_str());
    for (const auto& f : lp.from_metadata) std::printf("  -> %s\n", f.c_str());
  }
}

void check(const PolicyArgs& a) {
  robot::Robot robot;
  policy::LoadedPolicy lp = load(a, &robot);
  const policy::PolicyCheck c = policy::checkPolicy(lp, eval::resetObservation(robot, lp), a.reference, a.tolerance);
  std::printf("policy %s: the observation at reset on flat ground (spawn pose, at rest, zero command; policy contract "
              "lists it)\n",
              lp.spec.name.c_str());
  std::printf("  observation (%d):", static_cast<int>(c.observation.size()));
  for (Eigen::Index j = 0; j < c.observation.size(); ++j) std::printf("%s%.4g", j % 12 ? " " : "\n    ", c.observation[j]);
  std::printf("\n  action (%d):", static_cast<int>(c.action.size()));
  for (Eigen::Index j = 0; j < c.action.size(); ++j) std::printf(" %+.5f", c.action[j]);
  std::printf("\n  joint targets (robot order):");
  for (Eigen::Index j = 0; j < c.q_des.size(); ++j) std::printf(" %+.4f", c.q_des[j]);
  std::printf("\n");
  if (!c.action_finite) {
    std::printf("FAIL: the action is not finite\n");
    exitCode() = 1;
    return;
  }
  if (c.reference.empty()) {
    // Not a pass: a CI step `policy check` must not go green having compared nothing.
    std::printf("NOT CHECKED: no reference_io.json beside the checkpoint, so nothing was compared (give one with "
                "--reference)\n");
    exitCode() = 1;
    return;
  }
  for (const auto& rc : c.cases) std::printf("  reference case %-36s max |diff| %.3g\n", rc.name.c_str(), rc.max_abs_diff);
  std::printf("%s: %d reference cases from %s, max |diff| %.3g (tolerance %g)\n", c.ok() ? "OK" : "FAIL",
              static_cast<int>(c.cases.size()), c.reference.string().c_str(), c.worst, a.tolerance);
  if (!c.ok()) exitCode() = 1;
}


void contract(const PolicyArgs& a) {
  robot::Robot robot;
  const policy::LoadedPolicy lp = load(a, &robot);
  eval::ContractOptions o;
  o.world.engine = engineOf(a);
  o.decimation = a.decimation;
  o.spawn_yaw = a.yaw_deg * M_PI / 180.0;
  if (a.contract_command.size() != 3) throw Error("--command takes three numbers: vx vy wz");
  o.command = Vec3(a.contract_command[0], a.contract_command[1], a.contract_command[2]);
  std::fputs(eval::policyContract(robot, lp, o).text().c_str(), stdout);
}

void walk(const PolicyArgs& a) {
  robot::Robot robot;
  policy::LoadedPolicy lp = load(a, &robot);
  eval::FlatWalkOptions o;
  o.world.engine = engineOf(a);
  applyMujocoFlags(a, o.world);
  o.seconds = a.seconds;
  o.spawn_yaw = a.yaw_deg * M_PI / 180.0;
  o.decimation = a.decimation;
  if (a.command.size() != 3) throw Error("--command takes three numbers: vx vy wz");
  o.command = Vec3(a.command[0], a.command[1], a.command[2]);
  o.heading_stiffness = a.heading_stiffness;
  if (!a.actuator.empty() || a.kp >= 0 || a.kd >= 0) {
    robot::ActuatorConfig act = lp.actuator;
    if (!a.actuator.empty()) act.type = a.actuator;
    if (a.kp >= 0) act.kp = a.kp;
    if (a.kd >= 0) act.kd = a.kd;
    o.actuator = act;
  }
  const eval::FlatWalkResult r = eval::runFlatWalk(robot, lp, o);
  std::printf("policy %s on flat ground, command (%g, %g, %g), spawn yaw %g deg, %g s, policy every %d "
              "physics steps\n", lp.spec.name.c_str(), o.command.x(), o.command.y(), o.command.z(),
              a.yaw_deg, a.seconds, a.decimation);
  if (o.heading_stiffness > 0.0)
    std::printf("  yaw rate: IsaacLab's heading command, wz = clip(%g x (spawn yaw - yaw), +-1 rad/s), not %g\n",
                o.heading_stiffness, o.command.z());
  std::printf("  actuator: %s\n  joint dynamics: %s\n  delays: actuation %d, observation %d physics steps\n"
              "  world: %s\n", r.actuator.c_str(), r.joint_dynamics.c_str(), r.delays.actuation,
              r.delays.observation, r.world.c_str());
  std::printf("  distance along the heading %.3f m, forward speed over the second half %.3f m/s, lateral "
              "drift %.3f m, yaw change %+.3f rad\n", r.distance_along_heading, r.forward_speed_last_half,
              r.lateral_drift, r.yaw_change);
  std::printf("  lowest body origin %.3f m, lowest collision shape of a body without a foot %.3f m, lowest base "
              "%.3f m%s\n", r.min_origin_z, r.min_shape_z_no_feet, r.min_base_z,
              r.invalid_action ? ", STOPPED: invalid action" : "");
  // Newton's acceptance relative to the robot (eval::FlatWalkAcceptance), for this command and duration.
  const eval::FlatWalkAcceptance acc = eval::FlatWalkAcceptance::forRobot(robot.config, o);
  const eval::FlatWalkVerdict v = eval::judge(r, acc);
  for (const auto& f : v.failures) std::printf("  failed: %s\n", f.c_str());
  const bool ok = v.accepted;
  std::printf("%s: %s\n", ok ? "ACCEPTED" : "NOT ACCEPTED", acc.describe().c_str());
  if (!ok) exitCode() = 1;
}

RegisterCommand reg(60, [](CLI::App& root) {
  auto* cmd = root.add_subcommand("policy", "Inspect and check policy files (policies/*.yaml)");
  cmd->require_subcommand(1);
  auto args = std::make_shared<PolicyArgs>();
  auto common = [args](CLI::App* sub) {
    sub->add_option("policy", args->file, "Policy file (policies/*.yaml)")->required();
    sub->add_option("--robot", args->robot, "robot.yaml the policy runs on")->capture_default_str();
    sub->add_option("--checkpoint", args->checkpoint, "Replace the policy file's checkpoint path");
  };
  auto* i = cmd->add_subcommand("info", "Layout with index ranges, action map, joint mapping, checked network sizes");
  common(i);
  i->callback([args] { info(*args); });
  auto* c = cmd->add_subcommand("check", "Run one observation through the policy; compare with reference_io.json");
  common(c);
  c->add_option("--reference", args->reference, "reference_io.json (default: beside the checkpoint)");
  c->add_option("--tolerance", args->tolerance, "Largest accepted |action difference|")->capture_default_str();
  c->callback([args] { check(*args); });
  auto* k = cmd->add_subcommand("contract", "What the checkpoint will get, before any trial: rates, actuator, joint "
                                 "dynamics, delays, joint mapping, and the observation at reset on flat ground");
  common(k);
  k->add_option("--decimation", args->decimation, "Physics steps per policy step")->capture_default_str();
  k->add_option("--engine", args->engine, "Physics engine: bullet or mujoco")->capture_default_str();
  k->add_option("--yaw", args->yaw_deg, "Spawn yaw, degrees")->capture_default_str();
  k->add_option("--command", args->contract_command, "Velocity command vx vy wz in the reset observation (default 0 0 0)")
      ->expected(3);
  k->callback([args] { contract(*args); });
  auto* w = cmd->add_subcommand("walk", "Walk a velocity policy on flat ground (Newton's acceptance relative to the robot: no non-foot body below 0.1 m x nominal height / 0.549 m, the base above half its nominal height, > 90% of the commanded distance, speed within 10%)");
  common(w);
  w->add_option("--actuator", args->actuator, "Replace the actuator type (pd, dc_motor, lstm, implicit_pd)");
  w->add_option("--kp", args->kp, "Replace the actuator's kp");
  w->add_option("--kd", args->kd, "Replace the actuator's kd");
  w->add_option("--yaw", args->yaw_deg, "Spawn yaw, degrees")->capture_default_str();
  w->add_option("--seconds", args->seconds, "Duration, s")->capture_default_str();
  w->add_option("--command", args->command, "vx vy wz")->expected(3);
  w->add_option("--heading-stiffness", args->heading_stiffness,
                "> 0: steer back to the spawn heading as IsaacLab's heading command does, wz = clip(k x heading "
                "error, +-1 rad/s), in place of the command's wz (IsaacLab trains with 0.5; the acceptance is "
                "judged with the command as given)")
      ->capture_default_str();
  w->add_option("--decimation", args->decimation, "Physics steps per policy step")->capture_default_str();
  w->add_option("--engine", args->engine, "Physics engine: bullet or mujoco")->capture_default_str();
  w->add_option("--mujoco-integrator", args->mujoco_integrator, "MuJoCo integrator: euler (default), implicit, rk4");
  w->add_option("--mujoco-cone", args->mujoco_cone, "MuJoCo friction cone: pyramidal (default) or elliptic");
  w->add_option("--mujoco-impratio", args->mujoco_impratio, "MuJoCo impratio (default 1; elliptic cones only)");
  w->add_option("--mujoco-iterations", args->mujoco_iterations, "MuJoCo solver iterations (default 100)");
  w->add_option("--mujoco-tolerance", args->mujoco_tolerance, "MuJoCo solver tolerance (default 1e-8)");
  w->add_option("--mujoco-solref-timeconst", args->mujoco_solref_timeconst,
                "MuJoCo contact solref time constant, s (default 0.02; MuJoCo asks for at least 2 dt)");
  w->add_option("--mujoco-noslip", args->mujoco_noslip, "MuJoCo noslip iterations (default 0: no noslip pass)");
  w->callback([args] { walk(*args); });
});

}  // namespace
}  // namespace gecco::app
