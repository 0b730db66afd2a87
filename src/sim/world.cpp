// sim::World on Bullet's btMultiBody (Featherstone) in double precision.
//
// Read ../shared/reference/bullet_pitfalls.md before changing anything here: every setting below
// that looks redundant replaces one of Bullet's hidden defaults.
#include "gecco/sim/world.hpp"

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

#include "gecco/core/error.hpp"

static_assert(sizeof(btScalar) == sizeof(double), "gecco-bench needs Bullet built in double precision (BT_USE_DOUBLE_PRECISION)");

namespace gecco::sim {

const char* frictionName(WorldOptions::Friction f) {
  switch (f) {
    case WorldOptions::Friction::OneDirection: return "one_direction";
    case WorldOptions::Friction::Pyramid: return "pyramid";
    case WorldOptions::Friction::Cone: return "cone";
  }
  return "?";
}

std::string WorldOptions::describe() const {
  return fmt::format(
      "bullet {} double; dt={} gravity={} solver=btMultiBodyConstraintSolver iterations={} contact_erp={} "
      "joint_erp={} friction_erp={} global_cfm={} linear_slop={} warmstarting={} friction_model={} "
      "split_impulse=0 friction=robot {} x ground {} (combined {}; robot dynamic {} unused) restitution={} "
      "friction_anchors={} self_collision={} (parent-child excluded) link_damping={} max_joint_velocity={} "
      "max_applied_impulse={} joint_limits={} joint_limit_max_impulse={} gyro={} hull_margin={} "
      "contact_stiffness={} contact_damping={} explicit joint torques every step, no joint motors",
      BT_BULLET_VERSION, dt, gravity, solver_iterations, contact_erp, joint_erp, friction_erp, global_cfm,
      linear_slop, warmstarting_factor, frictionName(friction_model), friction_robot_static,
      friction_ground, friction_robot_static * friction_ground, friction_robot_dynamic, restitution,
      friction_anchors ? 1 : 0, self_collision ? 1 : 0, link_damping, max_joint_velocity, max_applied_impulse,
      joint_limits ? 1 : 0, joint_limit_max_impulse, gyroscopic_term ? 1 : 0, convex_hull_margin,
      contact_stiffness, contact_damping) + (fixed_base ? " fixed_base=1" : "");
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
  double radius = 0.03;
  std::vector<int> leg;     // the foot's body and its ancestors, the base left out
  std::vector<bool> on_link;  // per child shape of the body's compound: from the foot's frame link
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

}  // namespace

struct World::Impl {
  // Static: built once.
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<std::vector<double>>> heightfield_data;  // Bullet keeps pointers, not copies
  std::vector<std::unique_ptr<btTriangleMesh>> meshes;
  std::vector<BodyInfo> bodies;
  std::vector<FootInfo> feet;
  std::vector<int> policy_to_link;   // policy joint i -> Bullet link index
  std::vector<int> termination_bodies;
  std::vector<TerrainObject> terrain;
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;

  // The scene: everything with state, rebuilt by reset().
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::unique_ptr<btMultiBody> mb;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;  // base first
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;
  std::unique_ptr<JointRows> joint_rows;  // null when the robot has no joint dynamics and no implicit drive
  std::vector<std::unique_ptr<btCollisionObject>> terrain_objects;

  // Scratch, sized once.
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_v;
  mutable btAlignedObjectArray<btVector3> link_omega, link_vel;
  // The links' m_cachedWorldTransform lag the state after step(). Only readState uses them (Bullet
  // recomputes them at the start of every stepSimulation, in solveExternalForces, before any use),
  // so they are brought up to date there: once per policy step instead of once per physics step.
  bool link_transforms_stale = false;
  // A termination body touched the terrain in some physics step since the last readState: a
  // contact that lasts less than a policy step's decimation is still a termination.
  bool terminating_contact_latched = false;

  void destroyScene() {
    if (world) {
      for (auto& c : limits) world->removeMultiBodyConstraint(c.get());
      if (joint_rows) world->removeMultiBodyConstraint(joint_rows.get());
      if (mb) world->removeMultiBody(mb.get());
      for (auto& c : colliders) world->removeCollisionObject(c.get());
      for (auto& o : terrain_objects) world->removeCollisionObject(o.get());
    }
    limits.clear();
    joint_rows.reset();
    colliders.clear();
    terrain_objects.clear();
    mb.reset();
    world.reset();
    solver.reset();
    broadphase.reset();
    dispatcher.reset();
  }

  void addTerrainObject(const TerrainObject& t, const WorldOptions& o) {
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(t.shape);
    obj->setWorldTransform(t.T_W);
    obj->setFriction(o.friction_ground);
    obj->setRestitution(o.restitution);
    obj->setRollingFriction(0);
    obj->setSpinningFriction(0);
    obj->setUserIndex(kTerrainTag);
    obj->setCollisionFlags(obj->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
    world->addCollisionObject(obj.get(), kTerrainGroup, kTerrainMask);
    terrain_objects.push_back(std::move(obj));
  }
};

World::World(const robot::Robot& robot, const WorldOptions& options, std::unique_ptr<Actuator> actuator)
    : robot_(robot), options_(options), impl_(std::make_unique<Impl>()) {
  const auto& model = robot_.model;
  const auto& cfg = robot_.config;
  if (model.bodies.empty()) throw Error(fmt::format("{}: robot model has no bodies", model.source.string()));
  if (!(options_.dt > 0)) throw Error("sim::WorldOptions: dt must be positive");
  if (options_.solver_iterations < 1) throw Error("sim::WorldOptions: solver_iterations must be >= 1");
  auto& I = *impl_;
  I.collision_config = takeCollisionConfig();

  // Bodies: COM principal-axes frames and compound collision shapes.
  I.bodies.resize(model.bodies.size());
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    const auto& body = model.bodies[b];
    if (b > 0 && (body.parent < 0 || body.parent >= static_cast<int>(b)))
      throw Error(fmt::format("{}: body '{}' is not in topological order", model.source.string(), body.name));
    if (b == 0 && body.parent != -1)
      throw Error(fmt::format("{}: body 0 ('{}') must be the floating base", model.source.string(), body.name));
    auto& info = I.bodies[b];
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
          hull->setMargin(options_.convex_hull_margin);
          hull->recalcLocalAabb();
          child = std::move(hull);
          break;
        }
      }
      const Iso3 T_CS = T_CB * s.T_BS;
      compound->addChildShape(bt(T_CS), child.get());
      info.shape_origins_C.push_back(T_CS.translation());
      I.shapes.push_back(std::move(child));
    }
    info.shape = compound.get();
    I.shapes.push_back(std::move(compound));
  }

  // Policy joint order -> Bullet link, by name.
  num_joints_ = static_cast<int>(cfg.joint_order.size());
  for (const auto& name : cfg.joint_order) {
    const int b = model.bodyOfJoint(name);
    if (b <= 0)
      throw Error(fmt::format("{}: joint '{}' of joint_order is not a moving joint of {}", cfg.file.string(), name,
                              model.source.string()));
    I.policy_to_link.push_back(b - 1);
  }
  for (const auto& f : cfg.feet) {
    const auto& fr = model.frame(f.frame);
    FootInfo fi;
    fi.body = fr.body;
    fi.p_C = I.bodies[fr.body].T_BC.inverse() * (fr.T_BF * f.offset_F);
    fi.radius = f.radius;
    for (int b = fr.body; b > 0; b = model.bodies[b].parent) fi.leg.push_back(b);
    // The compound's children are the body's collisions in order (the loop above).
    for (const auto& shape : model.bodies[fr.body].collisions) fi.on_link.push_back(shape.source_link == f.frame);
    I.feet.push_back(fi);
  }
  for (const auto& name : cfg.termination_bodies) I.termination_bodies.push_back(model.frame(name).body);

  q_des_ = cfg.default_joint_pos.size() == num_joints_ ? cfg.default_joint_pos : VecX::Zero(num_joints_);
  q_.setZero(num_joints_);
  qd_.setZero(num_joints_);
  tau_.setZero(num_joints_);
  if (actuator) {
    setActuator(std::move(actuator));
  } else {
    actuator_ = makeActuator(cfg.actuator, num_joints_);
  }
  reset(Vec3(0, 0, cfg.spawn_height), Quat::Identity(), q_des_);
}

World::~World() {
  if (impl_) {
    impl_->destroyScene();
    giveBackCollisionConfig(std::move(impl_->collision_config));
  }
}

void World::addTerrain(const terrain::Geometry& g) {
  auto& I = *impl_;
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
    I.shapes.push_back(std::move(shape));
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
    I.shapes.push_back(std::move(shape));
    I.heightfield_data.push_back(std::move(data));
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
    I.shapes.push_back(std::move(shape));
    I.meshes.push_back(std::move(mesh));
  }
  for (const auto& t : added) {
    I.terrain.push_back(t);
    if (I.world) I.addTerrainObject(t, options_);
  }
}

void World::clearTerrain() {
  auto& I = *impl_;
  for (auto& o : I.terrain_objects) I.world->removeCollisionObject(o.get());
  I.terrain_objects.clear();
  I.terrain.clear();
  // The shapes stay alive until the World dies: harmless, and manifolds never point at freed ones.
}

void World::reset(const Vec3& p_WB, const Quat& q_WB, const VecX& q, const VecX& qd, const Vec3& v_WBcom_W,
                  const Vec3& w_WB_W) {
  if (q.size() != num_joints_)
    throw Error(fmt::format("sim::World::reset: {} joint positions for {} joints", q.size(), num_joints_));
  if (qd.size() != 0 && qd.size() != num_joints_)
    throw Error(fmt::format("sim::World::reset: {} joint velocities for {} joints", qd.size(), num_joints_));
  auto& I = *impl_;
  const auto& model = robot_.model;
  const auto& o = options_;
  I.destroyScene();

  I.dispatcher = std::make_unique<btCollisionDispatcher>(I.collision_config.get());
  I.broadphase = std::make_unique<btDbvtBroadphase>();
  I.solver = std::make_unique<btMultiBodyConstraintSolver>();
  I.world = std::make_unique<btMultiBodyDynamicsWorld>(I.dispatcher.get(), I.broadphase.get(), I.solver.get(),
                                                      I.collision_config.get());
  auto& w = *I.world;
  w.setGravity(btVector3(0, 0, -o.gravity));
  btContactSolverInfo& si = w.getSolverInfo();
  si.m_numIterations = o.solver_iterations;
  si.m_erp = o.joint_erp;
  si.m_erp2 = o.contact_erp;
  si.m_frictionERP = o.friction_erp;
  si.m_globalCfm = o.global_cfm;
  si.m_frictionCFM = 0;
  si.m_linearSlop = o.linear_slop;
  si.m_warmstartingFactor = o.warmstarting_factor;
  si.m_articulatedWarmstartingFactor = o.warmstarting_factor;
  si.m_splitImpulse = 0;  // not implemented for multibody contacts anyway; pinned for the record
  si.m_restitution = o.restitution;
  si.m_timeStep = o.dt;
  si.m_sor = 1.0;
  si.m_damping = 1.0;
  si.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_SIMD;
  if (o.friction_model == WorldOptions::Friction::Pyramid)
    si.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_DISABLE_IMPLICIT_CONE_FRICTION;
  else if (o.friction_model == WorldOptions::Friction::Cone)
    si.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  si.m_leastSquaresResidualThreshold = 0;
  si.m_minimumSolverBatchSize = 128;
  si.m_restitutionVelocityThreshold = 0.2;

  // The multibody, in COM frames.
  const int nlinks = static_cast<int>(model.bodies.size()) - 1;
  const auto& base = I.bodies[0];
  I.mb = std::make_unique<btMultiBody>(nlinks, base.mass, bt(base.inertia_C), o.fixed_base, /*canSleep=*/false);
  auto& mb = *I.mb;
  for (int l = 0; l < nlinks; ++l) {
    const auto& body = model.bodies[l + 1];
    const auto& child = I.bodies[l + 1];
    const auto& parent = I.bodies[body.parent];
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
  mb.setLinearDamping(o.link_damping);
  mb.setAngularDamping(o.link_damping);
  mb.setMaxCoordinateVelocity(o.max_joint_velocity);
  mb.setMaxAppliedImpulse(o.max_applied_impulse);
  mb.setUseGyroTerm(o.gyroscopic_term);
  mb.useRK4Integration(false);
  mb.setCanSleep(false);

  // Initial state.
  const Iso3 T_WB = Eigen::Translation3d(p_WB) * q_WB.normalized();
  mb.setBaseWorldTransform(bt(T_WB * base.T_BC));
  mb.setBaseVel(bt(v_WBcom_W));
  mb.setBaseOmega(bt(w_WB_W));
  for (int i = 0; i < num_joints_; ++i) {
    mb.setJointPos(I.policy_to_link[i], q[i]);
    mb.setJointVel(I.policy_to_link[i], qd.size() ? qd[i] : 0.0);
  }
  mb.forwardKinematics(I.scratch_q, I.scratch_v);
  mb.updateCollisionObjectWorldTransforms(I.scratch_q, I.scratch_v);
  I.link_transforms_stale = false;
  I.terminating_contact_latched = false;

  // Colliders.
  for (int l = -1; l < nlinks; ++l) {
    auto col = std::make_unique<btMultiBodyLinkCollider>(&mb, l);
    col->setCollisionShape(I.bodies[l + 1].shape);
    col->setWorldTransform(l < 0 ? mb.getBaseWorldTransform() : mb.getLink(l).m_cachedWorldTransform);
    col->setFriction(o.friction_robot_static);
    col->setRestitution(o.restitution);
    col->setRollingFriction(0);
    col->setSpinningFriction(0);
    col->setUserIndex(-1);
    if (o.friction_anchors) col->setCollisionFlags(col->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
    if (o.contact_stiffness > 0) col->setContactStiffnessAndDamping(o.contact_stiffness, o.contact_damping);
    w.addCollisionObject(col.get(), kRobotGroup, kRobotMask);
    if (l < 0) mb.setBaseCollider(col.get());
    else mb.getLink(l).m_collider = col.get();
    I.colliders.push_back(std::move(col));
  }
  w.addMultiBody(I.mb.get());

  if (o.joint_limits) {
    for (int l = 0; l < nlinks; ++l) {
      const auto& body = model.bodies[l + 1];
      if (body.joint_type == robot::JointType::Continuous) continue;
      if (!(body.lower < body.upper) || !std::isfinite(body.lower) || !std::isfinite(body.upper)) continue;
      auto c = std::make_unique<btMultiBodyJointLimitConstraint>(&mb, l, body.lower, body.upper);
      c->setMaxAppliedImpulse(o.joint_limit_max_impulse);
      w.addMultiBodyConstraint(c.get());
      I.limits.push_back(std::move(c));
    }
  }
  installJointRows();
  for (const auto& t : I.terrain) I.addTerrainObject(t, o);

  I.link_omega.resize(nlinks + 1);
  I.link_vel.resize(nlinks + 1);
  I.scratch_q.resize(nlinks + 1);
  I.scratch_v.resize(nlinks + 1);

  q_des_ = q;
  target_line_.assign(static_cast<std::size_t>(delay_steps_) + 1, q);
  target_head_ = 0;
  tau_.setZero(num_joints_);
  time_ = 0.0;
  if (actuator_) actuator_->reset();
}

void World::installJointRows() {
  auto& I = *impl_;
  if (!I.world) return;  // the first reset() installs them
  if (I.joint_rows) {
    I.world->removeMultiBodyConstraint(I.joint_rows.get());
    I.joint_rows.reset();
  }
  const robot::JointDynamics& jd = robot_.config.joint_dynamics;
  auto value = [&](const VecX& v, int i) { return v.size() == num_joints_ ? v[i] : 0.0; };
  const ImplicitDrive* drive = actuator_ ? actuator_->implicitDrive() : nullptr;
  std::vector<JointRows::Row> rows;
  for (int i = 0; i < num_joints_; ++i) {
    const double a = value(jd.armature, i), b = value(jd.damping, i);
    if (a > 0 || b > 0) {
      JointRows::Row r{JointRows::Kind::Passive, I.policy_to_link[i], i};
      r.a = a;
      r.b = b;
      rows.push_back(r);
    }
  }
  if (drive && (drive->kp > 0 || drive->kd > 0)) {
    for (int i = 0; i < num_joints_; ++i) {
      JointRows::Row r{JointRows::Kind::Drive, I.policy_to_link[i], i};
      r.a = value(jd.armature, i);  // part of the inertia the drive moves
      r.kp = drive->kp;
      r.kd = drive->kd;
      r.limit = drive->effort_limit;
      rows.push_back(r);
    }
  }
  for (int i = 0; i < num_joints_; ++i) {
    const double f = value(jd.friction, i);
    if (f > 0) {
      JointRows::Row r{JointRows::Kind::Friction, I.policy_to_link[i], i};
      r.limit = f;
      rows.push_back(r);
    }
  }
  // Warm-start the joint rows from their previous step's impulses, as Bullet does for contacts: the
  // drive and armature impulses change little from step to step, and 10 Gauss-Seidel sweeps shared
  // with the contacts do not converge them from zero (the MuJoCo Warp ANYmal policy drifted 0.8 m
  // sideways in 10 s without it, 0.3 m with it). Only worlds with joint rows: the others keep their
  // solver settings bit for bit.
  btContactSolverInfo& si = I.world->getSolverInfo();
  si.m_solverMode &= ~SOLVER_USE_ARTICULATED_WARMSTARTING;
  if (rows.empty()) return;
  si.m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
  I.joint_rows = std::make_unique<JointRows>(I.mb.get(), std::move(rows));
  I.joint_rows->finalizeMultiDof();
  I.world->addMultiBodyConstraint(I.joint_rows.get());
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
  installJointRows();  // an implicit drive is solved as joint rows
}

void World::setJointTargets(const VecX& q_des) {
  if (q_des.size() != num_joints_)
    throw Error(fmt::format("sim::World::setJointTargets: {} targets for {} joints", q_des.size(), num_joints_));
  q_des_ = q_des;
}

void World::step() {
  auto& I = *impl_;
  auto& mb = *I.mb;
  for (int i = 0; i < num_joints_; ++i) {
    q_[i] = mb.getJointPos(I.policy_to_link[i]);
    qd_[i] = mb.getJointVel(I.policy_to_link[i]);
  }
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
  if (I.joint_rows) I.joint_rows->setStep(&q_, &qd_, target);
  // Torques last exactly one stepSimulation (bullet3#2588): re-applied every step.
  mb.clearForcesAndTorques();
  for (int i = 0; i < num_joints_; ++i) mb.addJointTorque(I.policy_to_link[i], tau_[i]);
  // maxSubSteps = 0: exactly one step of dt, no interpolation.
  if (options_.profile_physics) {
    // steady_clock reads the vDSO (tens of ns); a thread CPU clock is a system call costing ~5 % of
    // a step, which would be measured as harness overhead. So: wall time, on a quiet machine.
    const auto t0 = std::chrono::steady_clock::now();
    I.world->stepSimulation(options_.dt, 0, options_.dt);
    physics_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } else {
    I.world->stepSimulation(options_.dt, 0, options_.dt);
  }
  I.link_transforms_stale = true;
  if (implicit_drive && I.joint_rows) {
    // The torque the drive applied this step: its row's impulse over dt.
    const auto& rows = I.joint_rows->rows();
    for (int r = 0; r < static_cast<int>(rows.size()); ++r)
      if (rows[r].kind == JointRows::Kind::Drive) tau_[rows[r].joint] = I.joint_rows->getAppliedImpulse(r) / options_.dt;
  }
  if (!I.terminating_contact_latched && terminationContactNow()) I.terminating_contact_latched = true;
  time_ += options_.dt;
}

void World::readState(robot::RobotState& out, bool consume_contact_latch) {
  if (impl_->link_transforms_stale) {
    impl_->mb->forwardKinematics(impl_->scratch_q, impl_->scratch_v);
    impl_->link_transforms_stale = false;
  }
  const auto& I = *impl_;
  const auto& mb = *I.mb;
  const auto& model = robot_.model;
  const int nb = static_cast<int>(model.bodies.size());
  out.time = time_;

  // Body poses: Bullet's link frames are COM frames C; URDF body frames are B = C * T_BC^-1.
  auto T_WC = [&](int b) -> btTransform {
    return b == 0 ? mb.getBaseWorldTransform() : mb.getLink(b - 1).m_cachedWorldTransform;
  };
  const Iso3 T_WC0 = eig(T_WC(0));
  const Iso3 T_WB = T_WC0 * I.bodies[0].T_BC.inverse();
  const Mat3 R_WB = T_WB.linear();
  out.p_WB = T_WB.translation();
  out.q_WB = Quat(R_WB).normalized();
  out.p_WBcom = T_WC0.translation();
  out.v_WBcom_W = eig(mb.getBaseVel());
  out.w_WB_W = eig(mb.getBaseOmega());
  out.v_WBcom_B = R_WB.transpose() * out.v_WBcom_W;
  out.w_WB_B = R_WB.transpose() * out.w_WB_W;
  out.gravity_B = R_WB.transpose() * Vec3(0, 0, -1);

  out.q.resize(num_joints_);
  out.qd.resize(num_joints_);
  out.tau = tau_;
  for (int i = 0; i < num_joints_; ++i) {
    out.q[i] = mb.getJointPos(I.policy_to_link[i]);
    out.qd[i] = mb.getJointVel(I.policy_to_link[i]);
  }

  out.body_min_z.assign(nb, std::numeric_limits<double>::infinity());
  for (int b = 0; b < nb; ++b) {
    const btTransform T = T_WC(b);
    for (const auto& p : I.bodies[b].shape_origins_C)
      out.body_min_z[b] = std::min(out.body_min_z[b], double((T * bt(p)).z()));
    if (I.bodies[b].shape_origins_C.empty()) out.body_min_z[b] = T.getOrigin().z();
  }

  // Feet: positions and velocities of the contact-sphere centres.
  mb.compTreeLinkVelocities(&I.link_omega[0], &I.link_vel[0]);
  out.feet.resize(I.feet.size());
  for (std::size_t f = 0; f < I.feet.size(); ++f) {
    const auto& fi = I.feet[f];
    const btTransform T = T_WC(fi.body);
    const btVector3 p_C = bt(fi.p_C);
    auto& fs = out.feet[f];
    fs.p_W = eig(T * p_C);
    fs.p_B = R_WB.transpose() * (fs.p_W - out.p_WB);
    fs.v_W = eig(T.getBasis() * (I.link_vel[fi.body] + I.link_omega[fi.body].cross(p_C)));
    fs.normal_force = 0.0;
  }

  // Contacts with the terrain from the last step's manifolds: normal impulse / dt.
  out.body_contact_force.assign(nb, 0.0);
  const bool by_link = robot_.config.foot_contact == robot::FootContact::Link;
  const int nm = I.dispatcher->getNumManifolds();
  for (int m = 0; m < nm; ++m) {
    const btPersistentManifold* man = I.dispatcher->getManifoldByIndexInternal(m);
    bool robot_is_a = false;
    const btMultiBodyLinkCollider* robot_col = robotAgainstTerrain(man, I.mb.get(), &robot_is_a);
    if (!robot_col) continue;
    const int b = robot_col->m_link + 1;
    for (int k = 0; k < man->getNumContacts(); ++k) {
      const btManifoldPoint& pt = man->getContactPoint(k);
      if (pt.m_appliedImpulse <= 0) continue;
      const double force = pt.m_appliedImpulse / options_.dt;
      out.body_contact_force[b] += force;
      const Vec3 p = eig(robot_is_a ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
      // Bullet's compound algorithm stores the child shape's index on the compound's side.
      const int child = robot_is_a ? pt.m_index0 : pt.m_index1;
      for (std::size_t f = 0; f < I.feet.size(); ++f) {
        const FootInfo& fi = I.feet[f];
        if (fi.body != b) continue;
        const bool counts =
            by_link ? (child >= 0 && child < static_cast<int>(fi.on_link.size()) && fi.on_link[child])
                    : (p - out.feet[f].p_W).norm() <= fi.radius + options_.foot_contact_tolerance;
        if (counts) {
          out.feet[f].normal_force += force;
          break;
        }
      }
    }
  }
  for (auto& fs : out.feet) fs.contact = fs.normal_force > robot_.config.foot_contact_threshold;
  // What the terrain pushes on a leg other than through what counts as its foot: a shank leaning on
  // a stair's nosing, a knee on the ground. The foot forces of every foot on the leg's bodies are
  // taken out, so a body carrying two feet does not count the other foot's load.
  for (std::size_t f = 0; f < I.feet.size(); ++f) {
    double total = 0.0;
    for (int b : I.feet[f].leg) {
      total += out.body_contact_force[b];
      for (std::size_t g = 0; g < I.feet.size(); ++g)
        if (I.feet[g].body == b) total -= out.feet[g].normal_force;
    }
    out.feet[f].leg_force = std::max(0.0, total);
  }
  out.terminating_contact = I.terminating_contact_latched;
  if (consume_contact_latch) impl_->terminating_contact_latched = false;
  for (int b : I.termination_bodies)
    if (out.body_contact_force[b] > robot_.config.foot_contact_threshold) out.terminating_contact = true;
}

bool World::terminationContactNow() const {
  const auto& I = *impl_;
  const double threshold = robot_.config.foot_contact_threshold;
  const int nm = I.dispatcher->getNumManifolds();
  for (int t : I.termination_bodies) {
    double force = 0.0;
    for (int m = 0; m < nm; ++m) {
      const btPersistentManifold* man = I.dispatcher->getManifoldByIndexInternal(m);
      const btMultiBodyLinkCollider* robot_col = robotAgainstTerrain(man, I.mb.get());
      if (!robot_col || robot_col->m_link + 1 != t) continue;
      for (int k = 0; k < man->getNumContacts(); ++k) {
        const btManifoldPoint& pt = man->getContactPoint(k);
        if (pt.m_appliedImpulse > 0) force += pt.m_appliedImpulse / options_.dt;
      }
    }
    if (force > threshold) return true;
  }
  return false;
}

int World::numSelfContacts() const {
  const auto& I = *impl_;
  int n = 0;
  for (int m = 0; m < I.dispatcher->getNumManifolds(); ++m) {
    const btPersistentManifold* man = I.dispatcher->getManifoldByIndexInternal(m);
    const auto* c0 = btMultiBodyLinkCollider::upcast(man->getBody0());
    const auto* c1 = btMultiBodyLinkCollider::upcast(man->getBody1());
    if (c0 && c1 && c0->m_multiBody == c1->m_multiBody) {
      for (int k = 0; k < man->getNumContacts(); ++k)
        if (man->getContactPoint(k).getDistance() < 0) ++n;
    }
  }
  return n;
}

int World::numTerrainContactPoints() const {
  const auto& I = *impl_;
  int n = 0;
  for (int m = 0; m < I.dispatcher->getNumManifolds(); ++m) {
    const btPersistentManifold* man = I.dispatcher->getManifoldByIndexInternal(m);
    if (man->getBody0()->getUserIndex() == kTerrainTag || man->getBody1()->getUserIndex() == kTerrainTag)
      n += man->getNumContacts();
  }
  return n;
}

std::optional<double> World::rayTestDown(double x, double y, double z_from, double z_to) const {
  const btVector3 from(x, y, z_from), to(x, y, z_to);
  btCollisionWorld::ClosestRayResultCallback cb(from, to);
  cb.m_collisionFilterGroup = kRobotGroup;
  cb.m_collisionFilterMask = kTerrainGroup;
  impl_->world->rayTest(from, to, cb);
  if (!cb.hasHit()) return std::nullopt;
  return double(cb.m_hitPointWorld.z());
}

}  // namespace gecco::sim
