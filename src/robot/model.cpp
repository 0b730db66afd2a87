#include "gecco/robot/model.hpp"

#include "gecco/core/error.hpp"

namespace gecco::robot {

int RobotModel::bodyOfJoint(const std::string& joint_name) const {
  for (std::size_t i = 1; i < bodies.size(); ++i)
    if (bodies[i].joint_name == joint_name) return static_cast<int>(i);
  return -1;
}

int RobotModel::bodyIndex(const std::string& body_name) const {
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == body_name) return static_cast<int>(i);
  return -1;
}

std::vector<std::string> RobotModel::jointNames() const {
  std::vector<std::string> names;
  for (std::size_t i = 1; i < bodies.size(); ++i) names.push_back(bodies[i].joint_name);
  return names;
}

double RobotModel::totalMass() const {
  double m = 0.0;
  for (const Body& b : bodies) m += b.inertial.mass;
  return m;
}

const Frame& RobotModel::frame(const std::string& link) const {
  const auto it = frames.find(link);
  if (it == frames.end())
    throw Error(source.string() + ": no link named '" + link + "' in robot '" + name + "'");
  return it->second;
}

}  // namespace gecco::robot

namespace gecco::robot {

std::vector<Iso3> bodyPosesInBase(const RobotModel& m, const VecX& q_body) {
  if (static_cast<std::size_t>(q_body.size()) != m.bodies.size())
    throw Error("bodyPosesInBase: " + std::to_string(q_body.size()) + " joint positions for " +
                std::to_string(m.bodies.size()) + " bodies");
  std::vector<Iso3> T(m.bodies.size(), Iso3::Identity());
  for (std::size_t b = 1; b < m.bodies.size(); ++b) {
    const Body& body = m.bodies[b];
    const double q = q_body[static_cast<Eigen::Index>(b)];
    Iso3 T_JB = Iso3::Identity();
    if (body.joint_type == JointType::Prismatic) T_JB.translation() = body.axis_J * q;
    else T_JB.linear() = Eigen::AngleAxisd(q, body.axis_J).toRotationMatrix();
    // Topological order: the parent's pose is already known.
    T[b] = T[static_cast<std::size_t>(body.parent)] * body.T_PJ * T_JB;
  }
  return T;
}

}  // namespace gecco::robot
