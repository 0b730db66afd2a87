#include "gecco/eval/flat_walk.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "gecco/core/error.hpp"
#include "gecco/robot/model.hpp"
#include "gecco/sim/actuator.hpp"
#include "gecco/terrain/surface_map.hpp"

namespace gecco::eval {

namespace {

WalkSample sample(const robot::Robot& robot, const robot::RobotState& s,
                  const std::vector<bool>& carries_foot) {
  WalkSample w;
  w.t = s.time;
  w.p_WB = s.p_WB;
  w.yaw = yawOf(s.q_WB);
  const auto poses = robot::bodyPosesInBase(robot.model, robot::policyToBodyOrder(robot, s.q));
  const Mat3 R = s.q_WB.toRotationMatrix();
  w.min_origin_z = std::numeric_limits<double>::infinity();
  for (const auto& T : poses) w.min_origin_z = std::min(w.min_origin_z, (s.p_WB + R * T.translation()).z());
  w.min_shape_z_no_feet = std::numeric_limits<double>::infinity();
  for (std::size_t b = 0; b < s.body_min_z.size() && b < carries_foot.size(); ++b)
    if (!carries_foot[b]) w.min_shape_z_no_feet = std::min(w.min_shape_z_no_feet, s.body_min_z[b]);
  return w;
}

}  // namespace

robot::Robot robotForPolicy(const robot::Robot& robot, const policy::LoadedPolicy& lp,
                            const std::optional<robot::ActuatorConfig>& actuator) {
  robot::Robot r = robot;
  r.config.actuator = actuator.value_or(lp.actuator);
  // A policy loaded for another robot (or built in code) may carry none: the robot's own then hold.
  if (lp.joint_dynamics.armature.size() == static_cast<Eigen::Index>(r.config.joint_order.size()))
    r.config.joint_dynamics = lp.joint_dynamics;
  return r;
}

terrain::Geometry flatGround(double half_extent) {
  terrain::Geometry g;
  terrain::Box ground;
  ground.center = Vec3(0, 0, -0.5);
  ground.half_extents = Vec3(half_extent, half_extent, 0.5);
  g.boxes.push_back(ground);
  return g;
}

ObservationDelayLine::ObservationDelayLine(int delay_physics_steps, int decimation)
    : delay_(delay_physics_steps), decimation_(decimation) {
  if (delay_ < 0 || decimation_ < 1)
    throw Error("ObservationDelayLine: delay " + std::to_string(delay_) + ", decimation " + std::to_string(decimation_));
  // The observation at policy step k shows physics step k*decimation - delay; snapshots of the
  // later steps due for later policy steps are taken meanwhile: delay / decimation of them.
  if (delay_ > 0) ring_.resize(static_cast<std::size_t>(delay_ / decimation_ + 1));
}

void ObservationDelayLine::reset(const robot::RobotState& reset_state) {
  steps_ = 0;
  head_ = 0;
  for (auto& s : ring_) s = reset_state;
}

void ObservationDelayLine::afterPhysicsStep(sim::World& world) {
  if (delay_ == 0) return;
  ++steps_;
  if ((steps_ + delay_) % decimation_ != 0) return;
  head_ = (head_ + 1) % ring_.size();
  world.readState(ring_[head_], /*consume_contact_latch=*/false);
}

const robot::RobotState& ObservationDelayLine::observed(const robot::RobotState& current) const {
  if (delay_ == 0) return current;
  return ring_[(head_ + 1) % ring_.size()];
}

FlatWalkResult runFlatWalk(const robot::Robot& robot_in, policy::LoadedPolicy& lp, const FlatWalkOptions& o) {
  if (lp.spec.command != policy::CommandKind::Velocity)
    throw Error(lp.spec.file.string() + ": a flat walk needs a velocity policy");
  if (!(o.heading_stiffness >= 0.0) || !std::isfinite(o.heading_stiffness))
    throw Error("flat walk: heading stiffness must be >= 0 (0: the command's own yaw rate), got " +
                std::to_string(o.heading_stiffness));
  policy::checkDelays(lp.spec, o.decimation);
  const robot::Robot robot = robotForPolicy(robot_in, lp, o.actuator);
  const int nj = static_cast<int>(robot.config.joint_order.size());
  std::vector<bool> carries_foot(robot.model.bodies.size(), false);
  for (const auto& f : robot.config.feet) carries_foot[robot.model.frame(f.frame).body] = true;

  sim::World world(robot, o.world, sim::makeActuator(robot.config.actuator, nj));
  const terrain::Geometry ground = flatGround(o.ground_half_extent);
  world.addTerrain(ground);
  const terrain::SurfaceMap surface(ground);
  const policy::SurfaceMapScanner scanner(surface);
  world.setActuationDelay(lp.spec.delays.actuation);
  world.reset(Vec3(0, 0, robot.config.spawn_height), quatFromYaw(o.spawn_yaw),
              robot.config.default_joint_pos);

  FlatWalkResult r;
  r.actuator = world.actuator().describe();
  r.world = o.world.describe();
  r.joint_dynamics = robot.config.joint_dynamics.describe(robot.config.joint_order);
  r.delays = lp.spec.delays;
  plan::VelocityCommand cmd{o.command.x(), o.command.y(), o.command.z()};
  policy::ObservationBuilder obs_builder = lp.observation;
  VecX last_action = VecX::Zero(lp.action_map.size());
  VecX q_des(nj);
  MatX obs(1, obs_builder.size()), act;
  robot::RobotState s;
  ObservationDelayLine delayed(lp.spec.delays.observation, o.decimation);
  policy::ObservationContext ctx;
  ctx.velocity_command = &cmd;
  ctx.last_action = &last_action;
  ctx.height_scanner = &scanner;
  ctx.robot = &robot.config;
  lp.policy->setNumEnvs(1);
  lp.policy->reset({0});
  const int steps = static_cast<int>(std::lround(o.seconds / (o.world.dt * o.decimation)));
  for (int k = 0; k < steps; ++k) {
    world.readState(s);
    if (k == 0) delayed.reset(s);
    r.samples.push_back(sample(robot, s, carries_foot));
    ctx.state = &delayed.observed(s);
    // Steered back to the walk's own heading, from the robot's true yaw (IsaacLab's command manager
    // reads the simulator's state, not a delayed observation).
    if (o.heading_stiffness > 0.0)
      cmd.wz = std::clamp(o.heading_stiffness * wrapAngle(o.spawn_yaw - yawOf(s.q_WB)), -1.0, 1.0);
    r.samples.back().wz_command = cmd.wz;
    obs_builder.build(ctx, obs, 0);
    lp.policy->act(obs, act);
    if (!policy::allFinite(act.row(0))) {
      r.invalid_action = true;
      break;
    }
    last_action = act.row(0).transpose();
    lp.action_map.clip(last_action);
    lp.action_map.apply(last_action, q_des);
    world.setJointTargets(q_des);
    for (int i = 0; i < o.decimation; ++i) {
      world.step();
      delayed.afterPhysicsStep(world);
    }
  }
  world.readState(s);
  r.samples.push_back(sample(robot, s, carries_foot));
  r.samples.back().wz_command = cmd.wz;

  const WalkSample& a = r.samples.front();
  const WalkSample& b = r.samples.back();
  const WalkSample& m = r.samples[r.samples.size() / 2];
  const Vec2 h(std::cos(o.spawn_yaw), std::sin(o.spawn_yaw));
  const Vec2 d = (b.p_WB - a.p_WB).head<2>();
  r.distance_along_heading = d.dot(h);
  r.lateral_drift = std::abs(h.x() * d.y() - h.y() * d.x());
  r.forward_speed_last_half = b.t > m.t ? (b.p_WB - m.p_WB).head<2>().dot(h) / (b.t - m.t) : 0.0;
  r.yaw_change = wrapAngle(b.yaw - a.yaw);
  r.min_origin_z = std::numeric_limits<double>::infinity();
  r.min_shape_z_no_feet = std::numeric_limits<double>::infinity();
  r.min_base_z = std::numeric_limits<double>::infinity();
  for (const auto& w : r.samples) {
    r.min_origin_z = std::min(r.min_origin_z, w.min_origin_z);
    r.min_shape_z_no_feet = std::min(r.min_shape_z_no_feet, w.min_shape_z_no_feet);
    r.min_base_z = std::min(r.min_base_z, w.p_WB.z());
  }
  return r;
}

FlatWalkAcceptance FlatWalkAcceptance::forRobot(const robot::RobotConfig& robot, const FlatWalkOptions& o) {
  FlatWalkAcceptance a;
  // Written so that ANYmal C's 0.549 m gives Newton's 0.1 m exactly, not 0.1 rounded through a ratio.
  a.min_shape_height = robot.nominal_base_height == kNewtonNominalHeight
                           ? kNewtonClearance
                           : kNewtonClearance * robot.nominal_base_height / kNewtonNominalHeight;
  a.min_base_height = 0.5 * robot.nominal_base_height;
  a.min_distance = 0.9 * o.command.x() * o.seconds;
  a.speed = o.command.x();
  a.speed_tolerance = 0.1 * std::abs(o.command.x());
  return a;
}

std::string FlatWalkAcceptance::describe() const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "no collision shape of a body without a foot below %.3f m, the base above %.3f m, more than "
                "%.2f m along the heading, speed within %.2f m/s of %.2f m/s",
                min_shape_height, min_base_height, min_distance, speed_tolerance, speed);
  return buf;
}

FlatWalkVerdict judge(const FlatWalkResult& r, const FlatWalkAcceptance& a) {
  FlatWalkVerdict v;
  char buf[160];
  auto fail = [&](const char* fmt, double x, double limit) {
    std::snprintf(buf, sizeof buf, fmt, x, limit);
    v.failures.emplace_back(buf);
  };
  if (r.invalid_action) v.failures.emplace_back("the policy returned a non-finite action");
  if (!(r.min_shape_z_no_feet > a.min_shape_height))
    fail("a collision shape of a body without a foot came down to %.3f m (limit %.3f m)", r.min_shape_z_no_feet,
         a.min_shape_height);
  if (!(r.min_base_z > a.min_base_height)) fail("the base came down to %.3f m (limit %.3f m)", r.min_base_z, a.min_base_height);
  if (!(r.distance_along_heading > a.min_distance))
    fail("%.3f m along the heading (at least %.3f m)", r.distance_along_heading, a.min_distance);
  if (!(std::abs(r.forward_speed_last_half - a.speed) <= a.speed_tolerance + 1e-9))
    fail("speed %.3f m/s over the second half (commanded %.3f m/s)", r.forward_speed_last_half, a.speed);
  v.accepted = v.failures.empty();
  return v;
}

}  // namespace gecco::eval
