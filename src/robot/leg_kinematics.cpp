#include "gecco/robot/leg_kinematics.hpp"

#include <algorithm>
#include <cmath>

#include "gecco/core/error.hpp"

namespace gecco::robot {
namespace {

constexpr double kPi = 3.14159265358979323846;

Iso3 jointMotion(const Vec3& axis_J, double q) {
  Iso3 T = Iso3::Identity();
  T.linear() = Eigen::AngleAxisd(q, axis_J).toRotationMatrix();
  return T;
}

// Angle of an (x, z) vector measured so that a rotation about +y by b adds b to it.
double sagittalAngle(const Vec2& xz) { return std::atan2(xz.x(), xz.y()); }

Vec2 rotSagittal(const Vec2& xz, double b) {
  const double c = std::cos(b), s = std::sin(b);
  return Vec2(c * xz.x() + s * xz.y(), -s * xz.x() + c * xz.y());
}

// The value of `a` + 2 pi k nearest to `ref` (HFE/KFE limits span +-3 pi, so the branch matters).
double nearestTo(double a, double ref) { return ref + wrapAngle(a - ref); }

int signOf(double v) { return v >= 0.0 ? 1 : -1; }

}  // namespace

QuadrupedKinematics::QuadrupedKinematics(const RobotModel& model,
                                         const RobotConfig& config) {
  num_joints_ = static_cast<int>(config.joint_order.size());
  if (config.default_joint_pos.size() != num_joints_)
    throw Error(config.file.string() + ": default_joint_pos has " +
                std::to_string(config.default_joint_pos.size()) + " values for " +
                std::to_string(num_joints_) + " joints");
  q_default_ = config.default_joint_pos;
  lower_ = VecX::Constant(num_joints_, -1e9);
  upper_ = VecX::Constant(num_joints_, 1e9);

  auto policyIndex = [&](const std::string& joint) {
    const auto it = std::find(config.joint_order.begin(), config.joint_order.end(), joint);
    return it == config.joint_order.end() ? -1 : static_cast<int>(it - config.joint_order.begin());
  };

  // Whole-body records for the COM.
  bodies_.resize(model.bodies.size());
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    const robot::Body& body = model.bodies[b];
    BodyRec& r = bodies_[b];
    r.parent = body.parent;
    r.T_PJ = body.T_PJ;
    r.axis_J = body.axis_J;
    r.mass = body.inertial.mass;
    r.com = body.inertial.p_BCom;
    r.joint = b == 0 ? -1 : policyIndex(body.joint_name);
    if (b > 0 && r.joint < 0 && body.joint_type != robot::JointType::Floating)
      throw Error("robot '" + model.name + "': joint '" + body.joint_name +
                  "' is not in robot.yaml joint_order");
    if (b > 0 && body.parent >= static_cast<int>(b))
      throw Error("robot '" + model.name + "': bodies are not in topological order");
    if (r.joint >= 0) {
      lower_[r.joint] = body.lower;
      upper_[r.joint] = body.upper;
    }
    total_mass_ += r.mass;
  }

  for (const robot::FootConfig& foot : config.feet) {
    Leg leg;
    leg.foot = foot.name;
    const robot::Frame& frame = model.frame(foot.frame);
    const std::string where = "robot '" + model.name + "', foot " + foot.name + ": ";
    // Walk from the foot's body up to the base: ANYmal's legs have exactly three moving joints.
    std::vector<int> chain_bodies;
    for (int b = frame.body; b > 0; b = model.bodies[b].parent) chain_bodies.push_back(b);
    if (chain_bodies.size() != 3)
      throw Error(where + "expected 3 joints between the base and the foot, found " +
                  std::to_string(chain_bodies.size()));
    std::reverse(chain_bodies.begin(), chain_bodies.end());
    for (int i = 0; i < 3; ++i) {
      const robot::Body& body = model.bodies[chain_bodies[i]];
      if (body.joint_type != robot::JointType::Revolute &&
          body.joint_type != robot::JointType::Continuous)
        throw Error(where + "joint '" + body.joint_name + "' is not revolute");
      leg.body[i] = chain_bodies[i];
      leg.joint[i] = policyIndex(body.joint_name);
      if (leg.joint[i] < 0)
        throw Error(where + "joint '" + body.joint_name + "' is not in robot.yaml joint_order");
      leg.T_PJ[i] = body.T_PJ;
      leg.axis_J[i] = body.axis_J.normalized();
      leg.mass[i] = body.inertial.mass;
      leg.com[i] = body.inertial.p_BCom;
      leg.q_default[i] = q_default_[leg.joint[i]];
    }
    leg.p_foot_K = frame.T_BF * foot.offset_F;

    // Geometry at q = 0 in the base frame.
    std::array<Iso3, 3> T0;
    chain(leg, Vec3::Zero(), &T0);
    const Vec3 a0 = T0[0].linear() * leg.axis_J[0];
    const Vec3 a1 = T0[1].linear() * leg.axis_J[1];
    const Vec3 a2 = T0[2].linear() * leg.axis_J[2];
    constexpr double kTol = 1e-6;
    if (std::abs(std::abs(a0.x()) - 1.0) > kTol || std::abs(std::abs(a1.y()) - 1.0) > kTol ||
        std::abs(std::abs(a2.y()) - 1.0) > kTol)
      throw Error(where + "analytic IK needs the HAA axis along base x and the HFE/KFE axes along "
                  "base y at q = 0");
    leg.s_haa = signOf(a0.x());
    leg.s_hfe = signOf(a1.y());
    leg.s_kfe = signOf(a2.y());
    leg.o_haa = T0[0].translation();
    const Vec3 o1 = T0[1].translation();
    const Vec3 o2 = T0[2].translation();
    const Vec3 pf = T0[2] * leg.p_foot_K;
    leg.r01 = o1 - leg.o_haa;
    leg.l1 = Vec2((o2 - o1).x(), (o2 - o1).z());
    leg.l2 = Vec2((pf - o2).x(), (pf - o2).z());
    leg.lateral = (pf - leg.o_haa).y();
    const double gamma_default = wrapAngle(sagittalAngle(leg.l2) - sagittalAngle(leg.l1) +
                                           leg.s_kfe * leg.q_default[2]);
    leg.knee_sign = signOf(gamma_default);
    legs_.push_back(leg);
  }
}

Vec3 QuadrupedKinematics::legJoints(int leg, const VecX& q_policy) const {
  const auto& j = legs_[leg].joint;
  return Vec3(q_policy[j[0]], q_policy[j[1]], q_policy[j[2]]);
}

void QuadrupedKinematics::setLegJoints(int leg, const Vec3& q_leg, VecX* q_policy) const {
  const auto& j = legs_[leg].joint;
  for (int i = 0; i < 3; ++i) (*q_policy)[j[i]] = q_leg[i];
}

void QuadrupedKinematics::chain(const Leg& leg, const Vec3& q, std::array<Iso3, 3>* T_B) const {
  // The HAA body hangs off the base directly (checked in the constructor).
  Iso3 T = Iso3::Identity();
  for (int i = 0; i < 3; ++i) {
    T = T * leg.T_PJ[i] * jointMotion(leg.axis_J[i], q[i]);
    (*T_B)[i] = T;
  }
}

std::array<Iso3, 3> QuadrupedKinematics::linkPoses(int leg, const Vec3& q_leg) const {
  std::array<Iso3, 3> T;
  chain(legs_[leg], q_leg, &T);
  return T;
}

Vec3 QuadrupedKinematics::footPosition(int leg, const Vec3& q_leg) const {
  std::array<Iso3, 3> T;
  chain(legs_[leg], q_leg, &T);
  return T[2] * legs_[leg].p_foot_K;
}

Mat3 QuadrupedKinematics::footJacobian(int leg, const Vec3& q_leg) const {
  std::array<Iso3, 3> T;
  chain(legs_[leg], q_leg, &T);
  const Vec3 p = T[2] * legs_[leg].p_foot_K;
  Mat3 J;
  for (int i = 0; i < 3; ++i) {
    const Vec3 a = T[i].linear() * legs_[leg].axis_J[i];
    J.col(i) = a.cross(p - T[i].translation());
  }
  return J;
}

LegIk QuadrupedKinematics::inverse(int leg_index, const Vec3& p_B) const {
  const Leg& leg = legs_[leg_index];
  LegIk out;
  const Vec3 r = p_B - leg.o_haa;
  // HAA: in the HAA-rotated frame the foot sits at lateral offset `lateral` and at height vz
  // below the axis; the rotation about x preserves the distance from the axis.
  const double ryz2 = r.y() * r.y() + r.z() * r.z();
  const double d = leg.lateral;
  double vz2 = ryz2 - d * d;
  if (vz2 < 0.0) {
    vz2 = 0.0;
    out.reachable = false;
  }
  const double vz = -std::sqrt(vz2);  // the foot hangs below the hip: the default branch
  const double phi = std::atan2(r.z(), r.y()) - std::atan2(vz, d);
  out.q[0] = nearestTo(phi / leg.s_haa, leg.q_default[0]);

  // HFE, KFE: a planar two-link chain in the HAA-rotated sagittal plane, relative to the HFE axis.
  const Vec2 w(r.x() - leg.r01.x(), vz - leg.r01.z());
  const double L1 = leg.l1.norm(), L2 = leg.l2.norm();
  double c = (w.squaredNorm() - L1 * L1 - L2 * L2) / (2.0 * L1 * L2);
  if (c > 1.0 || c < -1.0) {
    c = std::clamp(c, -1.0, 1.0);
    out.reachable = false;
  }
  const double gamma = leg.knee_sign * std::acos(c);
  const double b2 = gamma - sagittalAngle(leg.l2) + sagittalAngle(leg.l1);
  const Vec2 knee_to_foot = leg.l1 + rotSagittal(leg.l2, b2);
  const double b1 = sagittalAngle(w) - sagittalAngle(knee_to_foot);
  out.q[1] = nearestTo(b1 / leg.s_hfe, leg.q_default[1]);
  out.q[2] = nearestTo(b2 / leg.s_kfe, leg.q_default[2]);
  return out;
}

Vec3 QuadrupedKinematics::legGravityTorque(int leg_index, const Vec3& q_leg, const Vec3& g_B,
                                           double g) const {
  const Leg& leg = legs_[leg_index];
  std::array<Iso3, 3> T;
  chain(leg, q_leg, &T);
  Vec3 tau = Vec3::Zero();
  for (int k = 0; k < 3; ++k) {
    const Vec3 c = T[k] * leg.com[k];
    const Vec3 f = leg.mass[k] * g * g_B;
    for (int i = 0; i <= k; ++i) {
      const Vec3 a = T[i].linear() * leg.axis_J[i];
      tau[i] += a.dot((c - T[i].translation()).cross(f));
    }
  }
  return tau;
}

Vec3 QuadrupedKinematics::centerOfMass(const VecX& q_policy) const {
  std::vector<Iso3> T(bodies_.size(), Iso3::Identity());
  Vec3 sum = bodies_.empty() ? Vec3::Zero() : Vec3(bodies_[0].mass * bodies_[0].com);
  for (std::size_t b = 1; b < bodies_.size(); ++b) {
    const BodyRec& r = bodies_[b];
    const double q = r.joint >= 0 ? q_policy[r.joint] : 0.0;
    T[b] = T[r.parent] * r.T_PJ * jointMotion(r.axis_J, q);
    sum += r.mass * (T[b] * r.com);
  }
  return total_mass_ > 0 ? Vec3(sum / total_mass_) : Vec3::Zero();
}

double QuadrupedKinematics::meanLegLength() const {
  double sum = 0.0;
  for (int i = 0; i < numLegs(); ++i) sum += legLength(i);
  return numLegs() > 0 ? sum / numLegs() : 0.0;
}

}  // namespace gecco::robot
