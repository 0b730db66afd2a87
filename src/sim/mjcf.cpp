#include "mjcf.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "gecco/core/error.hpp"

namespace gecco::sim::detail {

std::string mjcfBodyName(int b) { return fmt::format("b{}", b); }
std::string mjcfJointName(int b) { return fmt::format("j{}", b); }
std::string mjcfGeomName(int b, int s) { return fmt::format("g{}_{}", b, s); }
std::string mjcfTerrainName(int k) { return fmt::format("t{}", k); }
std::string mjcfHfieldName(int k) { return fmt::format("h{}", k); }
std::string mjcfActuatorName(int i) { return fmt::format("a{}", i); }

MjHfieldPlacement mjHfieldPlacement(const terrain::HeightField& hf) {
  MjHfieldPlacement p;
  p.half_x = 0.5 * (hf.nx - 1) * hf.spacing;
  p.half_y = 0.5 * (hf.ny - 1) * hf.spacing;
  p.z_min = hf.minHeight();
  // MuJoCo wants a positive elevation range; a flat field gets a token one (its data stay 0).
  p.z_range = std::max(hf.maxHeight() - p.z_min, 1e-6);
  // The solid below the surface (Bullet's field has none): deep enough that no foot pushes through.
  p.base = 1.0;
  p.pos = Vec3(hf.origin.x() + p.half_x, hf.origin.y() + p.half_y, p.z_min);
  return p;
}

namespace {

// fmt's "{}" prints the shortest text that reads back as the same double: the model gets exact values.
std::string vec(const Vec3& v) { return fmt::format("{} {} {}", v.x(), v.y(), v.z()); }
std::string quat(const Mat3& R) {
  Quat q(R);
  q.normalize();
  return fmt::format("{} {} {} {}", q.w(), q.x(), q.y(), q.z());
}
std::string quat(const Quat& q_in) {
  const Quat q = q_in.normalized();
  return fmt::format("{} {} {} {}", q.w(), q.x(), q.y(), q.z());
}

const char* integratorName(MujocoOptions::Integrator i) {
  switch (i) {
    case MujocoOptions::Integrator::Euler: return "Euler";
    case MujocoOptions::Integrator::Implicit: return "implicit";
    case MujocoOptions::Integrator::Rk4: return "RK4";
  }
  return "?";
}
const char* coneName(MujocoOptions::Cone c) { return c == MujocoOptions::Cone::Elliptic ? "elliptic" : "pyramidal"; }
const char* solverName(MujocoOptions::Solver s) {
  switch (s) {
    case MujocoOptions::Solver::Pgs: return "PGS";
    case MujocoOptions::Solver::Cg: return "CG";
    case MujocoOptions::Solver::Newton: return "Newton";
  }
  return "?";
}

// Collision bits. Robot geoms: contype 1, conaffinity 1|2 with self-collision, 2 without. Terrain:
// contype 2, conaffinity 1. MuJoCo collides a pair when (contype_a & conaffinity_b) or
// (contype_b & conaffinity_a): robot-terrain always, terrain-terrain never, robot-robot only with
// self-collision. MuJoCo itself never collides geoms of one body, nor a body with its parent (the
// filterparent flag, left enabled): Bullet's disableParentCollision.
constexpr int kRobotContype = 1;
constexpr int kTerrainContype = 2;

struct Writer {
  const MjcfScene& s;
  const robot::RobotModel& model;
  const WorldOptions& o;
  std::vector<std::vector<int>> children;
  std::vector<int> policy_of_body;  // body -> policy joint index, -1 for none
  std::string out;

  explicit Writer(const MjcfScene& scene)
      : s(scene), model(scene.robot->model), o(*scene.options), children(model.bodies.size()),
        policy_of_body(model.bodies.size(), -1) {
    for (std::size_t b = 1; b < model.bodies.size(); ++b) children[model.bodies[b].parent].push_back(static_cast<int>(b));
    const auto& order = s.robot->config.joint_order;
    for (std::size_t i = 0; i < order.size(); ++i) {
      const int b = model.bodyOfJoint(order[i]);
      if (b > 0) policy_of_body[b] = static_cast<int>(i);
    }
  }

  double perJoint(const VecX* v, int i) const {
    return (v && i >= 0 && i < v->size()) ? (*v)[i] : 0.0;
  }

  std::string contact(bool terrain) const {
    const auto& m = o.mujoco;
    const double mu = terrain ? o.friction_robot_static * o.friction_ground : o.friction_robot_static;
    const int contype = terrain ? kTerrainContype : kRobotContype;
    const int conaffinity = terrain ? kRobotContype : (o.self_collision ? kRobotContype | kTerrainContype : kTerrainContype);
    // Torsional and rolling friction are MuJoCo's defaults and unused: condim 3 is sliding only.
    return fmt::format(
        R"(contype="{}" conaffinity="{}" condim="3" priority="{}" friction="{} 0.005 0.0001" solref="{} {}" )"
        R"(solimp="{} {} {} {} {}" margin="{}" gap="0" group="{}")",
        contype, conaffinity, terrain ? 1 : 0, mu, m.solref[0], m.solref[1], m.solimp[0], m.solimp[1], m.solimp[2],
        m.solimp[3], m.solimp[4], m.margin, terrain ? kMjTerrainGroup : 0);
  }

  void assets() {
    out += "  <asset>\n";
    for (std::size_t b = 0; b < model.bodies.size(); ++b) {
      const auto& shapes = model.bodies[b].collisions;
      for (std::size_t k = 0; k < shapes.size(); ++k) {
        if (shapes[k].type != robot::ShapeType::ConvexHull) continue;
        std::string v;
        for (const auto& p : shapes[k].points) v += vec(p) + " ";
        if (!v.empty()) v.pop_back();
        // MuJoCo collides a mesh as its convex hull: the shape's points are that hull's vertices.
        out += fmt::format("    <mesh name=\"m{}_{}\" vertex=\"{}\"/>\n", b, k, v);
      }
    }
    const auto& hfs = *s.heightfields;
    for (std::size_t k = 0; k < hfs.size(); ++k) {
      const MjHfieldPlacement p = mjHfieldPlacement(hfs[k]);
      // Rows run along y, columns along x, row 0 at -y: hfield_data[iy * nx + ix] is the
      // HeightField's own x-fastest layout. The data are written after compiling.
      out += fmt::format("    <hfield name=\"{}\" nrow=\"{}\" ncol=\"{}\" size=\"{} {} {} {}\"/>\n",
                         mjcfHfieldName(static_cast<int>(k)), hfs[k].ny, hfs[k].nx, p.half_x, p.half_y, p.z_range,
                         p.base);
    }
    out += "  </asset>\n";
  }

  void writeBody(int b, int depth) {
    const auto& body = model.bodies[b];
    const std::string ind(2 * depth, ' ');
    if (b == 0) {
      // A fixed base has its pose set in the model at every reset (body_pos/body_quat). MuJoCo then
      // counts it as part of the world body, and never collides world geoms with each other: a
      // fixed base does not touch the terrain (its links do). Bullet's fixed base would.
      out += ind + fmt::format("<body name=\"{}\">\n", mjcfBodyName(b));
      if (!o.fixed_base) out += ind + "  <freejoint name=\"root\"/>\n";
    } else {
      out += ind + fmt::format("<body name=\"{}\" pos=\"{}\" quat=\"{}\">\n", mjcfBodyName(b),
                               vec(body.T_PJ.translation()), quat(body.T_PJ.linear()));
      const int i = policy_of_body[b];
      const bool limited = o.joint_limits && body.joint_type != robot::JointType::Continuous &&
                           std::isfinite(body.lower) && std::isfinite(body.upper) && body.lower < body.upper;
      const char* type = nullptr;
      switch (body.joint_type) {
        case robot::JointType::Revolute:
        case robot::JointType::Continuous: type = "hinge"; break;
        case robot::JointType::Prismatic: type = "slide"; break;
        case robot::JointType::Floating:
          throw Error(fmt::format("{}: body '{}' has a floating joint below the base", model.source.string(), body.name));
      }
      const auto* jd = s.joint_dynamics;
      out += ind + fmt::format(
                       "  <joint name=\"{}\" type=\"{}\" pos=\"0 0 0\" axis=\"{}\" limited=\"{}\"{} armature=\"{}\" "
                       "damping=\"{}\" frictionloss=\"{}\"/>\n",
                       mjcfJointName(b), type, vec(body.axis_J.normalized()), limited ? "true" : "false",
                       limited ? fmt::format(" range=\"{} {}\"", body.lower, body.upper) : std::string(),
                       perJoint(jd ? &jd->armature : nullptr, i), perJoint(jd ? &jd->damping : nullptr, i),
                       perJoint(jd ? &jd->friction : nullptr, i));
    }
    const auto& in = body.inertial;
    if (!(in.mass > 0))
      throw Error(fmt::format("{}: body '{}' has no mass; MuJoCo needs a positive mass for every moving body",
                              model.source.string(), body.name));
    const Mat3 I = 0.5 * (in.I_Com_B + in.I_Com_B.transpose());
    out += ind + fmt::format("  <inertial pos=\"{}\" mass=\"{}\" fullinertia=\"{} {} {} {} {} {}\"/>\n", vec(in.p_BCom),
                             in.mass, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
    const std::string c = contact(false);
    for (std::size_t k = 0; k < body.collisions.size(); ++k) {
      const auto& sh = body.collisions[k];
      std::string geom;
      switch (sh.type) {
        case robot::ShapeType::Box: geom = fmt::format("type=\"box\" size=\"{}\"", vec(0.5 * sh.size)); break;
        case robot::ShapeType::Cylinder:
          geom = fmt::format("type=\"cylinder\" size=\"{} {}\"", sh.size[0], 0.5 * sh.size[1]);
          break;
        case robot::ShapeType::Sphere: geom = fmt::format("type=\"sphere\" size=\"{}\"", sh.size[0]); break;
        case robot::ShapeType::ConvexHull: geom = fmt::format("type=\"mesh\" mesh=\"m{}_{}\"", b, k); break;
      }
      out += ind + fmt::format("  <geom name=\"{}\" {} pos=\"{}\" quat=\"{}\" {}/>\n",
                               mjcfGeomName(b, static_cast<int>(k)), geom, vec(sh.T_BS.translation()),
                               quat(sh.T_BS.linear()), c);
    }
    for (int child : children[b]) writeBody(child, depth + 1);
    out += ind + "</body>\n";
  }

  void terrain() {
    const std::string c = contact(true);
    int k = 0;
    for (const auto& box : *s.boxes)
      out += fmt::format("    <geom name=\"{}\" type=\"box\" size=\"{}\" pos=\"{}\" quat=\"{}\" {}/>\n",
                         mjcfTerrainName(k++), vec(box.half_extents), vec(box.center), quat(box.orientation()), c);
    const auto& hfs = *s.heightfields;
    for (std::size_t h = 0; h < hfs.size(); ++h) {
      const MjHfieldPlacement p = mjHfieldPlacement(hfs[h]);
      out += fmt::format("    <geom name=\"{}\" type=\"hfield\" hfield=\"{}\" pos=\"{}\" {}/>\n", mjcfTerrainName(k++),
                         mjcfHfieldName(static_cast<int>(h)), vec(p.pos), c);
    }
  }

  void actuators() {
    // One position servo per policy joint, in policy order (actuator i = policy joint i):
    // force = kp ctrl - kp q - kd qd, as MuJoCo's <position> with kv (which 2.2.2 lacks). The
    // implicit integrator takes the -kd qd term's derivative into its implicit velocity update.
    const ImplicitDrive* d = s.drive;
    const bool on = d && d->effort_limit > 0 && (d->kp > 0 || d->kd > 0);  // a zero effort limit exerts nothing
    out += "  <actuator>\n";
    const auto& order = s.robot->config.joint_order;
    for (std::size_t i = 0; i < order.size(); ++i) {
      const int b = model.bodyOfJoint(order[i]);
      out += fmt::format(
          "    <general name=\"{}\" joint=\"{}\" dyntype=\"none\" gaintype=\"fixed\" gainprm=\"{}\" biastype=\"affine\" "
          "biasprm=\"0 {} {}\" ctrllimited=\"false\" forcelimited=\"{}\"{}/>\n",
          mjcfActuatorName(static_cast<int>(i)), mjcfJointName(b), on ? d->kp : 0.0, on ? -d->kp : 0.0,
          on ? -d->kd : 0.0, on ? "true" : "false",
          on ? fmt::format(" forcerange=\"{} {}\"", -d->limit(static_cast<int>(i)), d->limit(static_cast<int>(i)))
             : std::string());
    }
    out += "  </actuator>\n";
  }
};

}  // namespace

std::string writeMjcf(const MjcfScene& scene) {
  Writer w(scene);
  const WorldOptions& o = *scene.options;
  const MujocoOptions& m = o.mujoco;
  auto& out = w.out;
  out += "<mujoco model=\"gecco\">\n";
  // No inertia from geoms, no mass or inertia bounds, nothing fused: the model is the RobotModel.
  out += "  <compiler angle=\"radian\" inertiafromgeom=\"false\" balanceinertia=\"false\" boundmass=\"0\" "
         "boundinertia=\"0\" fusestatic=\"false\" discardvisual=\"true\" settotalmass=\"-1\"/>\n";
  // MPR settings are MuJoCo's defaults, pinned; contact and constraint capacity: 150 contacts,
  // 600 constraint rows (the backend refuses a step that overflows either).
  out += fmt::format(
      "  <option timestep=\"{}\" gravity=\"0 0 {}\" integrator=\"{}\" cone=\"{}\" solver=\"{}\" iterations=\"{}\" "
      "tolerance=\"{}\" noslip_iterations=\"{}\" noslip_tolerance=\"{}\" mpr_iterations=\"50\" mpr_tolerance=\"1e-6\" "
      "impratio=\"{}\" jacobian=\"auto\" collision=\"all\" density=\"0\" viscosity=\"0\" wind=\"0 0 0\">\n",
      o.dt, -o.gravity, integratorName(m.integrator), coneName(m.cone), solverName(m.solver), m.iterations,
      m.tolerance, m.noslip_iterations, m.noslip_tolerance, m.impratio);
  out += fmt::format("    <flag warmstart=\"{}\" filterparent=\"enable\" gravity=\"enable\" contact=\"enable\" "
                     "limit=\"enable\" frictionloss=\"enable\" actuation=\"enable\" passive=\"enable\" "
                     "override=\"disable\" energy=\"disable\"/>\n",
                     m.warmstart ? "enable" : "disable");
  out += "  </option>\n";
  out += "  <size nconmax=\"150\" njmax=\"600\"/>\n";
  w.assets();
  out += "  <worldbody>\n";
  w.terrain();
  w.writeBody(0, 2);
  out += "  </worldbody>\n";
  w.actuators();
  out += "</mujoco>\n";
  return out;
}

}  // namespace gecco::sim::detail
