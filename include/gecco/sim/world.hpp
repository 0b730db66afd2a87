#pragma once
// sim::World: one robot on static terrain in a Bullet btMultiBodyDynamicsWorld (double precision).
// The only module that includes Bullet, and only in its sources: this header is engine-free so that a
// second engine needs only a second World.
//
// Frames (monogram notation): B = the URDF base-link frame, which is what every public pose means.
// Bullet's own base frame is the base's centre-of-mass principal-axes frame (for ANYmal C's merged
// base it is turned by about 180 degrees); World converts at the boundary and never lets it out.
// Joint vectors are in the robot's POLICY joint order (robot.yaml `joint_order`), mapped to Bullet's
// links by joint name.
//
// Threads: a World has no global state; use one World per thread. A World is reusable across
// trials: reset() rebuilds every Bullet object that carries state (world, broadphase, contact
// caches, multibody) from the stored robot and terrain, so a trial after reset() is bit-identical to
// the same trial in a freshly constructed World (Bullet's resetBase/resetJointState path keeps
// contact caches and warm-starting impulses and is not deterministic).
#include <memory>
#include <optional>
#include <string>

#include "gecco/core/types.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/robot/state.hpp"
#include "gecco/sim/actuator.hpp"
#include "gecco/terrain/geometry.hpp"

namespace gecco::sim {

/// Every physics and solver parameter World uses, pinned (Bullet's hidden defaults made explicit).
/// describe() gives them as one line for result files.
struct WorldOptions {
  double dt = 0.005;                 ///< physics step, s (IsaacLab: sim dt 0.005, policy every 4 steps)
  double gravity = 9.81;             ///< m/s^2, along -z
  // Solver (btContactSolverInfo).
  int solver_iterations = 10;        ///< sequential-impulse iterations; with friction anchors 10 stands still
  double contact_erp = 0.2;          ///< m_erp2: contact error reduction (0.8 breaks walking; pitfalls #3, #7)
  double joint_erp = 0.2;            ///< m_erp: joint-limit error reduction
  double friction_erp = 0.2;         ///< m_frictionERP: how fast friction anchors pull back drift
  double global_cfm = 0.0;           ///< m_globalCfm
  double linear_slop = 0.0;          ///< m_linearSlop
  double warmstarting_factor = 0.85; ///< m_warmstartingFactor and m_articulatedWarmstartingFactor
  /// How a contact's friction is solved. OneDirection: Bullet's C++ default, one friction row along a
  /// fixed tangent per contact point (the other tangent is frictionless). Pyramid: two orthogonal
  /// rows, each bounded by mu N separately. Cone: two rows bounded jointly, |f_t| <= mu N (Bullet's
  /// implicit cone friction, which SOLVER_USE_2_FRICTION_DIRECTIONS turns on).
  enum class Friction { OneDirection, Pyramid, Cone };
  Friction friction_model = Friction::Cone;
  // Contact materials. Bullet has one friction coefficient per object and multiplies them; it has no
  // separate static and dynamic friction. We give the robot the static coefficient, so the combined
  // value is IsaacLab's static 0.8 x 1.0: a standing or planted foot is in the stick regime, which
  // static friction governs. The dynamic 0.6 is recorded but Bullet cannot use it.
  double friction_robot_static = 0.8;
  double friction_robot_dynamic = 0.6;  ///< recorded only (see above)
  double friction_ground = 1.0;
  double restitution = 0.0;          ///< robot and ground (combined by product)
  bool friction_anchors = true;      ///< CF_HAS_FRICTION_ANCHOR on every robot link collider
  /// Contact compliance of every robot link collider (setContactStiffnessAndDamping), N/m and N s/m.
  /// 0: Bullet's rigid contact with ERP position correction, under which a loaded foot sphere whose
  /// shank turns over it drops ~1 cm into the ground and jumps back 1-1.5 cm every ~0.1 s (test
  /// PlantedFeetStayPutWhileTheBodyRocksOverThem). 3e5 N/m sinks a 250 N foot by under 1 mm.
  double contact_stiffness = 3e5;
  double contact_damping = 3e3;
  // Robot (btMultiBody).
  bool self_collision = true;        ///< parent-child pairs are always excluded (as Bullet/PhysX do)
  double link_damping = 0.0;         ///< linear and angular damping of every link (Bullet's default 0.04)
  double max_joint_velocity = 100.0; ///< m_maxCoordinateVelocity: Bullet clamps EVERY dof (joints and
                                     ///< the base's 6) to this, rad/s or m/s; 100 = far above the
                                     ///< 12.5 rad/s where the DC curve gives zero torque
  double max_applied_impulse = 1000.0;  ///< btMultiBody::m_maxAppliedImpulse (unused by 3.24's solver)
  double joint_limit_max_impulse = 1000.0;  ///< per joint-limit constraint row, N m s
  bool joint_limits = true;          ///< URDF position limits as btMultiBodyJointLimitConstraint
  bool gyroscopic_term = true;       ///< btMultiBody::setUseGyroTerm
  double convex_hull_margin = 0.001; ///< collision margin of mesh convex hulls (Bullet's 0.04 inflates them)
  /// Contact points on a foot's body within this distance of the contact sphere (beyond its radius)
  /// count as that foot's contact, m.
  double foot_contact_tolerance = 0.01;

  /// The base welded to the world where reset() puts it (rigs and single-joint tests); false: floating.
  bool fixed_base = false;

  /// Measure the wall time spent inside Bullet's stepSimulation (physicsSeconds()); for the
  /// harness-overhead benchmark. Off by default: it reads the clock twice per step.
  bool profile_physics = false;

  /// One line with every parameter, for result files.
  std::string describe() const;
};

/// "one_direction", "pyramid" or "cone".
const char* frictionName(WorldOptions::Friction f);

class World {
 public:
  /// Builds the robot in Bullet at its default pose, spawn height above z = 0, and the actuator that
  /// robot.yaml names, or `actuator` if given (sized for the robot's joint_order; e.g. a clone of a
  /// prototype, so that a World per trial does not re-read a network file). Throws gecco::Error if
  /// the model cannot be simulated (e.g. a joint of the policy order missing from the model).
  explicit World(const robot::Robot& robot, const WorldOptions& options = {},
                 std::unique_ptr<Actuator> actuator = nullptr);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Adds static terrain: boxes (btBoxShape turned by Box::orientation(): yaw, and pitch for
  /// slopes), heightfields (btHeightfieldTerrainShape; each grid cell is split along the diagonal
  /// from sample (ix, iy) to (ix+1, iy+1)) and triangle meshes (btBvhTriangleMeshShape; boxes are
  /// preferred: meshes snag on internal edges). Kept across reset().
  void addTerrain(const terrain::Geometry& g);
  /// Removes all terrain (takes effect at once and at every later reset()).
  void clearTerrain();

  /// Starts a trial: rebuilds the Bullet scene and puts the robot's base-link frame at (p_WB, q_WB),
  /// joints at q (policy order) with velocities qd (empty = zero), base COM velocity v_WBcom_W and
  /// angular velocity w_WB_W (world frame). Resets the actuator state, the time and the joint
  /// targets (to q).
  void reset(const Vec3& p_WB, const Quat& q_WB, const VecX& q, const VecX& qd = VecX(),
             const Vec3& v_WBcom_W = Vec3::Zero(), const Vec3& w_WB_W = Vec3::Zero());

  /// Replaces the actuator model (sized for numJoints()); its state is reset.
  void setActuator(std::unique_ptr<Actuator> actuator);
  Actuator& actuator() { return *actuator_; }
  /// Joint position targets (policy order), held until changed (zero-order hold).
  void setJointTargets(const VecX& q_des);
  /// Actuation latency: the targets a physics step uses are those set `physics_steps` steps earlier
  /// (IsaacLab's DelayedPDActuator). Takes effect at the next reset(), which fills the line with the
  /// reset pose's targets. 0 (default): the targets act in the step after they are set.
  void setActuationDelay(int physics_steps);
  int actuationDelay() const { return delay_steps_; }
  const VecX& jointTargets() const { return q_des_; }

  /// One physics step: actuator torques from the current state -> applied explicitly as joint
  /// torques -> btMultiBodyDynamicsWorld::stepSimulation(dt). An implicit drive (ImplicitPdActuator)
  /// and the robot's joint dynamics (armature, friction, damping; RobotConfig::joint_dynamics) are
  /// solved inside stepSimulation as joint-space constraint rows, together with the contacts.
  void step();

  /// Reads every field of RobotState. Contact forces are those of the last physics step;
  /// terminating_contact also counts a termination body that touched the terrain in any physics
  /// step since the previous readState (a bounce shorter than a policy step still ends a trial):
  /// reading the state with `consume_contact_latch` clears that memory, so a reader that is not the
  /// termination check (a delayed observation's snapshot) passes false.
  void readState(robot::RobotState& out, bool consume_contact_latch = true);
  robot::RobotState state() {
    robot::RobotState s;
    readState(s);
    return s;
  }

  /// Bullet ray test against the terrain only (never the robot), straight down from (x, y, z_from)
  /// to z_to; the height of the first hit, if any.
  std::optional<double> rayTestDown(double x, double y, double z_from, double z_to) const;

  double time() const { return time_; }
  /// Wall seconds spent inside Bullet's stepSimulation since construction (profile_physics only).
  double physicsSeconds() const { return physics_seconds_; }
  /// Wall seconds spent in the actuator model (profile_physics only).
  double actuatorSeconds() const { return actuator_seconds_; }
  int numJoints() const { return num_joints_; }
  const robot::Robot& robot() const { return robot_; }
  const WorldOptions& options() const { return options_; }
  /// Bullet details for diagnostics: contacts between two robot bodies in the last step.
  int numSelfContacts() const;
  /// Bullet details for diagnostics: contact points between the robot and the terrain held in the
  /// contact manifolds (each one is a normal and two friction rows in the solver).
  int numTerrainContactPoints() const;

 private:
  /// (Re)builds the joint-space rows of the joint dynamics and an implicit drive in the scene.
  void installJointRows();
  /// Whether a termination body presses on the terrain in the manifolds of the last step.
  bool terminationContactNow() const;
  struct Impl;
  robot::Robot robot_;
  WorldOptions options_;
  int num_joints_ = 0;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<Actuator> actuator_;
  VecX q_des_, q_, qd_, tau_;
  // Actuation delay line: delay_steps_ + 1 target vectors, a ring written once per physics step.
  int delay_steps_ = 0;
  std::vector<VecX> target_line_;
  std::size_t target_head_ = 0;
  double time_ = 0.0;
  double physics_seconds_ = 0.0;
  double actuator_seconds_ = 0.0;
};

}  // namespace gecco::sim
