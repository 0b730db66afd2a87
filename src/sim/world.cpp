// sim::World: what every engine shares (targets, the actuation delay line, the actuator call, the
// termination-contact latch, profiling, RobotState assembly), over the engine's backend.
#include "gecco/sim/world.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "backend.hpp"
#include "gecco/core/error.hpp"

namespace gecco::sim {

const char* engineName(Engine e) {
  switch (e) {
    case Engine::Bullet: return "bullet";
    case Engine::Mujoco: return "mujoco";
  }
  return "?";
}

const std::vector<std::string>& engineNames() {
  static const std::vector<std::string> names = {"bullet", "mujoco"};
  return names;
}

std::optional<Engine> engineFromName(const std::string& name) {
  if (name == "bullet") return Engine::Bullet;
  if (name == "mujoco") return Engine::Mujoco;
  return std::nullopt;
}

std::string engineVersion(Engine e) {
  return std::string(engineName(e)) + " " + (e == Engine::Mujoco ? detail::mujocoVersion() : detail::bulletVersion());
}

std::string WorldOptions::describe() const {
  std::string line = engine == Engine::Mujoco ? detail::mujocoDescribe(*this) : detail::bulletDescribe(*this);
  // Only what differs from the defaults: the line of a World without them stays the committed one.
  if (payload.mass != 0.0)
    line += fmt::format(" payload={} kg at p_B={},{},{}", payload.mass, payload.p_B.x(), payload.p_B.y(),
                        payload.p_B.z());
  if (motor_strength != 1.0) line += fmt::format(" motor_strength={}", motor_strength);
  return line;
}

namespace {

void validateCommon(const WorldOptions& o) {
  if (!(std::isfinite(o.payload.mass) && o.payload.mass >= 0))
    throw Error(fmt::format("sim::WorldOptions: payload.mass must be finite and >= 0 kg, got {}", o.payload.mass));
  if (!o.payload.p_B.allFinite())
    throw Error(fmt::format("sim::WorldOptions: payload.p_B must be finite, got {},{},{}", o.payload.p_B.x(),
                            o.payload.p_B.y(), o.payload.p_B.z()));
  if (!(std::isfinite(o.motor_strength) && o.motor_strength > 0))
    throw Error(fmt::format("sim::WorldOptions: motor_strength must be finite and > 0, got {}", o.motor_strength));
}

// The base and a point mass m at p_B as one rigid body: mass summed, COM the mass-weighted mean,
// inertia about the new COM by the parallel-axis theorem (the point mass has none about itself).
void mergePointMass(robot::Inertial& in, double m, const Vec3& p_B) {
  const double m0 = in.mass, M = m0 + m;
  const Vec3 c = (m0 * in.p_BCom + m * p_B) / M;
  auto shift = [](double mass, const Vec3& d) { return mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()); };
  in.I_Com_B = in.I_Com_B + shift(m0, in.p_BCom - c) + shift(m, p_B - c);
  in.p_BCom = c;
  in.mass = M;
}

}  // namespace

World::World(const robot::Robot& robot, const WorldOptions& options, std::unique_ptr<Actuator> actuator,
             const terrain::Geometry* terrain)
    : robot_(robot), options_(options) {
  const auto& model = robot_.model;
  const auto& cfg = robot_.config;
  if (model.bodies.empty()) throw Error(fmt::format("{}: robot model has no bodies", model.source.string()));
  if (!(options_.dt > 0)) throw Error("sim::WorldOptions: dt must be positive");
  validateCommon(options_);
  // Before anything reads the model: both backends build their base from this inertial (Bullet
  // through its principal axes, MuJoCo's MJCF as a full inertia), so they see the same rigid base.
  if (options_.payload.mass > 0) mergePointMass(robot_.model.bodies[0].inertial, options_.payload.mass, options_.payload.p_B);
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    const auto& body = model.bodies[b];
    if (b > 0 && (body.parent < 0 || body.parent >= static_cast<int>(b)))
      throw Error(fmt::format("{}: body '{}' is not in topological order", model.source.string(), body.name));
    if (b == 0 && body.parent != -1)
      throw Error(fmt::format("{}: body 0 ('{}') must be the floating base", model.source.string(), body.name));
  }
  num_joints_ = static_cast<int>(cfg.joint_order.size());
  for (const auto& name : cfg.joint_order) {
    if (model.bodyOfJoint(name) <= 0)
      throw Error(fmt::format("{}: joint '{}' of joint_order is not a moving joint of {}", cfg.file.string(), name,
                              model.source.string()));
  }
  std::vector<detail::FootSpec> feet;
  for (const auto& f : cfg.feet) {
    const auto& fr = model.frame(f.frame);
    detail::FootSpec fs;
    fs.body = fr.body;
    fs.p_B = fr.T_BF * f.offset_F;
    fs.radius = f.radius;
    feet.push_back(fs);
  }
  foot_specs_ = feet;
  for (const auto& f : cfg.feet) {
    const int body = model.frame(f.frame).body;
    std::vector<int> leg;  // the foot's body and its ancestors, the base left out
    for (int b = body; b > 0; b = model.bodies[b].parent) leg.push_back(b);
    foot_legs_.push_back(std::move(leg));
    // Which of the body's shapes belong to the foot's frame link (foot_contact: link).
    std::vector<bool> on_link;
    for (const auto& shape : model.bodies[body].collisions) on_link.push_back(shape.source_link == f.frame);
    foot_on_link_.push_back(std::move(on_link));
  }
  for (const auto& name : cfg.termination_bodies) termination_bodies_.push_back(model.frame(name).body);

  switch (options_.engine) {
    case Engine::Bullet: backend_ = detail::makeBulletBackend(robot_, options_, feet); break;
    case Engine::Mujoco: backend_ = detail::makeMujocoBackend(robot_, options_, feet); break;
  }
  if (terrain) backend_->addTerrain(*terrain);

  q_des_ = cfg.default_joint_pos.size() == num_joints_ ? cfg.default_joint_pos : VecX::Zero(num_joints_);
  q_.setZero(num_joints_);
  qd_.setZero(num_joints_);
  tau_.setZero(num_joints_);
  if (actuator) {
    setActuator(std::move(actuator));
  } else {
    actuator_ = makeActuator(cfg.actuator, num_joints_);
    backend_->setJointDynamics(robot_.config.joint_dynamics, scaledDrive());
  }
  reset(Vec3(0, 0, cfg.spawn_height), Quat::Identity(), q_des_);
}

World::~World() = default;

void World::addTerrain(const terrain::Geometry& g) { backend_->addTerrain(g); }

void World::reset(const Vec3& p_WB, const Quat& q_WB, const VecX& q, const VecX& qd, const Vec3& v_WBcom_W,
                  const Vec3& w_WB_W) {
  if (q.size() != num_joints_)
    throw Error(fmt::format("sim::World::reset: {} joint positions for {} joints", q.size(), num_joints_));
  if (qd.size() != 0 && qd.size() != num_joints_)
    throw Error(fmt::format("sim::World::reset: {} joint velocities for {} joints", qd.size(), num_joints_));
  const Iso3 T_WB = Eigen::Translation3d(p_WB) * q_WB.normalized();
  backend_->reset(T_WB, q, qd, v_WBcom_W, w_WB_W);
  terminating_contact_latched_ = false;
  q_des_ = q;
  target_line_.assign(static_cast<std::size_t>(delay_steps_) + 1, q);
  target_head_ = 0;
  tau_.setZero(num_joints_);
  time_ = 0.0;
  if (actuator_) actuator_->reset();
}

void World::setActuationDelay(int physics_steps) {
  if (physics_steps < 0) throw Error(fmt::format("sim::World::setActuationDelay: {} physics steps", physics_steps));
  delay_steps_ = physics_steps;
}

void World::setActuator(std::unique_ptr<Actuator> actuator) {
  if (!actuator) throw Error("sim::World::setActuator: null actuator");
  if (actuator->numJoints() != num_joints_)
    throw Error(fmt::format("sim::World::setActuator: actuator for {} joints, robot has {}", actuator->numJoints(),
                            num_joints_));
  actuator_ = std::move(actuator);
  actuator_->reset();
  // An implicit drive is the engine's to solve, with the joint dynamics.
  backend_->setJointDynamics(robot_.config.joint_dynamics, scaledDrive());
}

const ImplicitDrive* World::scaledDrive() {
  const ImplicitDrive* drive = actuator_->implicitDrive();
  if (!drive) return nullptr;
  const double k = options_.motor_strength;
  scaled_drive_ = {k * drive->kp, k * drive->kd, k * drive->effort_limit, k * drive->effort_limits};
  return &scaled_drive_;
}

void World::applyBaseVelocityChange(const Vec3& dv_W) {
  if (options_.fixed_base) throw Error("sim::World::applyBaseVelocityChange: the base is fixed (fixed_base)");
  if (!dv_W.allFinite())
    throw Error(fmt::format("sim::World::applyBaseVelocityChange: dv_W {},{},{} is not finite", dv_W.x(), dv_W.y(),
                            dv_W.z()));
  backend_->addBaseVelocity(dv_W);
}

void World::setJointTargets(const VecX& q_des) {
  if (q_des.size() != num_joints_)
    throw Error(fmt::format("sim::World::setJointTargets: {} targets for {} joints", q_des.size(), num_joints_));
  q_des_ = q_des;
}

void World::step() {
  backend_->jointState(q_, qd_);
  // The targets this step acts on: those set delay_steps_ physics steps ago.
  const VecX* target = &q_des_;
  if (delay_steps_ > 0) {
    target_line_[target_head_] = q_des_;
    target_head_ = (target_head_ + 1) % target_line_.size();
    target = &target_line_[target_head_];  // the oldest entry
  }
  const bool implicit_drive = actuator_->implicitDrive() != nullptr;
  if (implicit_drive) {
    tau_.setZero();  // the drive's torque is known after the step (below)
  } else if (options_.profile_physics) {
    const auto t0 = std::chrono::steady_clock::now();
    actuator_->compute(*target, q_, qd_, tau_);
    actuator_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } else {
    actuator_->compute(*target, q_, qd_, tau_);
  }
  // Skipped at 1 so that a nominal World does not even touch the torques.
  if (!implicit_drive && options_.motor_strength != 1.0) tau_ *= options_.motor_strength;
  if (options_.profile_physics) {
    // steady_clock reads the vDSO (tens of ns); a thread CPU clock is a system call costing ~5 % of
    // a step, which would be measured as harness overhead. So: wall time, on a quiet machine.
    const auto t0 = std::chrono::steady_clock::now();
    backend_->step(tau_, *target, q_, qd_);
    physics_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } else {
    backend_->step(tau_, *target, q_, qd_);
  }
  if (implicit_drive) backend_->driveTorques(tau_);
  if (!terminating_contact_latched_ && !termination_bodies_.empty() && terminationContactNow())
    terminating_contact_latched_ = true;
  time_ += options_.dt;
}

void World::sumBodyForces() {
  body_force_.assign(robot_.model.bodies.size(), 0.0);
  for (const auto& c : contacts_) body_force_[static_cast<std::size_t>(c.body)] += c.normal_force;
}

bool World::terminationContactNow() {
  backend_->terrainContacts(contacts_);
  sumBodyForces();
  for (int t : termination_bodies_)
    if (body_force_[static_cast<std::size_t>(t)] > robot_.config.foot_contact_threshold) return true;
  return false;
}

void World::readState(robot::RobotState& out, bool consume_contact_latch) {
  const auto& model = robot_.model;
  const int nb = static_cast<int>(model.bodies.size());
  out.time = time_;
  out.q.resize(num_joints_);
  out.qd.resize(num_joints_);
  out.feet.resize(foot_specs_.size());
  detail::RawState raw;
  backend_->readRaw(raw, out);

  const Mat3 R_WB = raw.T_WB.linear();
  out.p_WB = raw.T_WB.translation();
  out.q_WB = Quat(R_WB).normalized();
  out.p_WBcom = raw.p_WBcom;
  out.v_WBcom_W = raw.v_WBcom_W;
  out.w_WB_W = raw.w_WB_W;
  out.v_WBcom_B = R_WB.transpose() * out.v_WBcom_W;
  out.w_WB_B = R_WB.transpose() * out.w_WB_W;
  out.gravity_B = R_WB.transpose() * Vec3(0, 0, -1);
  out.tau = tau_;
  for (auto& fs : out.feet) {
    fs.p_B = R_WB.transpose() * (fs.p_W - out.p_WB);
    fs.normal_force = 0.0;
  }

  // Contacts with the terrain in the last step: per body, and which count as a foot's.
  backend_->terrainContacts(contacts_);
  out.body_contact_force.assign(nb, 0.0);
  const bool by_link = robot_.config.foot_contact == robot::FootContact::Link;
  for (const auto& c : contacts_) {
    out.body_contact_force[c.body] += c.normal_force;
    for (std::size_t f = 0; f < foot_specs_.size(); ++f) {
      const detail::FootSpec& fs = foot_specs_[f];
      if (fs.body != c.body) continue;
      const auto& on_link = foot_on_link_[f];
      const bool counts =
          by_link ? (c.shape >= 0 && c.shape < static_cast<int>(on_link.size()) && on_link[c.shape])
                  : (c.p_W - out.feet[f].p_W).norm() <= fs.radius + options_.foot_contact_tolerance;
      if (counts) {
        out.feet[f].normal_force += c.normal_force;
        break;
      }
    }
  }
  for (auto& fs : out.feet) fs.contact = fs.normal_force > robot_.config.foot_contact_threshold;
  // What the terrain pushes on a leg other than through what counts as its foot: a shank leaning on
  // a stair's nosing, a knee on the ground. The foot forces of every foot on the leg's bodies are
  // taken out, so a body carrying two feet does not count the other foot's load.
  for (std::size_t f = 0; f < foot_specs_.size(); ++f) {
    double total = 0.0;
    for (int b : foot_legs_[f]) {
      total += out.body_contact_force[b];
      for (std::size_t g = 0; g < foot_specs_.size(); ++g)
        if (foot_specs_[g].body == b) total -= out.feet[g].normal_force;
    }
    out.feet[f].leg_force = std::max(0.0, total);
  }
  out.terminating_contact = terminating_contact_latched_;
  if (consume_contact_latch) terminating_contact_latched_ = false;
  for (int b : termination_bodies_)
    if (out.body_contact_force[b] > robot_.config.foot_contact_threshold) out.terminating_contact = true;
}

std::optional<double> World::rayTestDown(double x, double y, double z_from, double z_to) const {
  return backend_->rayTestDown(x, y, z_from, z_to);
}

}  // namespace gecco::sim
