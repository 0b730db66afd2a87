#pragma once
// sim::World: one robot on static terrain, stepped by one physics engine behind a narrow backend.
//
// World holds what is the same for every engine: joint targets and the actuation delay line, the
// actuator model's call every physics step, the termination-contact latch, profiling and the
// assembly of RobotState (frames, foot contacts, leg forces) from what the engine reports. The
// engine's part (src/sim/backend.hpp, private to this module) builds the scene from the robot and
// the terrain, steps it, and reports raw state, terrain contacts and terrain-only ray hits. Bullet
// (btMultiBody, double precision) is the default; MuJoCo is the second engine. No engine type
// appears in this header.
//
// Frames (monogram notation): B = the URDF base-link frame, which is what every public pose means.
// Engines keep their own body frames (Bullet's is the base's principal-axes frame, turned by about
// 180 degrees for ANYmal C's merged base); the backend converts and never lets them out.
// Joint vectors are in the robot's POLICY joint order (robot.yaml `joint_order`), mapped to the
// engine's joints by name.
//
// Threads: a World has no global state; use one World per thread. A World is reusable across
// trials: reset() rebuilds every engine object that carries state, so a trial after reset() is
// bit-identical to the same trial in a freshly constructed World.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gecco/core/types.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/robot/state.hpp"
#include "gecco/sim/actuator.hpp"
#include "gecco/terrain/geometry.hpp"

namespace gecco::sim {

enum class Engine { Bullet, Mujoco };
/// "bullet" or "mujoco".
const char* engineName(Engine e);
/// The engine of a name ("bullet", "mujoco"); nullopt for any other.
std::optional<Engine> engineFromName(const std::string& name);
/// Every engine name, in a fixed order (for messages and --help).
const std::vector<std::string>& engineNames();

/// Bullet's own settings (btContactSolverInfo, btMultiBody, colliders): its hidden defaults made
/// explicit. Read ../shared/reference/bullet_pitfalls.md before changing one.
struct BulletOptions {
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
  bool friction_anchors = true;      ///< CF_HAS_FRICTION_ANCHOR on every robot link collider
  /// Contact compliance of every robot link collider (setContactStiffnessAndDamping), N/m and N s/m.
  /// 0: Bullet's rigid contact with ERP position correction, under which a loaded foot sphere whose
  /// shank turns over it drops ~1 cm into the ground and jumps back 1-1.5 cm every ~0.1 s (test
  /// PlantedFeetStayPutWhileTheBodyRocksOverThem). 3e5 N/m sinks a 250 N foot by under 1 mm.
  double contact_stiffness = 3e5;
  double contact_damping = 3e3;
  double link_damping = 0.0;         ///< linear and angular damping of every link (Bullet's default 0.04)
  double max_joint_velocity = 100.0; ///< m_maxCoordinateVelocity: Bullet clamps EVERY dof (joints and
                                     ///< the base's 6) to this, rad/s or m/s; 100 = far above the
                                     ///< 12.5 rad/s where the DC curve gives zero torque
  double max_applied_impulse = 1000.0;  ///< btMultiBody::m_maxAppliedImpulse (unused by 3.24's solver;
                                        ///< kept so that the results header stays as committed)
  double joint_limit_max_impulse = 1000.0;  ///< per joint-limit constraint row, N m s
  bool gyroscopic_term = true;       ///< btMultiBody::setUseGyroTerm
  double convex_hull_margin = 0.001; ///< collision margin of mesh convex hulls (Bullet's 0.04 inflates them)
};

/// MuJoCo's own settings (mjOption and the contact parameters of every geom), pinned, with MuJoCo's
/// own defaults. The integrator is MuJoCo's default `euler` (joint damping implicit, actuator gains
/// explicit), not 2.2.2's `implicit` (the nearest it has to the implicitfast mjlab and MuJoCo Warp
/// train with): under 2.2.2's implicit a position servo's kv on a loaded leg disagrees with the
/// contact forces and a standing ANYmal rocks at ~0.3 rad/s (tests/sim/test_mujoco_backend.cpp); it
/// stays available as a variant. 2.2.2's line search has no settings (3.x added ls_iterations).
struct MujocoOptions {
  enum class Integrator { Euler, Implicit, Rk4 };
  enum class Cone { Pyramidal, Elliptic };
  enum class Solver { Pgs, Cg, Newton };
  Integrator integrator = Integrator::Euler;
  Cone cone = Cone::Pyramidal;
  Solver solver = Solver::Newton;
  int iterations = 100;              ///< mjOption.iterations
  double tolerance = 1e-8;           ///< mjOption.tolerance
  int noslip_iterations = 0;         ///< mjOption.noslip_iterations (0: no noslip pass)
  double noslip_tolerance = 1e-6;    ///< mjOption.noslip_tolerance
  double impratio = 1.0;             ///< frictional-to-normal impedance ratio (elliptic cones only)
  std::array<double, 2> solref = {0.02, 1.0};               ///< every contact: time constant, damping ratio
  std::array<double, 5> solimp = {0.9, 0.95, 0.001, 0.5, 2.0};  ///< every contact: d0, dwidth, width, mid, power
  double margin = 0.0;               ///< contact margin of every geom, m
  bool warmstart = true;             ///< the solver starts from the previous step's accelerations
};

/// Every physics parameter a World uses: what every engine has in common, then one block per
/// engine (only the chosen engine's block is used and recorded). describe() gives them as one line
/// for result files.
struct WorldOptions {
  Engine engine = Engine::Bullet;
  double dt = 0.005;                 ///< physics step, s (IsaacLab: sim dt 0.005, policy every 4 steps)
  double gravity = 9.81;             ///< m/s^2, along -z
  /// The base welded to the world where reset() puts it (rigs and single-joint tests); false: floating.
  bool fixed_base = false;
  bool joint_limits = true;          ///< URDF position limits enforced
  bool self_collision = true;        ///< robot bodies collide with each other; parent-child pairs never do
  // Contact materials. Each engine combines the robot's and the ground's coefficient by its own
  // rule, and describe() states the combined value: Bullet multiplies the two (it has no separate
  // static and dynamic friction); MuJoCo takes the geom of higher priority, and the backend gives
  // the terrain priority with the product as its coefficient, so both engines see robot x ground.
  // The robot gets the static coefficient, so the combined value is IsaacLab's static 0.8 x 1.0: a
  // standing or planted foot is in the stick regime, which static friction governs. The dynamic 0.6
  // is recorded but neither engine can use it.
  double friction_robot_static = 0.8;
  double friction_robot_dynamic = 0.6;  ///< recorded only (see above)
  double friction_ground = 1.0;
  double restitution = 0.0;          ///< robot and ground (Bullet: combined by product; MuJoCo has none)
  /// Contact points on a foot's body within this distance of the contact sphere (beyond its radius)
  /// count as that foot's contact, m.
  double foot_contact_tolerance = 0.01;

  /// A point mass rigidly attached to the robot's base (a payload), at p_B in the URDF base-link
  /// frame. 0 kg: none. The base body's mass, centre of mass and inertia (about the new COM, parallel
  /// axis theorem) are combined before the engine's scene is built, so every engine sees one rigid
  /// base, and World::robot() is that combined model. The point mass has no inertia of its own.
  struct Payload {
    double mass = 0.0;         ///< kg, >= 0
    Vec3 p_B = Vec3::Zero();   ///< m, URDF base-link frame
  };
  Payload payload;
  /// Factor on the actuator's torque (motor strength): an explicit model's torque times this factor
  /// after its own limits (the PD's and the DC curve's clip, the network's output); an implicit
  /// drive's kp, kd and effort limit times it, so its continuous law's torque at a state is k times.
  /// (MuJoCo's Euler step applies that torque of the start state; Bullet's step reproduces the law's
  /// two modes over dt, which are not linear in the gains: at k = 0.5 a step's torque can be 0.6 of
  /// the nominal one.) 1: nominal. Must be finite and > 0.
  double motor_strength = 1.0;

  /// Measure the wall time spent inside the engine's step (physicsSeconds()); for the
  /// harness-overhead benchmark. Off by default: it reads the clock twice per step.
  bool profile_physics = false;

  BulletOptions bullet;
  MujocoOptions mujoco;

  /// One line with every parameter of the chosen engine, for result files. The payload and the
  /// motor strength are written only when they differ from their defaults, so the line of a World
  /// without them is the one committed results carry.
  std::string describe() const;
};

/// "one_direction", "pyramid" or "cone".
const char* frictionName(BulletOptions::Friction f);
/// The version of the chosen engine's library, e.g. "bullet 3.24" or "mujoco 2.2.2".
std::string engineVersion(Engine e);

namespace detail {
class Backend;
struct FootSpec;
struct TerrainContact;
}  // namespace detail

class World {
 public:
  /// Builds the robot at its default pose, spawn height above z = 0, on `terrain` (none: empty
  /// space), with the actuator that robot.yaml names, or `actuator` if given (sized for the robot's
  /// joint_order; e.g. a clone of a prototype, so that a World per trial does not re-read a network
  /// file). Throws gecco::Error if the model cannot be simulated (e.g. a joint of the policy order
  /// missing from the model) or the options do not hold.
  explicit World(const robot::Robot& robot, const WorldOptions& options = {},
                 std::unique_ptr<Actuator> actuator = nullptr, const terrain::Geometry* terrain = nullptr);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Adds static terrain (terrain/geometry.hpp says how each engine builds each primitive); kept
  /// across reset(). Takes effect at once for ray tests and from the next reset() for the dynamics.
  void addTerrain(const terrain::Geometry& g);

  /// Starts a trial: rebuilds the scene and puts the robot's base-link frame at (p_WB, q_WB),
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

  /// A push: adds dv_W (world frame, m/s) to the linear velocity of the base, now, between physics
  /// steps. Only the base's velocity state changes: its angular velocity and every joint velocity
  /// stay, and since joint velocities are relative to the parent, every point of every body gains
  /// exactly dv_W. So the whole robot's linear momentum changes by robot total mass * dv_W (payload
  /// included) and its centre of mass velocity by dv_W; its angular momentum about the moving COM
  /// does not change. (IsaacLab's push_by_setting_velocity sets the root velocity the same way.)
  /// Bullet: the multibody's base (COM) velocity; MuJoCo: the free joint's linear qvel (the base
  /// origin's velocity in world axes; a rigid base's points all move by the same dv). Throws
  /// gecco::Error for a fixed base or a non-finite dv_W.
  void applyBaseVelocityChange(const Vec3& dv_W);

  /// One physics step: the actuator's torques from the current state (an explicit model), applied
  /// as joint torques for the step; an implicit drive (ImplicitPdActuator) and the robot's joint
  /// dynamics (armature, friction, damping; RobotConfig::joint_dynamics) are the engine's to solve
  /// inside the step, with the contacts (docs/joint_dynamics.md gives each engine's discrete law).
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

  /// Ray test against the terrain only (never the robot), straight down from (x, y, z_from) to
  /// z_to; the height of the first hit, if any.
  std::optional<double> rayTestDown(double x, double y, double z_from, double z_to) const;

  double time() const { return time_; }
  /// Wall seconds spent inside the engine's step since construction (profile_physics only).
  double physicsSeconds() const { return physics_seconds_; }
  /// Wall seconds spent in the actuator model (profile_physics only).
  double actuatorSeconds() const { return actuator_seconds_; }
  int numJoints() const { return num_joints_; }
  /// The robot as simulated: the model given to the constructor with WorldOptions::payload merged
  /// into its base body.
  const robot::Robot& robot() const { return robot_; }
  const WorldOptions& options() const { return options_; }
  Engine engine() const { return options_.engine; }

 private:
  /// Sums the terrain's normal force on every body from the backend's contacts of the last step.
  void sumBodyForces();
  bool terminationContactNow();
  /// The actuator's implicit drive with motor_strength applied (null: none), as the backend gets it.
  const ImplicitDrive* scaledDrive();
  robot::Robot robot_;
  WorldOptions options_;
  int num_joints_ = 0;
  std::unique_ptr<detail::Backend> backend_;
  std::unique_ptr<Actuator> actuator_;
  ImplicitDrive scaled_drive_;  // scaledDrive()'s storage
  VecX q_des_, q_, qd_, tau_;
  // Actuation delay line: delay_steps_ + 1 target vectors, a ring written once per physics step.
  int delay_steps_ = 0;
  std::vector<VecX> target_line_;
  std::size_t target_head_ = 0;
  double time_ = 0.0;
  double physics_seconds_ = 0.0;
  double actuator_seconds_ = 0.0;
  // A termination body touched the terrain in some physics step since the last readState: a
  // contact that lasts less than a policy step's decimation is still a termination.
  bool terminating_contact_latched_ = false;
  std::vector<int> termination_bodies_;
  std::vector<detail::FootSpec> foot_specs_;    // robot.yaml feet, resolved to bodies
  std::vector<std::vector<int>> foot_legs_;     // per foot: its body and its ancestors, the base left out
  std::vector<std::vector<bool>> foot_on_link_; // per foot: which shapes of its body are its frame link's
  std::vector<detail::TerrainContact> contacts_;  // scratch: the backend's contacts of the last step
  std::vector<double> body_force_;  // scratch: per body, the terrain's normal force in the last step
};

}  // namespace gecco::sim
