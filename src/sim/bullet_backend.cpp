// The Bullet backend of sim::World: btMultiBody (Featherstone) in double precision.
//
// Read ../shared/reference/bullet_pitfalls.md before changing anything here: every setting below
// that looks redundant replaces one of Bullet's hidden defaults.
#include <chrono>

#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include <fmt/format.h>

#include "backend.hpp"
#include "gecco/core/error.hpp"

static_assert(sizeof(btScalar) == sizeof(double), "gecco-bench needs Bullet built in double precision (BT_USE_DOUBLE_PRECISION)");

namespace gecco::sim {

const char* frictionName(BulletOptions::Friction f) {
  switch (f) {
    case BulletOptions::Friction::OneDirection: return "one_direction";
    case BulletOptions::Friction::Pyramid: return "pyramid";
    case BulletOptions::Friction::Cone: return "cone";
  }
  return "?";
}

namespace detail {

std::string bulletVersion() { return fmt::format("{}.{}", BT_BULLET_VERSION / 100, BT_BULLET_VERSION % 100); }

// The line every committed Bullet result carries in its header: its format is part of the results
// (resume and merge compare it), so fields are added at the end, never moved.
std::string bulletDescribe(const WorldOptions& o) {
  const BulletOptions& b = o.bullet;
  return fmt::format(
      "bullet {} double; dt={} gravity={} solver=btMultiBodyConstraintSolver iterations={} contact_erp={} "
      "joint_erp={} friction_erp={} global_cfm={} linear_slop={} warmstarting={} friction_model={} "
      "split_impulse=0 friction=robot {} x ground {} (combined {}; robot dynamic {} unused) restitution={} "
      "friction_anchors={} self_collision={} (parent-child excluded) link_damping={} max_joint_velocity={} "
      "max_applied_impulse={} joint_limits={} joint_limit_max_impulse={} gyro={} hull_margin={} "
      "contact_stiffness={} contact_damping={} explicit joint torques every step, no joint motors",
      BT_BULLET_VERSION, o.dt, o.gravity, b.solver_iterations, b.contact_erp, b.joint_erp, b.friction_erp,
      b.global_cfm, b.linear_slop, b.warmstarting_factor, frictionName(b.friction_model), o.friction_robot_static,
      o.friction_ground, o.friction_robot_static * o.friction_ground, o.friction_robot_dynamic, o.restitution,
      b.friction_anchors ? 1 : 0, o.self_collision ? 1 : 0, b.link_damping, b.max_joint_velocity,
      b.max_applied_impulse, o.joint_limits ? 1 : 0, b.joint_limit_max_impulse, b.gyroscopic_term ? 1 : 0,
      b.convex_hull_margin, b.contact_stiffness, b.contact_damping) + (o.fixed_base ? " fixed_base=1" : "");
}

namespace {

btVector3 bt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
Vec3 eig(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }
btQuaternion bt(const Quat& q) { return btQuaternion(q.x(), q.y(), q.z(), q.w()); }
Quat eig(const btQuaternion& q) { return Quat(q.w(), q.x(), q.y(), q.z()); }
btTransform bt(const Iso3& T) {
  Quat q(T.rotation());
  q.normalize();
  return btTransform(bt(q), bt(Vec3(T.translation())));
}
Iso3 eig(const btTransform& T) {
  Iso3 out = Iso3::Identity();
  out.linear() = eig(T.getRotation()).normalized().toRotationMatrix();
  out.translation() = eig(T.getOrigin());
  return out;
}

// Collision filter groups: the terrain is static, the robot default; rays look at static only.
constexpr int kTerrainGroup = btBroadphaseProxy::StaticFilter;
constexpr int kTerrainMask = btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter;
constexpr int kRobotGroup = btBroadphaseProxy::DefaultFilter;
constexpr int kRobotMask = btBroadphaseProxy::AllFilter;
constexpr int kTerrainTag = 1;  // btCollisionObject user index marking terrain

// The robot's collider of a manifold between robot `mb` and the terrain (and, if asked, whether it
// is the manifold's body A), or null for any other pair.
const btMultiBodyLinkCollider* robotAgainstTerrain(const btPersistentManifold* man, const btMultiBody* mb,
                                                   bool* robot_is_a = nullptr) {
  const auto* c0 = btMultiBodyLinkCollider::upcast(man->getBody0());
  const auto* c1 = btMultiBodyLinkCollider::upcast(man->getBody1());
  const bool a = c0 && c0->m_multiBody == mb && man->getBody1()->getUserIndex() == kTerrainTag;
  if (robot_is_a) *robot_is_a = a;
  if (a) return c0;
  if (c1 && c1->m_multiBody == mb && man->getBody0()->getUserIndex() == kTerrainTag) return c1;
  return nullptr;
}

// A moving body as Bullet needs it: its COM principal-axes frame C relative to the URDF body frame B.
struct BodyInfo {
  Iso3 T_BC = Iso3::Identity();
  double mass = 0.0;
  Vec3 inertia_C = Vec3::Zero();   // principal moments
  btCompoundShape* shape = nullptr;  // owned by Impl::shapes
  std::vector<Vec3> shape_origins_C;  // for body_min_z
};

struct FootInfo {
  int body = -1;
  Vec3 p_C = Vec3::Zero();  // contact-sphere centre in the body's COM frame
};

struct TerrainObject {
  btCollisionShape* shape = nullptr;
  btTransform T_W;
};

// Bullet's collision configuration holds the manifold and collision-algorithm pools, which it
// allocates and touches page by page when built: with a World per trial that was 1.3 % of a 10 s
// trial's run time. Once a World's scene is destroyed the pools are empty again, which is exactly
// the state reset() reuses them in (a trial after reset() equals a fresh World's, bit for bit), so
// a World hands its configuration on to the next World built. The pools are not thread-safe, but a
// configuration belongs to one World at a time; the spares are process-wide rather than per thread
// because the runner starts fresh worker threads for every run, whose thread-local spares died with
// them (a 2-thread run of 32 trials spent 1.6 % of its time building Worlds, against 0.7 % with one).
// Spares are only what Worlds alive at once already held (one per batch slot per worker, ~0.45 MB
// each); the cap is a backstop.
constexpr std::size_t kMaxSpareCollisionConfigs = 64;
struct SpareCollisionConfigs {
  std::mutex mutex;
  std::vector<std::unique_ptr<btDefaultCollisionConfiguration>> configs;
};
// Never destroyed: a World destroyed during static destruction may still hand its configuration back.
SpareCollisionConfigs& spares() {
  static auto* s = new SpareCollisionConfigs;
  return *s;
}

std::unique_ptr<btDefaultCollisionConfiguration> takeCollisionConfig() {
  {
    std::lock_guard<std::mutex> lock(spares().mutex);
    auto& spare = spares().configs;
    if (!spare.empty()) {
      auto c = std::move(spare.back());
      spare.pop_back();
      return c;
    }
  }
  // Bullet's default pools (4096 manifolds and 4096 algorithms) are zeroed at construction: ~5 MB of
  // memset per World. The robot and terrain need far fewer; past the pool Bullet falls back to the heap.
  btDefaultCollisionConstructionInfo pools;
  pools.m_defaultMaxPersistentManifoldPoolSize = 256;
  pools.m_defaultMaxCollisionAlgorithmPoolSize = 256;
  return std::make_unique<btDefaultCollisionConfiguration>(pools);
}

void giveBackCollisionConfig(std::unique_ptr<btDefaultCollisionConfiguration> c) {
  if (!c) return;
  std::lock_guard<std::mutex> lock(spares().mutex);
  if (spares().configs.size() < kMaxSpareCollisionConfigs) spares().configs.push_back(std::move(c));
}

// Joint-space rows that Bullet's btMultiBody has no field for, solved by its constraint solver with
// the contacts in every step (so that they act against contact impulses too, as in MuJoCo and PhysX):
//  - passive (armature a, viscous damping b): impulse a (qd0 - qd') - dt b qd', where qd0 is the joint
//    velocity at the start of the step and qd' the one at its end. The solver's velocities already
//    carry this step's applied and bias forces through M (btMultiBody's mass matrix), so the row
//    makes the step's velocity change obey (M + a) dqd = dt (tau - h) + J^T lambda: armature added to
//    the joint's diagonal of the mass matrix, and damping integrated implicitly.
//  - drive (implicit PD): bounded by +-dt effort_limit, an impulse c - K qd' whose K and c make the
//    step reproduce the continuous PD's two modes exactly for the joint's effective inertia M (its
//    J M^-1 J^T in this configuration plus its armature): velocity update qd' = alpha qd0 +
//    beta (q_des - q0) with alpha = mu1 mu2, beta = (1 + alpha - mu1 - mu2) / dt, mu = exp(r dt) for
//    the roots r of M r^2 + kd r + kp. Implicit Euler (PhysX's drive) settles 8-11 % slower than
//    the continuous law at kp 300 / kd 10 on ANYmal's knee, MuJoCo's implicitfast 9-15 % faster;
//    this settles within 2.5 % (tests/sim/test_joint_dynamics.cpp).
//  - friction (Coulomb): qd' = 0 with the impulse bounded by +-dt friction.
// Each soft row "impulse = K (v_hat - qd')" is a constraint qd' + impulse / K = v_hat: compliance
// 1/K, written into Bullet's row as its CFM (solver: d_lambda = rhs - cfm lambda - J dv jacDiagABInv).
class JointRows final : public btMultiBodyConstraint {
 public:
  enum class Kind { Passive, Drive, Friction };
  struct Row {
    Kind kind;
    int link;          // Bullet link of the joint
    int joint;         // policy joint index
    double a = 0.0, b = 0.0;   // passive: armature, damping
    double kp = 0.0, kd = 0.0, limit = 0.0;  // drive gains and effort limit; friction: limit
  };

  JointRows(btMultiBody* mb, std::vector<Row> rows)
      : btMultiBodyConstraint(mb, mb, 0, 0, static_cast<int>(rows.size()), false, MULTIBODY_CONSTRAINT_1DOF_JOINT_MOTOR),
        rows_(std::move(rows)) {}

  void finalizeMultiDof() override {
    allocateJacobiansMultiDof();
    for (int r = 0; r < getNumRows(); ++r) jacobianA(r)[6 + m_bodyA->getLink(rows_[r].link).m_dofOffset] = 1;
    m_numDofsFinalized = m_jacSizeBoth;
  }
  int getIslandIdA() const override { return islandId(); }
  int getIslandIdB() const override { return islandId(); }
  void debugDraw(btIDebugDraw*) override {}

  /// The start-of-step state and the targets (policy order) for the next stepSimulation.
  void setStep(const VecX* q0, const VecX* qd0, const VecX* q_des) {
    q0_ = q0;
    qd0_ = qd0;
    q_des_ = q_des;
  }
  const std::vector<Row>& rows() const { return rows_; }

  void createConstraintRows(btMultiBodyConstraintArray& out, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override {
    if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
    const double dt = info.m_timeStep;
    const btVector3 zero(0, 0, 0);
    for (int r = 0; r < getNumRows(); ++r) {
      const Row& row = rows_[r];
      btMultiBodySolverConstraint& c = out.expandNonInitializing();
      // Fills the Jacobian, the joint-space response and jacDiagABInv = 1 / (J M^-1 J^T); the
      // right-hand side and the bounds are then this row's own.
      fillMultiBodyConstraint(c, data, jacobianA(r), jacobianB(r), zero, zero, zero, zero, 0.0, info, 0.0, 0.0);
      c.m_orgConstraint = this;
      c.m_orgDofIndex = r;
      const double qd = m_bodyA->getJointVel(row.link);  // this step's unconstrained velocity
      const double inv_m = 1.0 / c.m_jacDiagABInv;         // J M^-1 J^T
      double K = 0.0, target = 0.0, lo = -SIMD_INFINITY, hi = SIMD_INFINITY;
      switch (row.kind) {
        case Kind::Passive:
          K = row.a + dt * row.b;
          target = row.a * (*qd0_)[row.joint] / K;
          break;
        case Kind::Drive: {
          const double M = 1.0 / inv_m + row.a;
          const double sigma = 0.5 * row.kd / M, disc = sigma * sigma - row.kp / M;
          double mu_sum;  // mu1 + mu2, real for real and complex roots alike
          if (disc >= 0) {
            const double sq = std::sqrt(disc);
            mu_sum = std::exp((sq - sigma) * dt) + std::exp(-(sq + sigma) * dt);
          } else {
            mu_sum = 2.0 * std::exp(-sigma * dt) * std::cos(std::sqrt(-disc) * dt);
          }
          const double alpha = std::max(std::exp(-2.0 * sigma * dt), 1e-12);
          const double beta = (1.0 + alpha - mu_sum) / dt;
          // Alone on the joint: M (qd' - qd0) = spring - K qd'  =>  qd' = (M qd0 + spring) / (M + K).
          K = M * (1.0 - alpha) / alpha;
          const double spring = beta * ((*q_des_)[row.joint] - (*q0_)[row.joint]) * M / alpha;
          target = K > 0 ? spring / K : 0.0;
          if (!(K > 1e-12 * M)) {
            // No damping: no compliance to write the row with; the spring acts as a bounded impulse.
            K = 0.0;
            target = 0.0;
            lo = hi = std::clamp(spring, -dt * row.limit, dt * row.limit);
            break;
          }
          lo = -dt * row.limit;
          hi = dt * row.limit;
          break;
        }
        case Kind::Friction:
          lo = -dt * row.limit;
          hi = dt * row.limit;
          break;
      }
      const double compliance = K > 0 ? 1.0 / K : 0.0;
      c.m_jacDiagABInv = 1.0 / (inv_m + compliance);
      c.m_rhs = (target - qd) * c.m_jacDiagABInv;
      c.m_rhsPenetration = 0;
      c.m_cfm = compliance * c.m_jacDiagABInv;
      c.m_lowerLimit = lo;
      c.m_upperLimit = hi;
      c.m_appliedImpulse = 0;  // Bullet's articulated warm start replaces it (installJointRows)
      c.m_appliedPushImpulse = 0;
    }
  }

 private:
  int islandId() const {
    if (const auto* col = m_bodyA->getBaseCollider()) return col->getIslandTag();
    for (int i = 0; i < m_bodyA->getNumLinks(); ++i)
      if (m_bodyA->getLink(i).m_collider) return m_bodyA->getLink(i).m_collider->getIslandTag();
    return -1;
  }
  std::vector<Row> rows_;
  const VecX* q0_ = nullptr;
  const VecX* qd0_ = nullptr;
  const VecX* q_des_ = nullptr;
};


class BulletBackend final : public Backend {
 public:
  BulletBackend(const robot::Robot& robot, const WorldOptions& options, const std::vector<FootSpec>& feet);
  ~BulletBackend() override;

  void addTerrain(const terrain::Geometry& g) override;
  void reset(const Iso3& T_WB, const VecX& q, const VecX& qd, const Vec3& v_WBcom_W, const Vec3& w_WB_W) override;
  void setJointDynamics(const robot::JointDynamics& jd, const ImplicitDrive* drive) override;
  void jointState(VecX& q, VecX& qd) const override;
  void step(const VecX& tau, const VecX& q_target, const VecX& q0, const VecX& qd0) override;
  void driveTorques(VecX& tau) const override;
  void addBaseVelocity(const Vec3& dv_W) override;
  void readRaw(RawState& raw, robot::RobotState& out) override;
  void terrainContacts(std::vector<TerrainContact>& out) const override;
  std::optional<double> rayTestDown(double x, double y, double z_from, double z_to) const override;

 private:
  void destroyScene();
  void addTerrainObject(const TerrainObject& t);
  /// (Re)builds the joint-space rows of the joint dynamics and an implicit drive in the scene.
  void installJointRows();

  const robot::RobotModel& model_;
  const WorldOptions options_;
  int num_joints_ = 0;
  robot::JointDynamics joint_dynamics_;
  std::optional<ImplicitDrive> drive_;

  // Static: built once.
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<std::vector<double>>> heightfield_data_;  // Bullet keeps pointers, not copies
  std::vector<std::unique_ptr<btTriangleMesh>> meshes_;
  std::vector<BodyInfo> bodies_;
  std::vector<FootInfo> feet_;
  std::vector<int> policy_to_link_;   // policy joint i -> Bullet link index
  std::vector<TerrainObject> terrain_;
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config_;

  // The scene: everything with state, rebuilt by reset().
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;
  std::unique_ptr<btMultiBody> mb_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;  // base first
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits_;
  std::unique_ptr<JointRows> joint_rows_;  // null when the robot has no joint dynamics and no implicit drive
  std::vector<std::unique_ptr<btCollisionObject>> terrain_objects_;

  // Scratch, sized once.
  btAlignedObjectArray<btQuaternion> scratch_q_;
  btAlignedObjectArray<btVector3> scratch_v_;
  btAlignedObjectArray<btVector3> link_omega_, link_vel_;
  // The links' m_cachedWorldTransform lag the state after step(). Only readRaw uses them (Bullet
  // recomputes them at the start of every stepSimulation, in solveExternalForces, before any use),
  // so they are brought up to date there: once per policy step instead of once per physics step.
  bool link_transforms_stale_ = false;
};

BulletBackend::BulletBackend(const robot::Robot& robot, const WorldOptions& options, const std::vector<FootSpec>& feet)
    : model_(robot.model), options_(options) {
  const auto& model = model_;
  const auto& cfg = robot.config;
  if (options_.bullet.solver_iterations < 1) throw Error("sim::BulletOptions: solver_iterations must be >= 1");
  collision_config_ = takeCollisionConfig();

  // Bodies: COM principal-axes frames and compound collision shapes.
  bodies_.resize(model.bodies.size());
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    const auto& body = model.bodies[b];
    auto& info = bodies_[b];
    info.mass = body.inertial.mass;
    if (!(info.mass > 0))
      throw Error(fmt::format("{}: body '{}' has no mass; Bullet needs a positive mass for every moving body",
                              model.source.string(), body.name));
    Eigen::SelfAdjointEigenSolver<Mat3> es(0.5 * (body.inertial.I_Com_B + body.inertial.I_Com_B.transpose()));
    Mat3 R = es.eigenvectors();
    if (R.determinant() < 0) R.col(2) = -R.col(2);
    info.T_BC.linear() = R;
    info.T_BC.translation() = body.inertial.p_BCom;
    info.inertia_C = es.eigenvalues().cwiseMax(1e-9);

    auto compound = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/true,
                                                      static_cast<int>(body.collisions.size()));
    const Iso3 T_CB = info.T_BC.inverse();
    for (const auto& s : body.collisions) {
      std::unique_ptr<btCollisionShape> child;
      switch (s.type) {
        case robot::ShapeType::Box:
          child = std::make_unique<btBoxShape>(bt(Vec3(0.5 * s.size)));
          break;
        case robot::ShapeType::Cylinder:
          child = std::make_unique<btCylinderShapeZ>(btVector3(s.size[0], s.size[0], 0.5 * s.size[1]));
          break;
        case robot::ShapeType::Sphere:
          child = std::make_unique<btSphereShape>(s.size[0]);
          break;
        case robot::ShapeType::ConvexHull: {
          auto hull = std::make_unique<btConvexHullShape>();
          for (const auto& p : s.points) hull->addPoint(bt(p), false);
          hull->setMargin(options_.bullet.convex_hull_margin);
          hull->recalcLocalAabb();
          child = std::move(hull);
          break;
        }
      }
      // The compound's children are the body's collisions in order: a contact's child index is the
      // shape's index in Body::collisions (TerrainContact::shape).
      const Iso3 T_CS = T_CB * s.T_BS;
      compound->addChildShape(bt(T_CS), child.get());
      info.shape_origins_C.push_back(T_CS.translation());
      shapes_.push_back(std::move(child));
    }
    info.shape = compound.get();
    shapes_.push_back(std::move(compound));
  }

  num_joints_ = static_cast<int>(cfg.joint_order.size());
  for (const auto& name : cfg.joint_order) policy_to_link_.push_back(model.bodyOfJoint(name) - 1);
  for (const auto& f : feet) {
    FootInfo fi;
    fi.body = f.body;
    fi.p_C = bodies_[f.body].T_BC.inverse() * f.p_B;
    feet_.push_back(fi);
  }
}

BulletBackend::~BulletBackend() {
  destroyScene();
  giveBackCollisionConfig(std::move(collision_config_));
}

void BulletBackend::destroyScene() {
  if (world_) {
    for (auto& c : limits_) world_->removeMultiBodyConstraint(c.get());
    if (joint_rows_) world_->removeMultiBodyConstraint(joint_rows_.get());
    if (mb_) world_->removeMultiBody(mb_.get());
    for (auto& c : colliders_) world_->removeCollisionObject(c.get());
    for (auto& o : terrain_objects_) world_->removeCollisionObject(o.get());
  }
  limits_.clear();
  joint_rows_.reset();
  colliders_.clear();
  terrain_objects_.clear();
  mb_.reset();
  world_.reset();
  solver_.reset();
  broadphase_.reset();
  dispatcher_.reset();
}

void BulletBackend::addTerrainObject(const TerrainObject& t) {
  auto obj = std::make_unique<btCollisionObject>();
  obj->setCollisionShape(t.shape);
  obj->setWorldTransform(t.T_W);
  obj->setFriction(options_.friction_ground);
  obj->setRestitution(options_.restitution);
  obj->setRollingFriction(0);
  obj->setSpinningFriction(0);
  obj->setUserIndex(kTerrainTag);
  obj->setCollisionFlags(obj->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
  world_->addCollisionObject(obj.get(), kTerrainGroup, kTerrainMask);
  terrain_objects_.push_back(std::move(obj));
}
void BulletBackend::addTerrain(const terrain::Geometry& g) {
  std::vector<TerrainObject> added;
  for (const auto& b : g.boxes) {
    if (!(b.half_extents.minCoeff() > 0)) throw Error("terrain box with a non-positive half extent");
    auto shape = std::make_unique<btBoxShape>(bt(b.half_extents));
    TerrainObject t;
    t.shape = shape.get();
    // Box::orientation() = Rz(yaw) * Ry(pitch): slopes are tilted boxes (terrain/geometry.hpp).
    const Quat q_WB = b.orientation();
    t.T_W = btTransform(btQuaternion(q_WB.x(), q_WB.y(), q_WB.z(), q_WB.w()), bt(b.center));
    added.push_back(t);
    shapes_.push_back(std::move(shape));
  }
  for (const auto& hf : g.heightfields) {
    if (hf.nx < 2 || hf.ny < 2 || hf.heights.size() != static_cast<std::size_t>(hf.nx) * hf.ny || !(hf.spacing > 0))
      throw Error(fmt::format("terrain heightfield: need nx, ny >= 2, nx*ny heights and spacing > 0 (got {} x {}, "
                              "{} heights, spacing {})", hf.nx, hf.ny, hf.heights.size(), hf.spacing));
    auto data = std::make_unique<std::vector<double>>(hf.heights);
    const auto [mn, mx] = std::minmax_element(data->begin(), data->end());
    double lo = *mn, hi = *mx;
    if (hi - lo < 1e-6) {  // a flat field still needs a non-empty AABB
      lo -= 0.5e-6;
      hi += 0.5e-6;
    }
    // Bullet reads sample (x, y) at data[y * width + x], the x-fastest layout of HeightField.
    // flipQuadEdges = true splits each cell along (ix, iy)-(ix+1, iy+1), IsaacLab's diagonal.
    auto shape = std::make_unique<btHeightfieldTerrainShape>(hf.nx, hf.ny, data->data(), lo, hi, 2, true);
    shape->setLocalScaling(btVector3(hf.spacing, hf.spacing, 1.0));
    // The shape is centred on its AABB: grid middle in x/y and the middle of [lo, hi] in z.
    TerrainObject t;
    t.shape = shape.get();
    t.T_W = btTransform(btQuaternion::getIdentity(),
                        btVector3(hf.origin.x() + 0.5 * (hf.nx - 1) * hf.spacing,
                                  hf.origin.y() + 0.5 * (hf.ny - 1) * hf.spacing, 0.5 * (lo + hi)));
    added.push_back(t);
    shapes_.push_back(std::move(shape));
    heightfield_data_.push_back(std::move(data));
  }
  for (const auto& m : g.meshes) {
    if (m.triangles.empty()) continue;
    auto mesh = std::make_unique<btTriangleMesh>(/*use32bitIndices=*/true, /*use4componentVertices=*/false);
    for (const auto& tri : m.triangles) {
      for (int k : tri)
        if (k < 0 || k >= static_cast<int>(m.vertices.size()))
          throw Error(fmt::format("terrain mesh: triangle index {} out of range ({} vertices)", k, m.vertices.size()));
      mesh->addTriangle(bt(m.vertices[tri[0]]), bt(m.vertices[tri[1]]), bt(m.vertices[tri[2]]), false);
    }
    auto shape = std::make_unique<btBvhTriangleMeshShape>(mesh.get(), true, true);
    TerrainObject t;
    t.shape = shape.get();
    t.T_W.setIdentity();
    added.push_back(t);
    shapes_.push_back(std::move(shape));
    meshes_.push_back(std::move(mesh));
  }
  for (const auto& t : added) {
    terrain_.push_back(t);
    if (world_) addTerrainObject(t);
  }
}

void BulletBackend::reset(const Iso3& T_WB, const VecX& q, const VecX& qd, const Vec3& v_WBcom_W,
                          const Vec3& w_WB_W) {
  const auto& model = model_;
  const auto& o = options_;
  destroyScene();

  dispatcher_ = std::make_unique<btCollisionDispatcher>(collision_config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btMultiBodyConstraintSolver>();
  world_ = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(),
                                                      collision_config_.get());
  auto& w = *world_;
  w.setGravity(btVector3(0, 0, -o.gravity));
  btContactSolverInfo& si = w.getSolverInfo();
  si.m_numIterations = o.bullet.solver_iterations;
  si.m_erp = o.bullet.joint_erp;
  si.m_erp2 = o.bullet.contact_erp;
  si.m_frictionERP = o.bullet.friction_erp;
  si.m_globalCfm = o.bullet.global_cfm;
  si.m_frictionCFM = 0;
  si.m_linearSlop = o.bullet.linear_slop;
  si.m_warmstartingFactor = o.bullet.warmstarting_factor;
  si.m_articulatedWarmstartingFactor = o.bullet.warmstarting_factor;
  si.m_splitImpulse = 0;  // not implemented for multibody contacts anyway; pinned for the record
  si.m_restitution = o.restitution;
  si.m_timeStep = o.dt;
  si.m_sor = 1.0;
  si.m_damping = 1.0;
  si.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_SIMD;
  if (o.bullet.friction_model == BulletOptions::Friction::Pyramid)
    si.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_DISABLE_IMPLICIT_CONE_FRICTION;
  else if (o.bullet.friction_model == BulletOptions::Friction::Cone)
    si.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  si.m_leastSquaresResidualThreshold = 0;
  si.m_minimumSolverBatchSize = 128;
  si.m_restitutionVelocityThreshold = 0.2;

  // The multibody, in COM frames.
  const int nlinks = static_cast<int>(model.bodies.size()) - 1;
  const auto& base = bodies_[0];
  mb_ = std::make_unique<btMultiBody>(nlinks, base.mass, bt(base.inertia_C), o.fixed_base, /*canSleep=*/false);
  auto& mb = *mb_;
  for (int l = 0; l < nlinks; ++l) {
    const auto& body = model.bodies[l + 1];
    const auto& child = bodies_[l + 1];
    const auto& parent = bodies_[body.parent];
    // J = the joint frame = this body's frame at q = 0.
    const Iso3 T_PcJ = parent.T_BC.inverse() * body.T_PJ;
    const Iso3 T_CcJ = child.T_BC.inverse();
    Quat rot_Cc_Pc(T_CcJ.linear() * T_PcJ.linear().transpose());
    rot_Cc_Pc.normalize();
    const Vec3 axis_Cc = T_CcJ.linear() * body.axis_J.normalized();
    const Vec3 p_Pc_pivot = T_PcJ.translation();
    const Vec3 pivot_to_com_Cc = -T_CcJ.translation();
    switch (body.joint_type) {
      case robot::JointType::Revolute:
      case robot::JointType::Continuous:
        mb.setupRevolute(l, child.mass, bt(child.inertia_C), body.parent - 1, bt(rot_Cc_Pc), bt(axis_Cc),
                         bt(p_Pc_pivot), bt(pivot_to_com_Cc), /*disableParentCollision=*/true);
        break;
      case robot::JointType::Prismatic:
        mb.setupPrismatic(l, child.mass, bt(child.inertia_C), body.parent - 1, bt(rot_Cc_Pc), bt(axis_Cc),
                          bt(p_Pc_pivot), bt(pivot_to_com_Cc), /*disableParentCollision=*/true);
        break;
      case robot::JointType::Floating:
        throw Error(fmt::format("{}: body '{}' has a floating joint below the base", model.source.string(), body.name));
    }
  }
  mb.finalizeMultiDof();
  mb.setHasSelfCollision(o.self_collision);
  mb.setLinearDamping(o.bullet.link_damping);
  mb.setAngularDamping(o.bullet.link_damping);
  mb.setMaxCoordinateVelocity(o.bullet.max_joint_velocity);
  mb.setMaxAppliedImpulse(o.bullet.max_applied_impulse);
  mb.setUseGyroTerm(o.bullet.gyroscopic_term);
  mb.useRK4Integration(false);
  mb.setCanSleep(false);

  // Initial state.
  mb.setBaseWorldTransform(bt(T_WB * base.T_BC));
  mb.setBaseVel(bt(v_WBcom_W));
  mb.setBaseOmega(bt(w_WB_W));
  for (int i = 0; i < num_joints_; ++i) {
    mb.setJointPos(policy_to_link_[i], q[i]);
    mb.setJointVel(policy_to_link_[i], qd.size() ? qd[i] : 0.0);
  }
  mb.forwardKinematics(scratch_q_, scratch_v_);
  mb.updateCollisionObjectWorldTransforms(scratch_q_, scratch_v_);
  link_transforms_stale_ = false;

  // Colliders.
  for (int l = -1; l < nlinks; ++l) {
    auto col = std::make_unique<btMultiBodyLinkCollider>(&mb, l);
    col->setCollisionShape(bodies_[l + 1].shape);
    col->setWorldTransform(l < 0 ? mb.getBaseWorldTransform() : mb.getLink(l).m_cachedWorldTransform);
    col->setFriction(o.friction_robot_static);
    col->setRestitution(o.restitution);
    col->setRollingFriction(0);
    col->setSpinningFriction(0);
    col->setUserIndex(-1);
    if (o.bullet.friction_anchors) col->setCollisionFlags(col->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
    if (o.bullet.contact_stiffness > 0) col->setContactStiffnessAndDamping(o.bullet.contact_stiffness, o.bullet.contact_damping);
    w.addCollisionObject(col.get(), kRobotGroup, kRobotMask);
    if (l < 0) mb.setBaseCollider(col.get());
    else mb.getLink(l).m_collider = col.get();
    colliders_.push_back(std::move(col));
  }
  w.addMultiBody(mb_.get());

  if (o.joint_limits) {
    for (int l = 0; l < nlinks; ++l) {
      const auto& body = model.bodies[l + 1];
      if (body.joint_type == robot::JointType::Continuous) continue;
      if (!(body.lower < body.upper) || !std::isfinite(body.lower) || !std::isfinite(body.upper)) continue;
      auto c = std::make_unique<btMultiBodyJointLimitConstraint>(&mb, l, body.lower, body.upper);
      c->setMaxAppliedImpulse(o.bullet.joint_limit_max_impulse);
      w.addMultiBodyConstraint(c.get());
      limits_.push_back(std::move(c));
    }
  }
  installJointRows();
  for (const auto& t : terrain_) addTerrainObject(t);

  link_omega_.resize(nlinks + 1);
  link_vel_.resize(nlinks + 1);
  scratch_q_.resize(nlinks + 1);
  scratch_v_.resize(nlinks + 1);
}

void BulletBackend::installJointRows() {
  if (!world_) return;  // the first reset() installs them
  if (joint_rows_) {
    world_->removeMultiBodyConstraint(joint_rows_.get());
    joint_rows_.reset();
  }
  const robot::JointDynamics& jd = joint_dynamics_;
  auto value = [&](const VecX& v, int i) { return v.size() == num_joints_ ? v[i] : 0.0; };
  const ImplicitDrive* drive = drive_ ? &*drive_ : nullptr;
  std::vector<JointRows::Row> rows;
  for (int i = 0; i < num_joints_; ++i) {
    const double a = value(jd.armature, i), b = value(jd.damping, i);
    if (a > 0 || b > 0) {
      JointRows::Row r{JointRows::Kind::Passive, policy_to_link_[i], i};
      r.a = a;
      r.b = b;
      rows.push_back(r);
    }
  }
  if (drive && (drive->kp > 0 || drive->kd > 0)) {
    for (int i = 0; i < num_joints_; ++i) {
      JointRows::Row r{JointRows::Kind::Drive, policy_to_link_[i], i};
      r.a = value(jd.armature, i);  // part of the inertia the drive moves
      r.kp = drive->kp;
      r.kd = drive->kd;
      r.limit = drive->limit(i);
      rows.push_back(r);
    }
  }
  for (int i = 0; i < num_joints_; ++i) {
    const double f = value(jd.friction, i);
    if (f > 0) {
      JointRows::Row r{JointRows::Kind::Friction, policy_to_link_[i], i};
      r.limit = f;
      rows.push_back(r);
    }
  }
  // Warm-start the joint rows from their previous step's impulses, as Bullet does for contacts: the
  // drive and armature impulses change little from step to step, and 10 Gauss-Seidel sweeps shared
  // with the contacts do not converge them from zero (the MuJoCo Warp ANYmal policy drifted 0.8 m
  // sideways in 10 s without it, 0.43 m with it: docs/joint_dynamics.md). Only worlds with joint
  // rows: the others keep their solver settings bit for bit.
  btContactSolverInfo& si = world_->getSolverInfo();
  si.m_solverMode &= ~SOLVER_USE_ARTICULATED_WARMSTARTING;
  if (rows.empty()) return;
  si.m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
  joint_rows_ = std::make_unique<JointRows>(mb_.get(), std::move(rows));
  joint_rows_->finalizeMultiDof();
  world_->addMultiBodyConstraint(joint_rows_.get());
}


void BulletBackend::setJointDynamics(const robot::JointDynamics& jd, const ImplicitDrive* drive) {
  joint_dynamics_ = jd;
  drive_.reset();
  if (drive) drive_ = *drive;
  installJointRows();  // the first reset() installs them when there is no scene yet
}

void BulletBackend::jointState(VecX& q, VecX& qd) const {
  const auto& mb = *mb_;
  for (int i = 0; i < num_joints_; ++i) {
    q[i] = mb.getJointPos(policy_to_link_[i]);
    qd[i] = mb.getJointVel(policy_to_link_[i]);
  }
}

void BulletBackend::step(const VecX& tau, const VecX& q_target, const VecX& q0, const VecX& qd0) {
  auto& mb = *mb_;
  if (joint_rows_) joint_rows_->setStep(&q0, &qd0, &q_target);
  // Torques last exactly one stepSimulation (bullet3#2588): re-applied every step.
  mb.clearForcesAndTorques();
  for (int i = 0; i < num_joints_; ++i) mb.addJointTorque(policy_to_link_[i], tau[i]);
  // maxSubSteps = 0: exactly one step of dt, no interpolation.
  world_->stepSimulation(options_.dt, 0, options_.dt);
  link_transforms_stale_ = true;
}

void BulletBackend::driveTorques(VecX& tau) const {
  if (!drive_ || !joint_rows_) return;
  // The torque the drive applied: its row's impulse over dt.
  const auto& rows = joint_rows_->rows();
  for (int r = 0; r < static_cast<int>(rows.size()); ++r)
    if (rows[r].kind == JointRows::Kind::Drive) tau[rows[r].joint] = joint_rows_->getAppliedImpulse(r) / options_.dt;
}

void BulletBackend::addBaseVelocity(const Vec3& dv_W) {
  // The base's velocity state is its COM frame's, in world axes; the links' velocities are derived
  // from it and the joint rates, so every link gains the same dv.
  mb_->setBaseVel(mb_->getBaseVel() + bt(dv_W));
}

void BulletBackend::readRaw(RawState& raw, robot::RobotState& out) {
  if (link_transforms_stale_) {
    mb_->forwardKinematics(scratch_q_, scratch_v_);
    link_transforms_stale_ = false;
  }
  const auto& mb = *mb_;
  const int nb = static_cast<int>(model_.bodies.size());

  // Body poses: Bullet's link frames are COM frames C; URDF body frames are B = C * T_BC^-1.
  auto T_WC = [&](int b) -> btTransform {
    return b == 0 ? mb.getBaseWorldTransform() : mb.getLink(b - 1).m_cachedWorldTransform;
  };
  const Iso3 T_WC0 = eig(T_WC(0));
  raw.T_WB = T_WC0 * bodies_[0].T_BC.inverse();
  raw.p_WBcom = T_WC0.translation();
  raw.v_WBcom_W = eig(mb.getBaseVel());
  raw.w_WB_W = eig(mb.getBaseOmega());

  for (int i = 0; i < num_joints_; ++i) {
    out.q[i] = mb.getJointPos(policy_to_link_[i]);
    out.qd[i] = mb.getJointVel(policy_to_link_[i]);
  }

  out.body_min_z.assign(nb, std::numeric_limits<double>::infinity());
  for (int b = 0; b < nb; ++b) {
    const btTransform T = T_WC(b);
    for (const auto& p : bodies_[b].shape_origins_C)
      out.body_min_z[b] = std::min(out.body_min_z[b], double((T * bt(p)).z()));
    if (bodies_[b].shape_origins_C.empty()) out.body_min_z[b] = T.getOrigin().z();
  }

  // Feet: positions and velocities of the contact-sphere centres.
  mb.compTreeLinkVelocities(&link_omega_[0], &link_vel_[0]);
  for (std::size_t f = 0; f < feet_.size(); ++f) {
    const auto& fi = feet_[f];
    const btTransform T = T_WC(fi.body);
    const btVector3 p_C = bt(fi.p_C);
    out.feet[f].p_W = eig(T * p_C);
    out.feet[f].v_W = eig(T.getBasis() * (link_vel_[fi.body] + link_omega_[fi.body].cross(p_C)));
  }
}

void BulletBackend::terrainContacts(std::vector<TerrainContact>& out) const {
  out.clear();
  const int nm = dispatcher_->getNumManifolds();
  for (int m = 0; m < nm; ++m) {
    const btPersistentManifold* man = dispatcher_->getManifoldByIndexInternal(m);
    bool robot_is_a = false;
    const btMultiBodyLinkCollider* robot_col = robotAgainstTerrain(man, mb_.get(), &robot_is_a);
    if (!robot_col) continue;
    const int b = robot_col->m_link + 1;
    for (int k = 0; k < man->getNumContacts(); ++k) {
      const btManifoldPoint& pt = man->getContactPoint(k);
      if (pt.m_appliedImpulse <= 0) continue;
      TerrainContact c;
      c.body = b;
      // Bullet's compound algorithm stores the child shape's index on the compound's side.
      c.shape = robot_is_a ? pt.m_index0 : pt.m_index1;
      c.p_W = eig(robot_is_a ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
      c.normal_force = pt.m_appliedImpulse / options_.dt;
      out.push_back(c);
    }
  }
}

std::optional<double> BulletBackend::rayTestDown(double x, double y, double z_from, double z_to) const {
  const btVector3 from(x, y, z_from), to(x, y, z_to);
  btCollisionWorld::ClosestRayResultCallback cb(from, to);
  cb.m_collisionFilterGroup = kRobotGroup;
  cb.m_collisionFilterMask = kTerrainGroup;
  world_->rayTest(from, to, cb);
  if (!cb.hasHit()) return std::nullopt;
  return double(cb.m_hitPointWorld.z());
}

}  // namespace

std::unique_ptr<Backend> makeBulletBackend(const robot::Robot& robot, const WorldOptions& options,
                                           const std::vector<FootSpec>& feet) {
  return std::make_unique<BulletBackend>(robot, options, feet);
}

}  // namespace detail
}  // namespace gecco::sim
