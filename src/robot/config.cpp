#include "gecco/robot/config.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "gecco/core/config.hpp"
#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"

namespace fs = std::filesystem;

namespace gecco::robot {

const std::vector<std::string>& actuatorTypes() {
  static const std::vector<std::string> types{"pd", "dc_motor", "lstm", "implicit_pd"};
  return types;
}

ActuatorConfig parseActuatorConfig(const ConfigNode& node, const ActuatorConfig& defaults,
                                   const std::vector<std::string>& joint_order) {
  node.allowKeys({"type", "kp", "kd", "effort_limit", "saturation_effort", "velocity_limit", "network",
                  "input_scale_pos", "input_scale_vel", "output_scale"});
  ActuatorConfig a = defaults;
  a.type = node.getEnum("type", actuatorTypes(), defaults.type);
  a.kp = node.getDouble("kp", defaults.kp, 0.0);
  a.kd = node.getDouble("kd", defaults.kd, 0.0);
  if (auto e = node.find("effort_limit")) parseEffortLimit(*e, joint_order, &a);
  a.saturation_effort = node.getDouble("saturation_effort", defaults.saturation_effort, 0.0);
  a.velocity_limit = node.getDouble("velocity_limit", defaults.velocity_limit, 1e-9);
  a.input_scale_pos = node.getDouble("input_scale_pos", defaults.input_scale_pos);
  a.input_scale_vel = node.getDouble("input_scale_vel", defaults.input_scale_vel);
  a.output_scale = node.getDouble("output_scale", defaults.output_scale);
  if (auto n = node.find("network")) a.network = n->resolvePath(n->asString());
  if (a.type == "lstm") {
    if (a.network.empty()) node.fail("type 'lstm' needs a 'network' file");
    if (!isRegularFile(a.network)) {
      node.at("network").fail("actuator network file '" + a.network.string() + "' not found");
    }
  }
  if (a.type == "dc_motor" && a.saturation_effort < a.effort_limit) {
    node.fail("saturation_effort must be >= effort_limit for a DC motor");
  }
  return a;
}

std::string ActuatorConfig::describeEffort(const std::vector<std::string>& joint_order) const {
  if (effort_limits.size() == 0) return fmt::format("{}", effort_limit);
  std::string out;
  for (Eigen::Index i = 0; i < effort_limits.size(); ++i)
    out += fmt::format("{}{}:{}", i ? "," : "",
                       i < static_cast<Eigen::Index>(joint_order.size()) ? joint_order[static_cast<std::size_t>(i)] : "?",
                       effort_limits[i]);
  return out;
}

bool JointDynamics::any() const {
  auto nonzero = [](const VecX& v) { return v.size() > 0 && (v.array() != 0.0).any(); };
  return nonzero(armature) || nonzero(friction) || nonzero(damping);
}

std::string JointDynamics::describe(const std::vector<std::string>& joint_order) const {
  std::string out;
  auto add = [&](const char* what, const VecX& v, const char* unit) {
    if (v.size() == 0 || (v.array() == 0.0).all()) return;
    if (!out.empty()) out += " ";
    std::string values;
    if ((v.array() == v[0]).all()) {
      values = fmt::format("{}", v[0]);
    } else {
      for (Eigen::Index i = 0; i < v.size(); ++i)
        values += fmt::format("{}{}:{}", i ? "," : "", i < static_cast<Eigen::Index>(joint_order.size()) ? joint_order[i] : "?", v[i]);
    }
    out += fmt::format("{}={} {}", what, values, unit);
  };
  add("armature", armature, "kg m^2");
  add("friction", friction, "N m");
  add("damping", damping, "N m s/rad");
  return out.empty() ? "none" : out;
}

namespace {

// '*' matches any run of characters (IsaacLab names joints by patterns such as ".*_KFE").
bool globMatch(const std::string& pattern, const std::string& name) {
  std::size_t p = 0, n = 0, star = std::string::npos, mark = 0;
  while (n < name.size()) {
    if (p < pattern.size() && pattern[p] == name[n]) {
      ++p;
      ++n;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = n;
    } else if (star != std::string::npos) {
      p = star + 1;
      n = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

VecX perJoint(const ConfigNode& n, const std::vector<std::string>& order, const VecX& defaults, const char* unit,
              bool positive = false) {
  const auto nj = static_cast<Eigen::Index>(order.size());
  VecX v = defaults.size() == nj ? defaults : VecX::Zero(nj);
  auto value = [&](const ConfigNode& x) {
    const double d = x.asDouble();
    if (!(positive ? d > 0.0 : d >= 0.0) || !std::isfinite(d))
      x.fail(fmt::format("must be a finite number {} 0 ({})", positive ? ">" : ">=", unit));
    return d;
  };
  if (n.isScalar()) {
    v.setConstant(value(n));
  } else if (n.isSequence()) {
    if (static_cast<Eigen::Index>(n.size()) != nj)
      n.fail(fmt::format("expected {} values (one per joint of joint_order), got {}", nj, n.size()));
    for (std::size_t i = 0; i < n.size(); ++i) v[static_cast<Eigen::Index>(i)] = value(n[i]);
  } else if (n.isMap()) {
    // Exact names first, so that a pattern never overrides a joint named on its own.
    std::vector<bool> exact(order.size(), false);
    for (const std::string& key : n.keys()) {
      const auto it = std::find(order.begin(), order.end(), key);
      if (it == order.end()) continue;
      const auto i = static_cast<std::size_t>(it - order.begin());
      v[static_cast<Eigen::Index>(i)] = value(n.at(key));
      exact[i] = true;
    }
    for (const std::string& key : n.keys()) {
      if (std::find(order.begin(), order.end(), key) != order.end()) continue;
      bool matched = false;
      for (std::size_t i = 0; i < order.size(); ++i) {
        if (!globMatch(key, order[i])) continue;
        matched = true;
        if (!exact[i]) v[static_cast<Eigen::Index>(i)] = value(n.at(key));
      }
      if (!matched) n.at(key).fail("'" + key + "' names no joint of joint_order");
    }
  } else {
    n.fail("expected a number, a list in joint_order, or a map joint: value");
  }
  return v;
}

}  // namespace

void parseEffortLimit(const ConfigNode& node, const std::vector<std::string>& joint_order, ActuatorConfig* a) {
  if (node.isScalar()) {
    const double e = node.asDouble();
    if (!(e >= 0.0) || !std::isfinite(e)) node.fail("must be a finite number >= 0 (N m)");
    a->effort_limit = e;
    a->effort_limits = VecX();
    return;
  }
  if (!node.isMap()) node.fail("expected a number (N m, every joint) or a map joint name or pattern: N m");
  if (joint_order.empty()) node.fail("a per-joint effort_limit needs the robot's joint_order to name joints by");
  const auto nj = static_cast<Eigen::Index>(joint_order.size());
  const VecX start = a->effort_limits.size() == nj ? a->effort_limits : VecX(VecX::Constant(nj, a->effort_limit));
  const VecX v = perJoint(node, joint_order, start, "N m", true);
  a->effort_limit = v.maxCoeff();
  // One value for every joint is the scalar form, so that its actuator and result lines are the same.
  if ((v.array() == v[0]).all()) a->effort_limits = VecX();
  else a->effort_limits = v;
}

JointDynamics parseJointDynamics(const ConfigNode& node, const std::vector<std::string>& joint_order,
                                 const JointDynamics& defaults) {
  if (!node.isMap()) node.fail("expected a map with armature, friction and/or damping");
  node.allowKeys({"armature", "friction", "damping"});
  const auto nj = static_cast<Eigen::Index>(joint_order.size());
  JointDynamics d;
  d.armature = defaults.armature.size() == nj ? defaults.armature : VecX::Zero(nj);
  d.friction = defaults.friction.size() == nj ? defaults.friction : VecX::Zero(nj);
  d.damping = defaults.damping.size() == nj ? defaults.damping : VecX::Zero(nj);
  if (auto a = node.find("armature")) d.armature = perJoint(*a, joint_order, d.armature, "kg m^2");
  if (auto f = node.find("friction")) d.friction = perJoint(*f, joint_order, d.friction, "N m");
  if (auto b = node.find("damping")) d.damping = perJoint(*b, joint_order, d.damping, "N m s/rad");
  return d;
}

RobotConfig loadRobotConfig(const fs::path& file) {
  const ConfigNode root = ConfigNode::loadFile(file);
  if (!root.isMap()) root.fail("robot.yaml must be a map");
  root.allowKeys({"name", "urdf", "package_paths", "base", "joint_order", "default_joint_pos", "feet",
                  "termination_bodies", "spawn_height", "nominal_base_height", "foot_contact_threshold",
                  "foot_contact", "actuator", "joint_dynamics", "planner"});
  RobotConfig c;
  c.file = file;
  auto remember = [&](const ConfigNode& n) { c.key_lines[n.keyPath()] = n.line(); };
  c.key_lines[""] = root.line();

  c.name = root.getString("name");
  {
    const ConfigNode u = root.at("urdf");
    c.urdf = u.resolvePath(u.asString());
    if (!isRegularFile(c.urdf)) u.fail("URDF file '" + c.urdf.string() + "' not found");
  }
  if (auto pp = root.find("package_paths")) {
    for (std::size_t i = 0; i < pp->size(); ++i) {
      const ConfigNode p = (*pp)[i];
      c.package_paths.push_back(p.resolvePath(p.asString()));
    }
    if (!pp->isSequence()) pp->fail("expected a list of directories");
  }
  {
    const ConfigNode b = root.at("base");
    c.base = b.asString();
    remember(b);
  }

  const ConfigNode order = root.at("joint_order");
  if (!order.isSequence() || order.size() == 0) order.fail("expected a non-empty list of joint names");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const ConfigNode j = order[i];
    const std::string name = j.asString();
    if (!seen.insert(name).second) j.fail("joint '" + name + "' listed twice");
    c.joint_order.push_back(name);
    remember(j);
  }

  // Either a list in joint_order or a map joint -> value (every joint named exactly once).
  const ConfigNode dp = root.at("default_joint_pos");
  c.default_joint_pos = VecX::Zero(static_cast<Eigen::Index>(c.joint_order.size()));
  if (dp.isSequence()) {
    const auto v = dp.asDoubleVector(static_cast<long>(c.joint_order.size()));
    for (std::size_t i = 0; i < v.size(); ++i) {
      c.default_joint_pos[static_cast<Eigen::Index>(i)] = v[i];
      c.key_lines["default_joint_pos." + c.joint_order[i]] = dp[i].line();
    }
  } else if (dp.isMap()) {
    dp.allowKeys(c.joint_order);
    for (std::size_t i = 0; i < c.joint_order.size(); ++i) {
      const ConfigNode q = dp.at(c.joint_order[i]);
      c.default_joint_pos[static_cast<Eigen::Index>(i)] = q.asDouble();
      c.key_lines["default_joint_pos." + c.joint_order[i]] = q.line();
    }
  } else {
    dp.fail("expected a list (in joint_order) or a map joint: position");
  }

  const ConfigNode feet = root.at("feet");
  if (!feet.isSequence() || feet.size() == 0) feet.fail("expected a non-empty list of feet");
  for (std::size_t i = 0; i < feet.size(); ++i) {
    const ConfigNode f = feet[i];
    f.allowKeys({"name", "frame", "offset", "radius"});
    FootConfig fc;
    fc.name = f.getString("name");
    const ConfigNode fr = f.at("frame");
    fc.frame = fr.asString();
    remember(fr);
    if (auto o = f.find("offset")) {
      const auto v = o->asDoubleVector(3);
      fc.offset_F = Vec3(v[0], v[1], v[2]);
    }
    fc.radius = f.getDouble("radius", fc.radius, 1e-4, 1.0);
    if (auto r = f.find("radius")) remember(*r);
    for (const auto& other : c.feet)
      if (other.name == fc.name) f.at("name").fail("foot '" + fc.name + "' listed twice");
    c.feet.push_back(fc);
  }

  if (auto tb = root.find("termination_bodies")) {
    if (!tb->isSequence()) tb->fail("expected a list of body names");
    for (std::size_t i = 0; i < tb->size(); ++i) {
      const ConfigNode t = (*tb)[i];
      c.termination_bodies.push_back(t.asString());
      remember(t);
    }
  }
  c.spawn_height = root.getDouble("spawn_height", c.spawn_height, 0.0, 100.0);
  c.nominal_base_height = root.getDouble("nominal_base_height", c.nominal_base_height, 0.0, 100.0);
  if (auto n = root.find("nominal_base_height")) remember(*n);
  c.foot_contact_threshold = root.getDouble("foot_contact_threshold", c.foot_contact_threshold, 0.0);
  c.foot_contact = root.getEnum("foot_contact", {"sphere", "link"}, "sphere") == "link" ? FootContact::Link
                                                                                     : FootContact::Sphere;
  if (auto a = root.find("actuator")) c.actuator = parseActuatorConfig(*a, c.actuator, c.joint_order);
  {
    const auto nj = static_cast<Eigen::Index>(c.joint_order.size());
    c.joint_dynamics.armature = VecX::Zero(nj);
    c.joint_dynamics.friction = VecX::Zero(nj);
    c.joint_dynamics.damping = VecX::Zero(nj);
  }
  if (auto jd = root.find("joint_dynamics")) c.joint_dynamics = parseJointDynamics(*jd, c.joint_order, c.joint_dynamics);
  if (auto p = root.find("planner")) {
    if (!p->isMap()) p->fail("expected a map of the evaluation planner's values (step_length_min, ...)");
    p->allowKeys({"step_length_min", "step_length_max", "stance_width", "stance_length", "base_height",
                  "contact_height"});
    remember(*p);
    // The bounds a suite's planner: block has for the same keys (eval::loadSuite).
    auto value = [&](const char* key, double lo, double hi) -> std::optional<double> {
      const auto n = p->find(key);
      if (!n) return std::nullopt;
      remember(*n);
      return n->asDouble(lo, hi);
    };
    PlannerNominal& pl = c.planner;
    pl.step_length_min = value("step_length_min", 0.01, 1.0);
    pl.step_length_max = value("step_length_max", pl.step_length_min.value_or(0.01), 1.0);
    pl.stance_width = value("stance_width", 0.0, 1.0);
    pl.stance_length = value("stance_length", 0.1, 2.0);
    pl.base_height = value("base_height", 0.1, 2.0);
    pl.contact_height = value("contact_height", 0.0, 1.0);
  }
  return c;
}

namespace {

[[noreturn]] void failAt(const RobotConfig& c, const std::string& key, const std::string& problem) {
  const auto it = c.key_lines.find(key);
  throw ConfigError(c.file.string(), it == c.key_lines.end() ? 0 : it->second, key, problem);
}

}  // namespace

void validateAgainstModel(const RobotConfig& c, const RobotModel& m) {
  const std::string urdf = m.source.filename().string();
  if (m.bodies.empty() || m.bodies[0].name != c.base) {
    const auto f = m.frames.find(c.base);
    if (f == m.frames.end())
      failAt(c, "base", "link '" + c.base + "' is not in " + urdf);
    failAt(c, "base", "link '" + c.base + "' is not the root of " + urdf + " (the root is '" +
                          (m.bodies.empty() ? std::string("?") : m.bodies[0].name) + "')");
  }
  for (std::size_t i = 0; i < c.joint_order.size(); ++i) {
    const std::string key = "joint_order[" + std::to_string(i) + "]";
    const int b = m.bodyOfJoint(c.joint_order[i]);
    if (b < 0) failAt(c, key, "joint '" + c.joint_order[i] + "' is not a moving joint of " + urdf);
    const Body& body = m.bodies[static_cast<std::size_t>(b)];
    const double q = c.default_joint_pos[static_cast<Eigen::Index>(i)];
    if (q < body.lower || q > body.upper)
      failAt(c, "default_joint_pos." + c.joint_order[i], "default position " + std::to_string(q) + " of joint '" + c.joint_order[i] +
                         "' is outside its URDF limits [" + std::to_string(body.lower) + ", " +
                         std::to_string(body.upper) + "]");
  }
  for (const std::string& j : m.jointNames()) {
    if (std::find(c.joint_order.begin(), c.joint_order.end(), j) == c.joint_order.end())
      failAt(c, "joint_order", "moving joint '" + j + "' of " + urdf + " is missing from joint_order");
  }
  for (std::size_t i = 0; i < c.feet.size(); ++i) {
    if (m.frames.find(c.feet[i].frame) == m.frames.end())
      failAt(c, "feet[" + std::to_string(i) + "].frame", "link '" + c.feet[i].frame + "' is not in " + urdf);
    if (c.foot_contact == FootContact::Link) {
      const auto& shapes = m.bodies[m.frames.at(c.feet[i].frame).body].collisions;
      if (std::none_of(shapes.begin(), shapes.end(), [&](const Shape& s) { return s.source_link == c.feet[i].frame; }))
        failAt(c, "feet[" + std::to_string(i) + "].frame",
               "link '" + c.feet[i].frame + "' has no collision shape in " + urdf + ", so foot_contact: link cannot see it touch");
    }
  }
  for (std::size_t i = 0; i < c.termination_bodies.size(); ++i) {
    const std::string& t = c.termination_bodies[i];
    if (m.bodyIndex(t) < 0) {
      const std::string key = "termination_bodies[" + std::to_string(i) + "]";
      if (m.frames.count(t))
        failAt(c, key, "link '" + t + "' is merged into body '" + m.bodies[m.frames.at(t).body].name +
                           "'; name the body");
      failAt(c, key, "body '" + t + "' is not in " + urdf);
    }
  }
}

Robot loadRobot(const fs::path& robot_yaml) {
  Robot r;
  r.config = loadRobotConfig(robot_yaml);
  UrdfOptions opt;
  opt.package_paths = r.config.package_paths;
  r.model = loadUrdf(r.config.urdf, opt);
  validateAgainstModel(r.config, r.model);
  for (const std::string& j : r.config.joint_order) r.policy_to_body.push_back(r.model.bodyOfJoint(j));
  return r;
}

}  // namespace gecco::robot

namespace gecco::robot {

VecX policyToBodyOrder(const Robot& r, const VecX& q_policy) {
  if (static_cast<std::size_t>(q_policy.size()) != r.policy_to_body.size())
    throw Error("policyToBodyOrder: " + std::to_string(q_policy.size()) + " values for " +
                std::to_string(r.policy_to_body.size()) + " joints");
  VecX q = VecX::Zero(static_cast<Eigen::Index>(r.model.bodies.size()));
  for (std::size_t i = 0; i < r.policy_to_body.size(); ++i)
    q[r.policy_to_body[i]] = q_policy[static_cast<Eigen::Index>(i)];
  return q;
}

Vec3 footPositionInBase(const Robot& r, std::size_t i, const VecX& q_policy) {
  const FootConfig& f = r.config.feet.at(i);
  const Frame& fr = r.model.frame(f.frame);
  const auto T = bodyPosesInBase(r.model, policyToBodyOrder(r, q_policy));
  return T[static_cast<std::size_t>(fr.body)] * (fr.T_BF * f.offset_F);
}

}  // namespace gecco::robot
