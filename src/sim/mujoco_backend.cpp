// The MuJoCo backend of sim::World (Debian's libmujoco 2.2.2): the robot and the terrain as one
// MJCF model (mjcf.hpp), compiled through a virtual file system, one mjModel and one mjData.
//
// What each World quantity is here:
//  * frames: MJCF body frames are the URDF body frames (xpos/xquat); the base COM is xipos.
//  * velocities: mj_objectVelocity at a body's COM in world axes. MuJoCo's free joint keeps the
//    base's linear velocity at the body ORIGIN (world axes) and its angular velocity in BODY axes,
//    so reset() converts the COM velocity and the world angular velocity to that.
//  * contacts: d->contact of the step's forward pass (the state at the start of the step, whose
//    constraint forces the step applied), normal force from mj_contactForce.
//  * after mj_step, qpos/qvel are the new state but xpos, cvel, ... still belong to the old one:
//    readRaw recomputes kinematics and velocities when a step has run since the last read, in a
//    second mjData (kin_) given the new qpos/qvel: run in the stepping mjData, they change the next
//    step's result at the 1e-17 level (measured on 2.2.2), so how often a World is read would change
//    its trial.
#include "backend.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>

#include <fmt/format.h>

#include "gecco/core/error.hpp"
#include "mjcf.hpp"

namespace gecco::sim::detail {

namespace {

const char* integratorText(MujocoOptions::Integrator i) {
  switch (i) {
    case MujocoOptions::Integrator::Euler: return "euler";
    case MujocoOptions::Integrator::Implicit: return "implicit";
    case MujocoOptions::Integrator::Rk4: return "rk4";
  }
  return "?";
}
const char* coneText(MujocoOptions::Cone c) { return c == MujocoOptions::Cone::Elliptic ? "elliptic" : "pyramidal"; }
const char* solverText(MujocoOptions::Solver s) {
  switch (s) {
    case MujocoOptions::Solver::Pgs: return "pgs";
    case MujocoOptions::Solver::Cg: return "cg";
    case MujocoOptions::Solver::Newton: return "newton";
  }
  return "?";
}

void validate(const WorldOptions& o) {
  const MujocoOptions& m = o.mujoco;
  auto bad = [](const std::string& what) { throw Error("sim::WorldOptions (mujoco): " + what); };
  if (!(o.dt > 0)) bad(fmt::format("dt must be positive, got {}", o.dt));
  if (!std::isfinite(o.gravity)) bad("gravity must be finite");
  if (m.iterations < 1) bad(fmt::format("mujoco.iterations must be >= 1, got {}", m.iterations));
  if (!(m.tolerance >= 0)) bad(fmt::format("mujoco.tolerance must be >= 0, got {}", m.tolerance));
  if (m.noslip_iterations < 0) bad(fmt::format("mujoco.noslip_iterations must be >= 0, got {}", m.noslip_iterations));
  if (!(m.noslip_tolerance >= 0)) bad(fmt::format("mujoco.noslip_tolerance must be >= 0, got {}", m.noslip_tolerance));
  if (!(m.impratio > 0)) bad(fmt::format("mujoco.impratio must be positive, got {}", m.impratio));
  if (!(m.margin >= 0)) bad(fmt::format("mujoco.margin must be >= 0, got {}", m.margin));
  if (!(o.friction_robot_static >= 0) || !(o.friction_ground >= 0))
    bad("friction_robot_static and friction_ground must be >= 0");
}

// MuJoCo's default warning handler writes MUJOCO_LOG.TXT into the working directory and prints;
// the backend reads the warning counters of its mjData instead, so the handler stays silent. Set
// once per process, before the first model is compiled.
void silentWarning(const char*) {}
void installHandlers() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = silentWarning; });
}

// 2.2.2's XML compiler keeps a process-wide "last model"; compiles are few, so they take turns.
std::mutex& compileMutex() {
  static std::mutex m;
  return m;
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

mjModel* compile(const std::string& xml) {
  installHandlers();
  auto vfs = std::make_unique<mjVFS>();  // ~2 MB of file names: not for the stack
  mj_defaultVFS(vfs.get());
  const char* name = "gecco_scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw Error("mujoco: cannot create the model file in its virtual file system");
  const int idx = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
  char err[1024] = "";
  mjModel* m = nullptr;
  {
    std::lock_guard<std::mutex> lock(compileMutex());
    m = mj_loadXML(name, vfs.get(), err, sizeof(err));
  }
  mj_deleteVFS(vfs.get());
  if (!m) throw Error(fmt::format("mujoco {}: the model does not compile: {}", mj_versionString(), err));
  return m;
}

enum class GeomKind : unsigned char { Other, Robot, Terrain };

}  // namespace

std::string mujocoVersion() { return mj_versionString(); }

std::string mujocoDescribe(const WorldOptions& o) {
  const MujocoOptions& m = o.mujoco;
  return fmt::format(
      "mujoco {}; dt={} gravity={} integrator={} cone={} solver={} iterations={} tolerance={} "
      "(2.2.2: line search built in, no ls_ settings) noslip_iterations={} noslip_tolerance={} impratio={} "
      "mpr_iterations=50 mpr_tolerance=1e-06 jacobian=auto warmstart={} condim=3 solref={},{} solimp={},{},{},{},{} "
      "margin={} friction=robot {} x ground {} (terrain geoms priority 1 with the product: combined {}; robot "
      "dynamic {} unused) restitution={} (none in mujoco) self_collision={} (parent-child excluded) joint_limits={} "
      "(mujoco's solreflimit 0.02,1 solimplimit 0.9,0.95,0.001,0.5,2) armature/damping/frictionloss per dof; "
      "implicit drive: general actuators gain kp, affine bias 0,-kp,-kd, forcerange +-effort_limit; explicit "
      "torques via qfrc_applied{}",
      mj_versionString(), o.dt, o.gravity, integratorText(m.integrator), coneText(m.cone), solverText(m.solver),
      m.iterations, m.tolerance, m.noslip_iterations, m.noslip_tolerance, m.impratio,
      m.warmstart ? 1 : 0, m.solref[0], m.solref[1], m.solimp[0], m.solimp[1], m.solimp[2], m.solimp[3], m.solimp[4],
      m.margin, o.friction_robot_static, o.friction_ground, o.friction_robot_static * o.friction_ground,
      o.friction_robot_dynamic, o.restitution, o.self_collision ? 1 : 0, o.joint_limits ? 1 : 0,
      o.fixed_base ? " fixed_base=1" : "");
}

namespace {

class MujocoBackend final : public Backend {
 public:
  MujocoBackend(const robot::Robot& robot, const WorldOptions& options, const std::vector<FootSpec>& feet)
      : robot_(robot), options_(options), feet_(feet) {
    validate(options_);
    if (mj_version() != mjVERSION_HEADER)
      throw Error(fmt::format("mujoco: library version {} but headers {}", mj_version(), mjVERSION_HEADER));
    const auto& model = robot_.model;
    if (model.bodies.empty()) throw Error(fmt::format("{}: robot model has no bodies", model.source.string()));
    for (std::size_t b = 1; b < model.bodies.size(); ++b)
      if (model.bodies[b].parent < 0 || model.bodies[b].parent >= static_cast<int>(b))
        throw Error(fmt::format("{}: body '{}' is not in topological order", model.source.string(), model.bodies[b].name));
    const int n = static_cast<int>(robot_.config.joint_order.size());
    for (const auto& name : robot_.config.joint_order)
      if (model.bodyOfJoint(name) <= 0)
        throw Error(fmt::format("{}: joint '{}' of joint_order is not a moving joint of {}",
                                robot_.config.file.string(), name, model.source.string()));
    for (const auto& f : feet_)
      if (f.body < 0 || f.body >= static_cast<int>(model.bodies.size()))
        throw Error(fmt::format("sim (mujoco): a foot on body {}, the model has {}", f.body, model.bodies.size()));
    num_joints_ = n;
    jd_ = sized(robot_.config.joint_dynamics, n);
    compiled_jd_ = jd_;
  }

  void addTerrain(const terrain::Geometry& g) override {
    for (const auto& m : g.meshes)
      if (!m.triangles.empty())
        throw Error("terrain mesh: the mujoco engine cannot simulate a triangle mesh (MuJoCo collides a mesh as its "
                    "convex hull); use boxes or a heightfield");
    for (const auto& b : g.boxes)
      if (!(b.half_extents.minCoeff() > 0)) throw Error("terrain box with a non-positive half extent");
    for (const auto& hf : g.heightfields)
      if (hf.nx < 2 || hf.ny < 2 || hf.heights.size() != static_cast<std::size_t>(hf.nx) * hf.ny || !(hf.spacing > 0))
        throw Error(fmt::format("terrain heightfield: need nx, ny >= 2, nx*ny heights and spacing > 0 (got {} x {}, "
                                "{} heights, spacing {})", hf.nx, hf.ny, hf.heights.size(), hf.spacing));
    if (g.boxes.empty() && g.heightfields.empty()) return;
    boxes_.insert(boxes_.end(), g.boxes.begin(), g.boxes.end());
    heightfields_.insert(heightfields_.end(), g.heightfields.begin(), g.heightfields.end());
    stale_model_ = true;
    terrain_changed_ = true;
    ray_model_.reset();
  }

  void reset(const Iso3& T_WB, const VecX& q, const VecX& qd, const Vec3& v_WBcom_W, const Vec3& w_WB_W) override {
    if (!m_ || stale_model_) build();
    mjModel* m = m_.get();
    mjData* d = d_.get();
    mj_resetData(m, d);
    const Quat q_WB = Quat(T_WB.linear()).normalized();
    const Vec3 p_WB = T_WB.translation();
    if (options_.fixed_base) {
      // The base is welded where reset puts it: its pose in the model.
      for (int k = 0; k < 3; ++k) m->body_pos[3 * base_id_ + k] = p_WB[k];
      m->body_quat[4 * base_id_ + 0] = q_WB.w();
      m->body_quat[4 * base_id_ + 1] = q_WB.x();
      m->body_quat[4 * base_id_ + 2] = q_WB.y();
      m->body_quat[4 * base_id_ + 3] = q_WB.z();
    } else {
      mjtNum* qp = d->qpos + root_qpos_;
      for (int k = 0; k < 3; ++k) qp[k] = p_WB[k];
      qp[3] = q_WB.w();
      qp[4] = q_WB.x();
      qp[5] = q_WB.y();
      qp[6] = q_WB.z();
      // Free joint: origin velocity in world axes, angular velocity in body axes.
      const Mat3 R = q_WB.toRotationMatrix();
      const Vec3 p_BoBcom_W = R * robot_.model.bodies[0].inertial.p_BCom;
      const Vec3 v_origin = v_WBcom_W - w_WB_W.cross(p_BoBcom_W);
      const Vec3 w_B = R.transpose() * w_WB_W;
      mjtNum* qv = d->qvel + root_dof_;
      for (int k = 0; k < 3; ++k) {
        qv[k] = v_origin[k];
        qv[3 + k] = w_B[k];
      }
    }
    for (int i = 0; i < num_joints_; ++i) {
      d->qpos[qpos_adr_[i]] = q[i];
      d->qvel[dof_adr_[i]] = qd.size() ? qd[i] : 0.0;
      d->ctrl[i] = q[i];
    }
    mj_forward(m, d);
    kinematics_stale_ = true;  // readRaw computes the reset state's kinematics in kin_
    blown_up_ = false;
  }

  void setJointDynamics(const robot::JointDynamics& jd, const ImplicitDrive* drive) override {
    jd_ = sized(jd, num_joints_);
    has_drive_ = drive != nullptr;
    if (drive) drive_ = *drive;
    // The compiler derives constraint scales from the armature (dof_invweight0): the next reset
    // recompiles with these values, so a reused World equals a fresh one; until then they are
    // written into the model as they are.
    if (!same(jd_, compiled_jd_) || has_drive_ != compiled_has_drive_ ||
        (has_drive_ && !same(drive_, compiled_drive_)))
      stale_model_ = true;
    if (m_) applyJointDynamics();
  }

  void jointState(VecX& q, VecX& qd) const override {
    for (int i = 0; i < num_joints_; ++i) {
      q[i] = d_->qpos[qpos_adr_[i]];
      qd[i] = d_->qvel[dof_adr_[i]];
    }
  }

  void step(const VecX& tau, const VecX& q_target, const VecX& q0, const VecX& qd0) override {
    mjModel* m = m_.get();
    mjData* d = d_.get();
    // Explicit torques act for this step only: qfrc_applied is overwritten every step.
    for (int i = 0; i < num_joints_; ++i) {
      d->qfrc_applied[dof_adr_[i]] = tau.size() ? tau[i] : 0.0;
      d->ctrl[i] = q_target.size() ? q_target[i] : 0.0;
    }
    mj_step(m, d);
    kinematics_stale_ = true;
    if (d->warning[mjWARN_CONTACTFULL].number > 0 || d->warning[mjWARN_CNSTRFULL].number > 0)
      throw Error(fmt::format("mujoco: the step needed more than the model's {} contacts / {} constraint rows "
                              "(src/sim/mjcf.cpp <size>)", m->nconmax, m->njmax));
    // MuJoCo answers a NaN or huge state by resetting mjData to the model's reference pose and
    // warning: that would look like a robot teleported home. Report the blow-up instead.
    if (d->warning[mjWARN_BADQACC].number > 0 || d->warning[mjWARN_BADQPOS].number > 0 ||
        d->warning[mjWARN_BADQVEL].number > 0)
      blown_up_ = true;
  }

  void addBaseVelocity(const Vec3& dv_W) override {
    // The free joint's linear qvel is the base origin's velocity in world axes (2.2.2); its angular
    // part stays, so every point of the base, and through the joints every body, gains dv.
    mjtNum* qv = d_->qvel + root_dof_;
    for (int k = 0; k < 3; ++k) qv[k] += dv_W[k];
    kinematics_stale_ = true;
  }

  void driveTorques(VecX& tau) const override {
    if (!has_drive_) return;
    for (int i = 0; i < num_joints_; ++i) tau[i] = d_->actuator_force[i];
  }

  void readRaw(RawState& raw, robot::RobotState& out) override {
    const mjModel* m = m_.get();
    if (kinematics_stale_) {
      mjData* k = kin_.get();
      k->time = d_->time;
      mju_copy(k->qpos, d_->qpos, m->nq);
      mju_copy(k->qvel, d_->qvel, m->nv);
      mj_kinematics(m, k);
      mj_comPos(m, k);
      mj_comVel(m, k);
      kinematics_stale_ = false;
    }
    const mjData* d = kin_.get();
    const auto& model = robot_.model;
    const int nb = static_cast<int>(model.bodies.size());
    const int b0 = body_id_[0];
    const Vec3 p_WB(d->xpos[3 * b0], d->xpos[3 * b0 + 1], d->xpos[3 * b0 + 2]);
    const Quat q_WB = Quat(d->xquat[4 * b0], d->xquat[4 * b0 + 1], d->xquat[4 * b0 + 2], d->xquat[4 * b0 + 3]).normalized();
    raw.T_WB = Iso3::Identity();
    raw.T_WB.linear() = q_WB.toRotationMatrix();
    raw.T_WB.translation() = p_WB;
    raw.p_WBcom = Vec3(d->xipos[3 * b0], d->xipos[3 * b0 + 1], d->xipos[3 * b0 + 2]);
    mjtNum vel[6];
    mj_objectVelocity(m, d, mjOBJ_BODY, b0, vel, 0);  // [angular; linear] at the COM, world axes
    raw.w_WB_W = Vec3(vel[0], vel[1], vel[2]);
    raw.v_WBcom_W = Vec3(vel[3], vel[4], vel[5]);

    out.q.resize(num_joints_);
    out.qd.resize(num_joints_);
    jointState(out.q, out.qd);

    out.body_min_z.resize(nb);
    for (int b = 0; b < nb; ++b) {
      const int id = body_id_[b];
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->xmat + 9 * id);
      const Vec3 p(d->xpos[3 * id], d->xpos[3 * id + 1], d->xpos[3 * id + 2]);
      double z = std::numeric_limits<double>::infinity();
      // The shapes' own origins (for a mesh, MuJoCo's geom frame is its hull's centroid instead).
      for (const auto& s : model.bodies[b].collisions) z = std::min(z, (p + R * s.T_BS.translation()).z());
      out.body_min_z[b] = model.bodies[b].collisions.empty() ? p.z() : z;
    }

    out.feet.resize(feet_.size());
    for (std::size_t f = 0; f < feet_.size(); ++f) {
      const int id = body_id_[feet_[f].body];
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->xmat + 9 * id);
      const Vec3 p(d->xpos[3 * id], d->xpos[3 * id + 1], d->xpos[3 * id + 2]);
      const Vec3 com(d->xipos[3 * id], d->xipos[3 * id + 1], d->xipos[3 * id + 2]);
      const Vec3 p_W = p + R * feet_[f].p_B;
      mj_objectVelocity(m, d, mjOBJ_BODY, id, vel, 0);
      const Vec3 w(vel[0], vel[1], vel[2]), v_com(vel[3], vel[4], vel[5]);
      out.feet[f].p_W = p_W;
      out.feet[f].v_W = v_com + w.cross(p_W - com);
    }

    out.p_WB = p_WB;
    out.q_WB = q_WB;
    out.p_WBcom = raw.p_WBcom;
    out.v_WBcom_W = raw.v_WBcom_W;
    out.w_WB_W = raw.w_WB_W;
    if (blown_up_) poison(raw, out);
  }

  void terrainContacts(std::vector<TerrainContact>& out) const override {
    out.clear();
    const mjModel* m = m_.get();
    const mjData* d = d_.get();
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      if (con.efc_address < 0) continue;  // excluded (in the margin's gap)
      const GeomKind k1 = geom_kind_[con.geom1], k2 = geom_kind_[con.geom2];
      const bool robot_first = k1 == GeomKind::Robot && k2 == GeomKind::Terrain;
      if (!robot_first && !(k2 == GeomKind::Robot && k1 == GeomKind::Terrain)) continue;
      mjtNum f[6];
      mj_contactForce(m, d, c, f);  // contact frame: f[0] along the normal
      if (!(f[0] > 0)) continue;
      const int g = robot_first ? con.geom1 : con.geom2;
      // pos is midway between the surfaces; the frame's normal points from geom1 to geom2.
      const Vec3 pos(con.pos[0], con.pos[1], con.pos[2]), n(con.frame[0], con.frame[1], con.frame[2]);
      TerrainContact t;
      t.body = geom_body_[g];
      t.shape = geom_shape_[g];
      t.p_W = pos + (robot_first ? -0.5 : 0.5) * con.dist * n;
      t.normal_force = f[0];
      out.push_back(t);
    }
  }

  std::optional<double> rayTestDown(double x, double y, double z_from, double z_to) const override {
    const mjModel* m = nullptr;
    const mjData* d = nullptr;
    if (m_ && !terrain_changed_) {
      m = m_.get();
      d = d_.get();
    } else {
      // Terrain added since the last compile: a terrain-only model answers until reset() recompiles.
      if (!ray_model_) ray_model_ = std::make_unique<RayScene>(*this);
      m = ray_model_->m.get();
      d = ray_model_->d.get();
    }
    if (!(z_to < z_from)) return std::nullopt;
    const mjtNum pnt[3] = {x, y, z_from};
    const mjtNum dir[3] = {0.0, 0.0, z_to - z_from};
    mjtByte groups[mjNGROUP] = {};
    groups[kMjTerrainGroup] = 1;
    int geom = -1;
    // The distance comes in units of dir: the segment is [0, 1].
    const mjtNum s = mj_ray(m, d, pnt, dir, groups, /*flg_static=*/1, /*bodyexclude=*/-1, &geom);
    if (s < 0 || s > 1) return std::nullopt;
    return z_from + s * (z_to - z_from);
  }

 private:
  struct RayScene {
    std::unique_ptr<mjModel, ModelDeleter> m;
    std::unique_ptr<mjData, DataDeleter> d;
    explicit RayScene(const MujocoBackend& b) {
      std::string xml = "<mujoco model=\"gecco_terrain\">\n  <asset>\n";
      for (std::size_t k = 0; k < b.heightfields_.size(); ++k) {
        const MjHfieldPlacement p = mjHfieldPlacement(b.heightfields_[k]);
        xml += fmt::format("    <hfield name=\"{}\" nrow=\"{}\" ncol=\"{}\" size=\"{} {} {} {}\"/>\n",
                           mjcfHfieldName(static_cast<int>(k)), b.heightfields_[k].ny, b.heightfields_[k].nx,
                           p.half_x, p.half_y, p.z_range, p.base);
      }
      // An empty <asset> is fine; so is a world with no geoms.
      xml += "  </asset>\n  <worldbody>\n";
      int k = 0;
      for (const auto& box : b.boxes_) {
        const Quat q = box.orientation().normalized();
        xml += fmt::format("    <geom name=\"{}\" type=\"box\" size=\"{} {} {}\" pos=\"{} {} {}\" quat=\"{} {} {} {}\" "
                           "group=\"{}\"/>\n",
                           mjcfTerrainName(k++), box.half_extents.x(), box.half_extents.y(), box.half_extents.z(),
                           box.center.x(), box.center.y(), box.center.z(), q.w(), q.x(), q.y(), q.z(), kMjTerrainGroup);
      }
      for (std::size_t h = 0; h < b.heightfields_.size(); ++h) {
        const MjHfieldPlacement p = mjHfieldPlacement(b.heightfields_[h]);
        xml += fmt::format("    <geom name=\"{}\" type=\"hfield\" hfield=\"{}\" pos=\"{} {} {}\" group=\"{}\"/>\n",
                           mjcfTerrainName(k++), mjcfHfieldName(static_cast<int>(h)), p.pos.x(), p.pos.y(), p.pos.z(),
                           kMjTerrainGroup);
      }
      xml += "  </worldbody>\n</mujoco>\n";
      m.reset(compile(xml));
      writeHeightfields(m.get(), b.heightfields_);
      d.reset(mj_makeData(m.get()));
      mj_kinematics(m.get(), d.get());
    }
  };

  static robot::JointDynamics sized(const robot::JointDynamics& jd, int n) {
    robot::JointDynamics out;
    auto fit = [n](const VecX& v) { return v.size() == n ? v : VecX(VecX::Zero(n)); };
    out.armature = fit(jd.armature);
    out.friction = fit(jd.friction);
    out.damping = fit(jd.damping);
    return out;
  }
  static bool same(const robot::JointDynamics& a, const robot::JointDynamics& b) {
    return a.armature == b.armature && a.friction == b.friction && a.damping == b.damping;
  }
  static bool same(const ImplicitDrive& a, const ImplicitDrive& b) {
    return a.kp == b.kp && a.kd == b.kd && a.effort_limit == b.effort_limit &&
           a.effort_limits.size() == b.effort_limits.size() &&
           (a.effort_limits.size() == 0 || a.effort_limits == b.effort_limits);
  }

  // MuJoCo keeps heightfield data as float in [0, 1], scaled by the field's elevation range: a
  // sample's height is rounded to a float's 24 bits of that range (1e-8 m for a 0.2 m range).
  static void writeHeightfields(mjModel* m, const std::vector<terrain::HeightField>& hfs) {
    for (std::size_t k = 0; k < hfs.size(); ++k) {
      const int id = mj_name2id(m, mjOBJ_HFIELD, mjcfHfieldName(static_cast<int>(k)).c_str());
      const MjHfieldPlacement p = mjHfieldPlacement(hfs[k]);
      float* data = m->hfield_data + m->hfield_adr[id];
      for (std::size_t s = 0; s < hfs[k].heights.size(); ++s)
        data[s] = static_cast<float>(std::clamp((hfs[k].heights[s] - p.z_min) / p.z_range, 0.0, 1.0));
    }
  }

  void build() {
    MjcfScene scene;
    scene.robot = &robot_;
    scene.options = &options_;
    scene.boxes = &boxes_;
    scene.heightfields = &heightfields_;
    scene.joint_dynamics = &jd_;
    scene.drive = has_drive_ ? &drive_ : nullptr;
    const std::string xml = writeMjcf(scene);
    d_.reset();
    kin_.reset();
    m_.reset(compile(xml));
    mjModel* m = m_.get();
    writeHeightfields(m, heightfields_);
    d_.reset(mj_makeData(m));
    kin_.reset(mj_makeData(m));
    if (!d_ || !kin_) throw Error("mujoco: cannot allocate the model's data");
    compiled_jd_ = jd_;
    compiled_has_drive_ = has_drive_;
    compiled_drive_ = drive_;
    stale_model_ = false;
    terrain_changed_ = false;
    ray_model_.reset();

    const auto& model = robot_.model;
    const int nb = static_cast<int>(model.bodies.size());
    body_id_.assign(nb, -1);
    geom_kind_.assign(m->ngeom, GeomKind::Other);
    geom_body_.assign(m->ngeom, -1);
    geom_shape_.assign(m->ngeom, -1);
    for (int b = 0; b < nb; ++b) {
      body_id_[b] = mj_name2id(m, mjOBJ_BODY, mjcfBodyName(b).c_str());
      for (int s = 0; s < static_cast<int>(model.bodies[b].collisions.size()); ++s) {
        const int g = mj_name2id(m, mjOBJ_GEOM, mjcfGeomName(b, s).c_str());
        geom_kind_[g] = GeomKind::Robot;
        geom_body_[g] = b;
        geom_shape_[g] = s;
      }
    }
    for (int k = 0; k < static_cast<int>(boxes_.size() + heightfields_.size()); ++k)
      geom_kind_[mj_name2id(m, mjOBJ_GEOM, mjcfTerrainName(k).c_str())] = GeomKind::Terrain;
    base_id_ = body_id_[0];
    if (!options_.fixed_base) {
      const int root = mj_name2id(m, mjOBJ_JOINT, "root");
      root_qpos_ = m->jnt_qposadr[root];
      root_dof_ = m->jnt_dofadr[root];
    }
    qpos_adr_.resize(num_joints_);
    dof_adr_.resize(num_joints_);
    for (int i = 0; i < num_joints_; ++i) {
      const int b = model.bodyOfJoint(robot_.config.joint_order[i]);
      const int j = mj_name2id(m, mjOBJ_JOINT, mjcfJointName(b).c_str());
      qpos_adr_[i] = m->jnt_qposadr[j];
      dof_adr_[i] = m->jnt_dofadr[j];
    }
    applyJointDynamics();
  }

  // The same values the MJCF states, written into the compiled model (setJointDynamics between resets).
  void applyJointDynamics() {
    mjModel* m = m_.get();
    const bool on = has_drive_ && drive_.effort_limit > 0 && (drive_.kp > 0 || drive_.kd > 0);
    for (int i = 0; i < num_joints_; ++i) {
      m->dof_armature[dof_adr_[i]] = jd_.armature[i];
      m->dof_damping[dof_adr_[i]] = jd_.damping[i];
      m->dof_frictionloss[dof_adr_[i]] = jd_.friction[i];
      mjtNum* gain = m->actuator_gainprm + i * mjNGAIN;
      mjtNum* bias = m->actuator_biasprm + i * mjNBIAS;
      gain[0] = on ? drive_.kp : 0.0;
      bias[0] = 0.0;
      bias[1] = on ? -drive_.kp : 0.0;
      bias[2] = on ? -drive_.kd : 0.0;
      m->actuator_forcelimited[i] = on ? 1 : 0;
      m->actuator_forcerange[2 * i] = on ? -drive_.limit(i) : 0.0;
      m->actuator_forcerange[2 * i + 1] = on ? drive_.limit(i) : 0.0;
    }
  }

  void poison(RawState& raw, robot::RobotState& out) const {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    raw.T_WB.translation().setConstant(nan);
    raw.p_WBcom.setConstant(nan);
    raw.v_WBcom_W.setConstant(nan);
    raw.w_WB_W.setConstant(nan);
    out.p_WB = raw.p_WBcom;
    out.p_WBcom = raw.p_WBcom;
    out.v_WBcom_W = raw.v_WBcom_W;
    out.w_WB_W = raw.w_WB_W;
    out.q.setConstant(nan);
    out.qd.setConstant(nan);
    std::fill(out.body_min_z.begin(), out.body_min_z.end(), nan);
    for (auto& f : out.feet) {
      f.p_W.setConstant(nan);
      f.v_W.setConstant(nan);
    }
  }

  robot::Robot robot_;
  WorldOptions options_;
  std::vector<FootSpec> feet_;
  std::vector<terrain::Box> boxes_;
  std::vector<terrain::HeightField> heightfields_;
  robot::JointDynamics jd_, compiled_jd_;
  ImplicitDrive drive_, compiled_drive_;
  bool has_drive_ = false, compiled_has_drive_ = false;
  bool stale_model_ = true;        // terrain or joint dynamics changed since the last compile
  bool terrain_changed_ = false;   // terrain added since the last compile (rays need another model)
  bool kinematics_stale_ = true;   // kin_ does not hold the current qpos/qvel's kinematics
  bool blown_up_ = false;
  std::unique_ptr<mjModel, ModelDeleter> m_;
  std::unique_ptr<mjData, DataDeleter> d_;
  std::unique_ptr<mjData, DataDeleter> kin_;  // readRaw's kinematics, never stepped
  mutable std::unique_ptr<RayScene> ray_model_;
  int num_joints_ = 0;
  int base_id_ = -1, root_qpos_ = 0, root_dof_ = 0;
  std::vector<int> body_id_, qpos_adr_, dof_adr_;
  std::vector<GeomKind> geom_kind_;
  std::vector<int> geom_body_, geom_shape_;
};

}  // namespace

std::unique_ptr<Backend> makeMujocoBackend(const robot::Robot& robot, const WorldOptions& options,
                                           const std::vector<FootSpec>& feet) {
  return std::make_unique<MujocoBackend>(robot, options, feet);
}

}  // namespace gecco::sim::detail
