#include "gecco/eval/contract.hpp"

#include <fmt/format.h>

#include <cmath>

#include "gecco/core/error.hpp"
#include "gecco/eval/episode.hpp"
#include "gecco/eval/flat_walk.hpp"
#include "gecco/plan/contact_plan.hpp"
#include "gecco/robot/model.hpp"
#include "gecco/sim/actuator.hpp"
#include "gecco/terrain/surface_map.hpp"

namespace gecco::eval {

namespace {

/// -0 and 0 read alike in a contract; anything else as it is.
std::string num(double v, const char* spec = "{:.4g}") {
  if (v == 0.0) v = 0.0;
  return fmt::format(fmt::runtime(spec), v);
}

bool allEqual(const VecX& v) { return v.size() > 0 && (v.array() == v[0]).all(); }

std::string values(const VecX& v, std::size_t per_line, const std::string& indent) {
  if (v.size() == 0) return "-";
  if (v.size() > 3 && allEqual(v)) return fmt::format("all {} = {}", v.size(), num(v[0]));
  std::string s;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i > 0) s += (static_cast<std::size_t>(i) % per_line == 0) ? "\n" + indent : " ";
    s += num(v[i]);
  }
  return s;
}

/// The policy's robot (`robot`, robotForPolicy's) on a flat box, reset at robot.yaml's spawn pose, at
/// rest: its actuator's describe() and the observation the first policy step of a trial there builds.
struct ResetScene {
  sim::ActuatorInfo actuator;
  VecX observation;
};

ResetScene resetScene(const robot::Robot& robot, const policy::LoadedPolicy& lp, const ContractOptions& o) {
  const robot::RobotConfig& rc = robot.config;
  const int nj = static_cast<int>(rc.joint_order.size());
  sim::World world(robot, o.world, sim::makeActuator(rc.actuator, nj));
  const terrain::Geometry ground = flatGround();
  world.addTerrain(ground);
  world.setActuationDelay(lp.spec.delays.actuation);
  world.reset(Vec3(0, 0, rc.spawn_height), quatFromYaw(o.spawn_yaw), rc.default_joint_pos);
  robot::RobotState s;
  world.readState(s);

  const terrain::SurfaceMap surface(ground);
  const policy::SurfaceMapScanner scanner(surface);
  plan::VelocityCommand cmd{o.command.x(), o.command.y(), o.command.z()};
  plan::TrackerOutput tracker;
  for (const auto& f : s.feet) {
    tracker.error_B.push_back(Vec3::Zero());
    tracker.satisfied.push_back(true);
    tracker.in_contact.push_back(f.contact);
  }
  const VecX last_action = VecX::Zero(lp.action_map.size());
  policy::ObservationContext ctx;
  ctx.state = &s;
  ctx.velocity_command = &cmd;
  ctx.tracker = &tracker;
  ctx.last_action = &last_action;
  ctx.height_scanner = &scanner;
  ctx.robot = &rc;
  policy::ObservationBuilder builder = lp.observation;
  MatX obs(1, builder.size());
  builder.build(ctx, obs, 0);
  return {world.actuator().info(), obs.row(0).transpose()};
}

}  // namespace

VecX resetObservation(const robot::Robot& robot, const policy::LoadedPolicy& lp, const ContractOptions& o) {
  return resetScene(robotForPolicy(robot, lp), lp, o).observation;
}

PolicyContract policyContract(const robot::Robot& robot_in, const policy::LoadedPolicy& lp,
                              const ContractOptions& o) {
  policy::checkDelays(lp.spec, o.decimation);
  const robot::Robot robot = robotForPolicy(robot_in, lp);
  const robot::RobotConfig& rc = robot.config;
  const int nj = static_cast<int>(rc.joint_order.size());
  const ResetScene scene = resetScene(robot, lp, o);

  PolicyContract c;
  c.policy = lp.spec.name;
  c.policy_file = lp.spec.file;
  c.checkpoint = lp.spec.checkpoint;
  c.robot = rc.name;
  c.robot_file = rc.file;
  c.kind = lp.spec.kind;
  c.command_kind = policy::commandKindName(lp.spec.command);
  c.physics_dt = o.world.dt;
  c.decimation = o.decimation;
  c.delays = lp.spec.delays;
  c.joint_dynamics = rc.joint_dynamics.describe(rc.joint_order);
  c.metadata = lp.metadata.props;
  c.from_metadata = lp.from_metadata;
  c.actuator_source = lp.metadata_supplied.actuator ? "the checkpoint's metadata over " : "";
  c.actuator_source += lp.spec.actuator_node ? "the policy file over robot.yaml" : "robot.yaml";

  c.actuator = scene.actuator;

  const auto& am = lp.action_map;
  for (int i = 0; i < am.size(); ++i) {
    PolicyContract::Joint j;
    j.index = i;
    j.robot_index = am.checkpointToRobot()[i];
    j.robot_joint = rc.joint_order[j.robot_index];
    j.checkpoint_joint = lp.spec.joint_order.empty() ? j.robot_joint : lp.spec.joint_order[i];
    j.default_pos = rc.default_joint_pos[j.robot_index];
    j.scale = am.scale()[i];
    j.offset = am.offset()[i];
    auto at = [&](const VecX& v) { return v.size() == nj ? v[j.robot_index] : 0.0; };
    j.armature = at(rc.joint_dynamics.armature);
    j.friction = at(rc.joint_dynamics.friction);
    j.damping = at(rc.joint_dynamics.damping);
    c.joints.push_back(j);
  }
  c.action_clip = am.hasClip() ? fmt::format("[{}, {}]", am.clipLo(), am.clipHi()) : "none";

  const auto& layout = lp.observation.layout();
  c.observation_size = static_cast<int>(scene.observation.size());
  for (std::size_t t = 0; t < layout.terms.size(); ++t) {
    PolicyContract::Term term;
    term.name = layout.terms[t].name;
    term.begin = layout.offsetOf(t);
    term.size = layout.terms[t].size;
    term.values = scene.observation.segment(term.begin, term.size);
    c.observation.push_back(term);
  }
  c.reset_note = fmt::format(
      "layout {} ({}), at reset on flat ground: base at ({}, {}, {}) m, yaw {} rad, robot.yaml's default pose, at "
      "rest; command ({}, {}, {}); last action 0{}",
      layout.name, layout.file.filename().string(), num(0.0), num(0.0), num(rc.spawn_height), num(o.spawn_yaw),
      num(o.command.x()), num(o.command.y()), num(o.command.z()),
      lp.spec.command == policy::CommandKind::ContactPlan ? "; every foot on its first contact target (zero error)"
                                                           : "");
  return c;
}

std::vector<PolicyContract> suiteContracts(const SuiteEnvironmentFactory& factory) {
  ContractOptions o;
  o.world = factory.settings().world;
  o.decimation = factory.settings().decimation;
  std::vector<PolicyContract> out;
  for (std::size_t i = 0; i < factory.suite().policies.size(); ++i) {
    PolicyContract c = policyContract(factory.robot(), factory.policy(static_cast<int>(i)), o);
    // The suite's name for the policy is the one its results carry.
    c.policy = factory.suite().policies[i].name;
    out.push_back(std::move(c));
  }
  return out;
}

std::string PolicyContract::text() const {
  std::string s;
  s += fmt::format("policy {} ({}), kind {}, follows a {} command\n", policy, policy_file.string(), kind, command_kind);
  if (!checkpoint.empty()) s += fmt::format("  checkpoint: {}\n", checkpoint.string());
  s += fmt::format("  robot: {} ({})\n", robot, robot_file.string());
  s += fmt::format("rates: physics dt {} s x decimation {} = policy step {} s ({} Hz)\n", num(physics_dt), decimation,
                   num(policyDt()), num(policyHz()));
  s += fmt::format("actuator ({}): {}\n", actuator_source, sim::describeActuator(actuator));
  s += fmt::format("joint dynamics: {}\n", joint_dynamics);
  s += fmt::format("delays: actuation {} physics steps ({} s), observation {} physics steps ({} s)\n", delays.actuation,
                   num(delays.actuation * physics_dt), delays.observation, num(delays.observation * physics_dt));
  s += fmt::format("joints, checkpoint index -> robot joint (q_des = offset + scale * clip(a), clip {}):\n", action_clip);
  s += fmt::format("  {:>3}  {:<10}    {:>3} {:<10} {:>9} {:>7} {:>9} {:>9} {:>9} {:>9}\n", "idx", "checkpoint", "", "robot",
                   "default", "scale", "offset", "armature", "friction", "damping");
  for (const auto& j : joints)
    s += fmt::format("  {:>3}  {:<10} -> {:>3} {:<10} {:>+9.4f} {:>7} {:>+9.4f} {:>9} {:>9} {:>9}\n", j.index,
                     j.checkpoint_joint, j.robot_index, j.robot_joint, j.default_pos, num(j.scale), j.offset,
                     num(j.armature), num(j.friction), num(j.damping));
  s += fmt::format("observation, {} values; {}:\n", observation_size, reset_note);
  for (const auto& t : observation) {
    const std::string head = fmt::format("  [{:>3}, {:>3}) {:<26}", t.begin, t.begin + t.size, t.name);
    s += head + " " + values(t.values, 12, std::string(head.size() + 1, ' ')) + "\n";
  }
  if (metadata.empty()) {
    s += "checkpoint metadata: none\n";
  } else {
    s += fmt::format("checkpoint metadata ({} entries):\n", metadata.size());
    for (const auto& kv : metadata) s += fmt::format("  {} = {}\n", kv.first, kv.second);
    for (const auto& f : from_metadata) s += fmt::format("  -> {}\n", f);
  }
  return s;
}

std::string PolicyContract::line() const {
  std::string joints_text;
  bool offsets_default = true;
  VecX scales(static_cast<Eigen::Index>(joints.size()));
  for (const auto& j : joints) {
    joints_text += fmt::format("{}{}->{}", j.index ? " " : "", j.checkpoint_joint, j.robot_joint);
    offsets_default = offsets_default && j.offset == j.default_pos;
    scales[j.index] = j.scale;
  }
  std::string scale_text = allEqual(scales) ? num(scales[0]) : "[" + values(scales, 1000, "") + "]";
  std::string offset_text;
  if (offsets_default) {
    offset_text = "default pose";
  } else {
    VecX off(static_cast<Eigen::Index>(joints.size()));
    for (const auto& j : joints) off[j.index] = j.offset;
    offset_text = "[" + values(off, 1000, "") + "]";
  }
  VecX pose(static_cast<Eigen::Index>(joints.size()));
  for (const auto& j : joints) pose[j.index] = j.default_pos;
  std::string terms;
  for (const auto& t : observation) terms += fmt::format("{}{} {}", terms.empty() ? "" : ", ", t.name, t.size);
  std::string meta = "none";
  if (!metadata.empty()) {
    meta.clear();
    for (const auto& kv : metadata) meta += (meta.empty() ? "" : ",") + kv.first;
  }
  return fmt::format(
      "{}: dt {} s x {} = {} Hz | actuator {} | joint dynamics {} | delays actuation {}, observation {} physics steps "
      "| joints {} | default pose [{}] | q_des = offset ({}) + {} * a, clip {} | observation {}: {} | metadata {}",
      policy, num(physics_dt), decimation, num(policyHz()),
      sim::describeActuator(actuator, sim::NetworkPath::FileName), joint_dynamics,
      delays.actuation, delays.observation, joints_text, values(pose, 1000, ""), offset_text, scale_text, action_clip,
      observation_size, terms, meta);
}

}  // namespace gecco::eval
