#include "gecco/policy/reference/trot_core.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace gecco::policy::reference {

Mat3 horizontalFromBase(const Vec3& g_B) {
  const Vec3 up = -g_B.normalized();
  return Quat::FromTwoVectors(up, Vec3::UnitZ()).toRotationMatrix();
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

double swingApex(double dz_liftoff, double clearance) {
  return std::max(dz_liftoff, 0.0) + clearance;
}

Vec3 swingOffset(const SwingProfile& p, double s) {
  s = std::clamp(s, 0.0, 1.0);
  // Rise over the first 35 %, travel between 15 % and 85 %, descend over the last 35 %: the foot
  // is near its apex before it moves far, and it comes down nearly vertically onto the target.
  const double te = p.travel_end;
  const double b = smoothstep((s - 0.15) / (te - 0.15));
  const double z0 = p.d0.z();
  double z;
  if (s < 0.5)
    z = z0 + (p.apex - z0) * smoothstep(s / 0.35);
  else if (te >= kSwingTravelEnd)
    z = p.apex * (1.0 - smoothstep((s - 0.65) / 0.35));
  else if (s < te)
    z = p.apex;
  else
    z = p.apex * (1.0 - smoothstep((s - te) / (1.0 - te)));
  Vec3 off = (1.0 - b) * p.d0;
  off.z() = z;
  off.y() += p.bulge_y * std::sin(M_PI * std::min(1.0, s / te));
  return off;
}

ReachPose reachPlacement(const ReachQuery& q) {
  const std::size_t n = q.feet_H.size();
  ReachPose best;
  best.cost = 1e18;
  constexpr double kStep = 0.025;
  std::vector<Vec3> h(n);
  const int nshift = static_cast<int>(std::floor(q.max_shift / kStep + 1e-9));
  const int npitch = static_cast<int>(std::floor(q.max_pitch / kStep + 1e-9));
  const int npitch_up = static_cast<int>(std::floor((q.max_pitch_up < 0 ? q.max_pitch : q.max_pitch_up) / kStep + 1e-9));
  for (int a = -nshift; a <= nshift; ++a) {
    const double shift = a * kStep;
    for (int b = -npitch_up; b <= npitch; ++b) {
      const double pitch = b * kStep;
      const Mat3 Ry = Eigen::AngleAxisd(pitch, Vec3::UnitY()).toRotationMatrix();
      double dz = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        h[i] = Ry * q.hips_B[i] + Vec3(shift, 0, 0);
        dz += q.feet_H[i].z() - h[i].z() + q.nominal[i];
      }
      dz /= std::max<std::size_t>(n, 1);
      double cost = 0.0;
      // A few Gauss-Newton steps on the height: the residuals are nearly linear in it.
      for (int it = 0; it < 12; ++it) {
        double g = 0.0, H = 0.0;
        cost = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
          const Vec3 d = h[i] + Vec3(0, 0, dz) - q.feet_H[i];
          const double len = std::max(d.norm(), 1e-6);
          const double r = len - q.nominal[i], dr = d.z() / len;
          cost += r * r;
          g += r * dr;
          H += dr * dr;
        }
        if (H < 1e-9) break;
        const double step = g / H;
        dz -= step;
        if (std::abs(step) < 1e-7) break;
      }
      cost += q.pitch_weight * (pitch - q.pitch_ref) * (pitch - q.pitch_ref) + q.shift_weight * shift * shift;
      if (cost < best.cost) best = ReachPose{pitch, dz, shift, cost};
    }
  }
  return best;
}

double legScale(const QuadrupedKinematics& kin) {
  // To 0.1 mm: the URDFs' digits, and a ratio of exactly 1 on the design robot, whose kinematics
  // give 0.6125000x m through the frame transforms.
  return std::round(kin.meanLegLength() * 1e4) / 1e4 / kDesignLegLength;
}

ReachQuery defaultReachQuery(const QuadrupedKinematics& kin) {
  ReachQuery q;
  for (int i = 0; i < kin.numLegs(); ++i) {
    const Vec3 leg = kin.legJoints(i, kin.defaultJointPos());
    q.hips_B.push_back(kin.linkPoses(i, leg)[1].translation());
    q.feet_H.push_back(kin.footPosition(i, leg));
    q.nominal.push_back((q.feet_H.back() - q.hips_B.back()).norm());
  }
  return q;
}

std::vector<double> distributeWeight(const std::vector<Vec3>& p, const Vec3& com, double weight, const Vec2& lever) {
  const int n = static_cast<int>(p.size());
  std::vector<double> f(n, 0.0);
  if (n == 0) return f;
  if (n == 1) {
    f[0] = weight;
    return f;
  }
  // Least-norm f with A f = b: total force, and the asked moment (zero by default) about the COM
  // around x and y.
  Eigen::MatrixXd A(3, n);
  for (int i = 0; i < n; ++i) {
    A(0, i) = 1.0;
    A(1, i) = p[i].x() - com.x();
    A(2, i) = p[i].y() - com.y();
  }
  const Eigen::Vector3d b(weight, lever.x(), lever.y());
  const Eigen::MatrixXd AAt = A * A.transpose() + 1e-9 * Eigen::Matrix3d::Identity();
  const Eigen::VectorXd sol = A.transpose() * AAt.ldlt().solve(b);
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    f[i] = std::max(sol[i], 0.0);
    sum += f[i];
  }
  if (sum <= 1e-9) {
    std::fill(f.begin(), f.end(), weight / n);
  } else {
    for (double& v : f) v *= weight / sum;
  }
  return f;
}

void stanceCommands(const StanceDrive& d, const Mat3& R_HB, const std::vector<Vec3>& pB, const Vec2& v_ref,
                    double w_ref, double ground, double pitch, const std::vector<bool>& stance,
                    std::vector<Vec3>* cmd) {
  const Mat3 R_des = Eigen::AngleAxisd(w_ref * d.drive_time, Vec3::UnitZ()).toRotationMatrix() *
                     Eigen::AngleAxisd(pitch, Vec3::UnitY()).toRotationMatrix();
  Eigen::AngleAxisd err(R_des * R_HB.transpose());
  if (err.angle() > d.max_rotation) err.angle() = d.max_rotation;
  const Mat3 R_target = err.toRotationMatrix() * R_HB;
  Vec3 delta(v_ref.x() * d.drive_time, v_ref.y() * d.drive_time, ground + d.base_height);
  delta = clampNorm(delta, d.max_translation);
  for (std::size_t i = 0; i < pB.size(); ++i) {
    if (!stance[i]) continue;
    const Vec3 at_target = R_target.transpose() * (R_HB * pB[i] - delta);
    (*cmd)[i] = pB[i] + d.pose_gain * (at_target - pB[i]);
  }
}

void limitToFriction(const QuadrupedKinematics& kin, const VecX& q, const Vec3& g_B, double gravity,
                     const std::vector<bool>& held, double mu, double stiffness, VecX* q_des) {
  // 5 cm of damping: below a singular value of J (a nearly straight leg) the force along the leg
  // is not resolved from the torques; the cone test then sees the sideways part only.
  constexpr double kDamping = 0.05;
  const Mat3 R_HB = horizontalFromBase(g_B);
  for (int i = 0; i < kin.numLegs(); ++i) {
    if (!held[i]) continue;
    const Vec3 q_meas = kin.legJoints(i, q);
    const Mat3 J = kin.footJacobian(i, q_meas);
    const Vec3 tau_g = kin.legGravityTorque(i, q_meas, g_B, gravity);
    // Torques from the PD minus what the leg's own weight takes: what the ground pushes against.
    const Vec3 tau = stiffness * (kin.legJoints(i, *q_des) - q_meas) + tau_g;
    const Mat3 JJt = J * J.transpose() + kDamping * kDamping * Mat3::Identity();
    const Vec3 f = R_HB * (-JJt.ldlt().solve(J * tau));  // ground on foot, H frame
    Vec3 g = f;
    g.z() = std::max(g.z(), 0.0);
    const double side = g.head<2>().norm(), cap = mu * g.z();
    if (side > cap) g.head<2>() *= cap / side;
    if ((g - f).squaredNorm() < 1e-12) continue;
    const Vec3 tau_new = tau - J.transpose() * (R_HB.transpose() * (g - f));
    kin.setLegJoints(i, q_meas + (tau_new - tau_g) / stiffness, q_des);
  }
}

VecX jointTargets(const QuadrupedKinematics& kin, const VecX& q, const Vec3& g_B, double gravity,
                  const std::vector<Vec3>& cmd, const std::vector<bool>& stance, double ff_stiffness,
                  const Vec2& push_H) {
  const int n = kin.numLegs();
  const Mat3 R_HB = horizontalFromBase(g_B);
  std::vector<Vec3> support_p;
  std::vector<int> support;
  for (int i = 0; i < n; ++i)
    if (stance[i]) {
      support.push_back(i);
      support_p.push_back(R_HB * kin.footPosition(i, kin.legJoints(i, q)));
    }
  const Vec3 com_H = R_HB * kin.centerOfMass(q);
  // The push acts at the feet, below the COM, so it also turns the body; the vertical shares take
  // the opposite moment: sum dx f = -h Fx and sum dy f = -h Fy, h the COM's height above the feet.
  double h = 0.0;
  for (const Vec3& sp : support_p) h += com_H.z() - sp.z();
  if (!support_p.empty()) h /= static_cast<double>(support_p.size());
  const double weight = kin.totalMass() * gravity;
  const std::vector<double> f = distributeWeight(support_p, com_H, weight, -h * push_H);
  std::vector<double> force(n, 0.0);
  for (std::size_t k = 0; k < support.size(); ++k) force[support[k]] = f[k];
  const Vec3 up_B = -g_B.normalized();
  const Vec3 push_B = R_HB.transpose() * Vec3(push_H.x(), push_H.y(), 0.0);
  VecX q_des = q;
  for (int i = 0; i < n; ++i) {
    const Vec3 q_meas = kin.legJoints(i, q);
    Vec3 q_leg = kin.inverse(i, cmd[i]).q;
    if (ff_stiffness > 0) {
      Vec3 tau = -kin.legGravityTorque(i, q_meas, g_B, gravity);
      if (force[i] > 0) {
        // Each stance foot pushes its share of the horizontal force, in proportion to its load.
        tau -= kin.footJacobian(i, q_meas).transpose() * (force[i] * up_B + push_B * (force[i] / weight));
      }
      q_leg += tau / ff_stiffness;
    }
    kin.setLegJoints(i, q_leg, &q_des);
  }
  for (int j = 0; j < q_des.size(); ++j) q_des[j] = std::clamp(q_des[j], kin.lowerLimits()[j], kin.upperLimits()[j]);
  return q_des;
}

TrotCore::TrotCore(const QuadrupedKinematics& kin, ControlTiming timing) : kin_(&kin), timing_(timing) {
  for (int i = 0; i < kin.numLegs(); ++i)
    nominal_B_.push_back(kin.footPosition(i, kin.legJoints(i, kin.defaultJointPos())));
}

void TrotCore::resetCore() {
  steps_ = 0;
  integral_.setZero();
}

bool TrotCore::tick(double settle_time) {
  const double t_now = steps_ * timing_.dt;
  ++steps_;
  return t_now < settle_time;
}

TrotCore::Sensed TrotCore::sense(const ReferenceInput& in) const {
  const int n = kin_->numLegs();
  Sensed s;
  s.R_HB = horizontalFromBase(in.g_B);
  s.pB.resize(n);
  s.p.resize(n);
  for (int i = 0; i < n; ++i) {
    s.pB[i] = kin_->footPosition(i, kin_->legJoints(i, in.q));
    s.p[i] = s.R_HB * s.pB[i];
  }
  s.v_H = s.R_HB * in.v_B;
  s.w_H = s.R_HB * in.w_B;
  return s;
}

void TrotCore::integrate(const Vec2& e_v, double e_w, double rate, double cap) {
  integral_.head<2>() += rate * timing_.dt * e_v;
  integral_.z() += rate * timing_.dt * e_w;
  for (int k = 0; k < 3; ++k) integral_[k] = std::clamp(integral_[k], -cap, cap);
}

void TrotCore::carry(const StanceDrive& drive, const Sensed& s, const Vec2& v_ref, double w_ref, double ground,
                     double pitch, const std::vector<bool>& stance, bool settling, std::vector<Vec3>* cmd) const {
  stanceCommands(drive, s.R_HB, s.pB, v_ref, w_ref, ground, pitch, stance, cmd);
  if (settling)
    for (std::size_t i = 0; i < stance.size(); ++i)
      if (stance[i]) (*cmd)[i] = nominal_B_[i];
}

}  // namespace gecco::policy::reference
