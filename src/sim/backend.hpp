#pragma once
// The per-engine part of sim::World (private to the sim module): a scene built from the robot and
// the terrain, stepped, and read back as raw state, terrain contacts and terrain-only ray hits.
// Everything an engine does not decide (targets, delays, the actuator call, the contact latch, the
// base-frame quantities, which contact is whose foot) is World's (world.cpp), written once.
//
// Joint vectors are in the POLICY joint order (robot.yaml `joint_order`); bodies are RobotModel body
// indices (base = 0); poses are of URDF body frames. A backend converts to its engine's frames.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gecco/core/types.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/robot/state.hpp"
#include "gecco/sim/actuator.hpp"
#include "gecco/sim/world.hpp"
#include "gecco/terrain/geometry.hpp"

namespace gecco::sim::detail {

/// One contact point between a robot body and the terrain in the last physics step, with a
/// positive normal force. A backend reports them in a fixed order for a given state (its own
/// traversal order), so that sums over them are the same bits run after run.
struct TerrainContact {
  int body = -1;            ///< RobotModel body index
  int shape = -1;           ///< index into model.bodies[body].collisions (-1: not known)
  Vec3 p_W = Vec3::Zero();  ///< the contact point on the robot's side, world frame
  double normal_force = 0.0;  ///< N, > 0
};

/// What World derives the rest of RobotState from.
struct RawState {
  Iso3 T_WB = Iso3::Identity();   ///< URDF base-link frame in the world
  Vec3 p_WBcom = Vec3::Zero();    ///< base centre of mass, world
  Vec3 v_WBcom_W = Vec3::Zero();  ///< base COM linear velocity, world
  Vec3 w_WB_W = Vec3::Zero();     ///< base angular velocity, world
};

/// Where each foot's contact sphere is: robot.yaml `feet`, resolved to bodies.
struct FootSpec {
  int body = -1;            ///< RobotModel body carrying the foot
  Vec3 p_B = Vec3::Zero();  ///< sphere centre in that body's (URDF) frame
  double radius = 0.03;
};

class Backend {
 public:
  virtual ~Backend() = default;

  /// Static terrain, kept across reset(); ray tests see it at once, the dynamics from the next reset().
  virtual void addTerrain(const terrain::Geometry& g) = 0;
  /// Rebuilds every engine object that carries state, the robot at this state (policy order;
  /// qd sized like q).
  virtual void reset(const Iso3& T_WB, const VecX& q, const VecX& qd, const Vec3& v_WBcom_W, const Vec3& w_WB_W) = 0;
  /// The joint dynamics the engine solves inside its step: the robot's armature, Coulomb friction
  /// and viscous damping, and an implicit PD drive (null: none). Called after construction and
  /// whenever World's actuator changes; a backend keeps it across reset().
  virtual void setJointDynamics(const robot::JointDynamics& jd, const ImplicitDrive* drive) = 0;

  /// Joint positions and velocities now (policy order; sized by the caller).
  virtual void jointState(VecX& q, VecX& qd) const = 0;
  /// One step of dt. `tau`: joint torques of an explicit actuator model, applied for this step only.
  /// `q_target`: an implicit drive's targets; `q0`, `qd0`: the joint state at the start of the step
  /// (what jointState gave just before). All policy order.
  virtual void step(const VecX& tau, const VecX& q_target, const VecX& q0, const VecX& qd0) = 0;
  /// Adds dv_W to the floating base's linear velocity, angular and joint velocities unchanged
  /// (World::applyBaseVelocityChange states the law). Never called for a fixed base.
  virtual void addBaseVelocity(const Vec3& dv_W) = 0;
  /// The torque an implicit drive applied in the last step (policy order); left alone without one.
  virtual void driveTorques(VecX& tau) const = 0;

  /// The state now: base, joints (q, qd), body_min_z (per body, the lowest world z of its
  /// collision shapes' origins) and each foot's p_W and v_W in `out`; the base pose in `raw`.
  /// Fields of `out` not named here are World's.
  virtual void readRaw(RawState& raw, robot::RobotState& out) = 0;
  /// The robot-terrain contacts of the last step, replacing `out`'s content.
  virtual void terrainContacts(std::vector<TerrainContact>& out) const = 0;
  /// Terrain-only ray straight down; the height of the first hit.
  virtual std::optional<double> rayTestDown(double x, double y, double z_from, double z_to) const = 0;
};

/// Bullet's line of WorldOptions::describe() and its library version, e.g. "3.24".
std::string bulletDescribe(const WorldOptions& options);
std::string bulletVersion();

/// The backends (bullet_backend.cpp, mujoco_backend.cpp). `feet` in robot.yaml order.
std::unique_ptr<Backend> makeBulletBackend(const robot::Robot& robot, const WorldOptions& options,
                                           const std::vector<FootSpec>& feet);
std::unique_ptr<Backend> makeMujocoBackend(const robot::Robot& robot, const WorldOptions& options,
                                           const std::vector<FootSpec>& feet);
/// The MuJoCo library's version string, e.g. "2.2.2" (without the engine's name).
std::string mujocoVersion();
/// One line with every MuJoCo setting a World of these options uses (WorldOptions::describe()).
std::string mujocoDescribe(const WorldOptions& options);

}  // namespace gecco::sim::detail
