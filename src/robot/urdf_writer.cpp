// RobotModel -> compact URDF: one link per moving body (merged inertial, collision primitives), plus
// the frames the caller wants kept (e.g. feet) as massless fixed links carrying their own shapes.
#include <cmath>
#include <cstdio>
#include <functional>
#include <set>
#include <sstream>

#include "gecco/core/error.hpp"
#include "gecco/robot/model.hpp"

namespace gecco::robot {
namespace {

std::string num(double v) {
  if (std::abs(v) < 1e-12) v = 0.0;  // no "-0" or 1e-14 noise from rotations in the output
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

std::string origin(const Iso3& T) {
  const Vec3 p = T.translation();
  const Vec3 r = rpyOf(T.linear());
  return "<origin xyz=\"" + num(p.x()) + " " + num(p.y()) + " " + num(p.z()) + "\" rpy=\"" + num(r.x()) + " " +
         num(r.y()) + " " + num(r.z()) + "\"/>";
}

std::string geometry(const Shape& s) {
  switch (s.type) {
    case ShapeType::Box:
      return "<box size=\"" + num(s.size.x()) + " " + num(s.size.y()) + " " + num(s.size.z()) + "\"/>";
    case ShapeType::Cylinder:
      return "<cylinder radius=\"" + num(s.size.x()) + "\" length=\"" + num(s.size.y()) + "\"/>";
    case ShapeType::Sphere: return "<sphere radius=\"" + num(s.size.x()) + "\"/>";
    case ShapeType::ConvexHull: return "<mesh filename=\"file://" + s.mesh_file.string() + "\"/>";
  }
  return "";
}

void writeShapes(std::ostringstream& o, const std::vector<Shape>& shapes, const Iso3& T_FB,
                 const std::function<bool(const Shape&)>& take) {
  for (const Shape& s : shapes) {
    if (!take(s)) continue;
    const std::string g = geometry(s);
    const std::string org = origin(T_FB * s.T_BS);
    o << "    <collision>\n      " << org << "\n      <geometry>" << g << "</geometry>\n    </collision>\n";
    o << "    <visual>\n      " << org << "\n      <geometry>" << g << "</geometry>\n    </visual>\n";
  }
}

}  // namespace

std::string toUrdf(const RobotModel& m, const std::vector<std::string>& keep_frames) {
  // Which body each kept frame hangs from; a shape goes with its source link if that is kept.
  std::set<std::string> kept(keep_frames.begin(), keep_frames.end());
  for (const auto& f : keep_frames) m.frame(f);  // throws if unknown
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<robot name=\"" << m.name << "\">\n";
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    const Body& body = m.bodies[b];
    if (body.parent >= 0) {
      const char* type = body.joint_type == JointType::Revolute     ? "revolute"
                         : body.joint_type == JointType::Continuous ? "continuous"
                                                                    : "prismatic";
      o << "  <joint name=\"" << body.joint_name << "\" type=\"" << type << "\">\n"
        << "    <parent link=\"" << m.bodies[body.parent].name << "\"/>\n    <child link=\"" << body.name << "\"/>\n"
        << "    " << origin(body.T_PJ) << "\n    <axis xyz=\"" << num(body.axis_J.x()) << " " << num(body.axis_J.y())
        << " " << num(body.axis_J.z()) << "\"/>\n    <limit effort=\"" << num(body.effort_limit) << "\" velocity=\""
        << num(body.velocity_limit) << "\"";
      if (body.joint_type != JointType::Continuous)
        o << " lower=\"" << num(body.lower) << "\" upper=\"" << num(body.upper) << "\"";
      o << "/>\n  </joint>\n";
    }
    const Inertial& in = body.inertial;
    const Mat3& I = in.I_Com_B;
    o << "  <link name=\"" << body.name << "\">\n";
    if (in.mass > 0.0) {
      o << "    <inertial>\n      <origin xyz=\"" << num(in.p_BCom.x()) << " " << num(in.p_BCom.y()) << " "
        << num(in.p_BCom.z()) << "\" rpy=\"0 0 0\"/>\n      <mass value=\"" << num(in.mass) << "\"/>\n"
        << "      <inertia ixx=\"" << num(I(0, 0)) << "\" ixy=\"" << num(I(0, 1)) << "\" ixz=\"" << num(I(0, 2))
        << "\" iyy=\"" << num(I(1, 1)) << "\" iyz=\"" << num(I(1, 2)) << "\" izz=\"" << num(I(2, 2))
        << "\"/>\n    </inertial>\n";
    }
    writeShapes(o, body.collisions, Iso3::Identity(), [&](const Shape& s) { return !kept.count(s.source_link); });
    o << "  </link>\n";
    for (const auto& f : keep_frames) {
      const Frame& fr = m.frame(f);
      if (fr.body != static_cast<int>(b)) continue;
      o << "  <joint name=\"" << body.name << "_" << f << "\" type=\"fixed\">\n    <parent link=\"" << body.name
        << "\"/>\n    <child link=\"" << f << "\"/>\n    " << origin(fr.T_BF) << "\n  </joint>\n";
      o << "  <link name=\"" << f << "\">\n";
      writeShapes(o, body.collisions, fr.T_BF.inverse(), [&](const Shape& s) { return s.source_link == f; });
      o << "  </link>\n";
    }
  }
  o << "</robot>\n";
  return o.str();
}

}  // namespace gecco::robot
