#pragma once
// The trot core both reference controllers (contact_ref, velocity_ref) are built on: the decoded
// observation they read, their parameter tables, the gravity-aligned frame, swing trajectories, the
// stance drive, the vertical force split over the stance feet and the joint-target assembly (IK +
// feedforward), and TrotCore, the per-environment state and stages the two trots share.
//
// Frames: B the base frame (x forward, y left, z up), H its gravity-aligned companion (same
// heading, z up, origin at the base). Units SI, angles in rad. Joint vectors in the robot's policy
// order; feet in robot.yaml order.
#include <string>
#include <vector>

#include "gecco/core/config.hpp"
#include "gecco/core/types.hpp"
#include "gecco/plan/velocity_command.hpp"
#include "gecco/robot/leg_kinematics.hpp"

namespace gecco::policy::reference {

using robot::QuadrupedKinematics;

/// One environment's observation at a policy step, decoded back to raw values (the terms a layout
/// lacks stay zero; each controller's factory requires the terms it reads).
struct ReferenceInput {
  Vec3 v_B = Vec3::Zero();                 ///< base linear velocity, B, m/s
  Vec3 w_B = Vec3::Zero();                 ///< base angular velocity, B, rad/s
  Vec3 g_B = Vec3(0, 0, -1);               ///< projected gravity (unit), B
  std::vector<bool> contact;               ///< foot touches the ground
  std::vector<Vec3> foot_B;                ///< contact-sphere centres, B, m
  std::vector<Vec3> error_B;               ///< contact target centre minus foot, B, m
  std::vector<bool> satisfied;             ///< contact command satisfied
  plan::VelocityCommand command;           ///< velocity command (velocity layouts)
  VecX q, qd;                              ///< joint positions (absolute) and velocities, rad, rad/s
};

/// How a controller runs: its period and the world's gravity (the episode's and world's settings).
struct ControlTiming {
  double dt = 0.0;       ///< s per policy step
  double gravity = 0.0;  ///< m/s^2
};

/// One row of a controller's parameter table: the policy file key, the field it sets, its
/// inclusive range and unit, and whether it is a size of the robot (`length`: the power of the
/// robot's scale its unit carries, 1 for m, 2 for m^2; its default is the design robot's, scaled by
/// legScale to that power). Each parameter is written once, here; defaults are the fields'.
template <class P>
struct Param {
  const char* key;
  double P::*field;
  double lo, hi;
  const char* unit;
  int length = 0;
};

/// The leg the controllers' sizes (clearances, reaches, caps) were chosen on: ANYmal C's, thigh +
/// shank in the leg's sagittal plane, hip to knee to the foot-sphere centre (0.285 m + |(0.08795,
/// 0.31547)| m), to 0.1 mm. The suites scale their courses by the same ratio (docs/go2.md).
constexpr double kDesignLegLength = 0.6125;
/// This robot's sizes over the design's: its mean leg length (QuadrupedKinematics::meanLegLength)
/// to 0.1 mm, over kDesignLegLength. ANYmal C's is exactly 1, so its sizes are the design's to the bit.
double legScale(const QuadrupedKinematics& kin);
/// `p` with every size row of `table` times `scale` to its power (angles, times, speeds and gains
/// as they are: the suites keep the paper's speed and times on every robot too).
template <class P>
P scaleLengths(P p, const std::vector<Param<P>>& table, double scale) {
  for (const Param<P>& t : table)
    for (int k = 0; k < t.length; ++k) p.*t.field *= scale;
  return p;
}
/// Reads `node` (a policy file's `params:`) through `table` into `p`: unknown keys, wrong types and
/// out-of-range values are ConfigErrors naming the file, line and key.
template <class P>
P readParams(const ConfigNode& node, const std::vector<Param<P>>& table, P p) {
  std::vector<std::string> keys;
  for (const Param<P>& t : table) keys.emplace_back(t.key);
  node.allowKeys(keys);
  for (const Param<P>& t : table) p.*t.field = node.getDouble(t.key, p.*t.field, t.lo, t.hi);
  return p;
}

/// Rotation from the base frame B to its gravity-aligned companion H: same heading as B, z up.
/// `g_B` is the unit gravity direction in B (projected gravity). Built as the smallest rotation
/// taking B's "up" (-g_B) to z, which keeps H's heading that of B for any roll and pitch.
Mat3 horizontalFromBase(const Vec3& g_B);

/// A foot's swing from lift-off to a target in a frame that moves with the base but is re-anchored
/// on the target each step: position = target + (1 - b(s)) * d0 + height profile, with
/// d0 = lift-off minus target at lift-off. The apex is `clearance` above the higher of the two
/// ends, so a step up clears the edge before moving forward and a step down leaves the edge first.
/// Share of a swing by which swingOffset has finished the horizontal travel (it travels between
/// 0.15 and 0.85 of the swing); the rest is the descent onto the target.
constexpr double kSwingTravelEnd = 0.85;
struct SwingProfile {
  Vec3 d0 = Vec3::Zero();   ///< lift-off minus target (H frame) at lift-off
  double apex = 0.1;        ///< apex height above the target, m (>= 0)
  double duration = 0.4;    ///< s
  /// Share of the swing by which the horizontal travel ends. Below kSwingTravelEnd the foot also
  /// stays at its apex until then and only descends after it (a step down: the foot is past the
  /// edge before it comes down, instead of lagging onto the nosing during the descent).
  double travel_end = kSwingTravelEnd;
  /// Sideways offset (H frame y, m) the path bulges out by, sin(pi s / travel_end) until the
  /// horizontal travel ends: zero at lift-off, gone before the foot comes down onto the target.
  double bulge_y = 0.0;
};
/// Offset from the target (H frame) at normalised time s in [0, 1].
Vec3 swingOffset(const SwingProfile& p, double s);
/// The apex for lifting off `dz_liftoff` above the target (positive: stepping down).
double swingApex(double dz_liftoff, double clearance);

/// Vertical forces on the stance feet (H frame positions `p`) that carry `weight` newtons with the
/// smallest sum of squares, their moment about the centre of mass `com` balanced: sum (p.x - com.x)
/// f = lever.x and sum (p.y - com.y) f = lever.y (zero unless another force's moment is to be
/// taken); negative results are clipped to 0 and the rest rescaled. Empty input: empty result.
std::vector<double> distributeWeight(const std::vector<Vec3>& p, const Vec3& com, double weight,
                                     const Vec2& lever = Vec2::Zero());

/// Where to put the base so that every leg reaches its foothold: the legs' hips (HFE origins, base
/// frame) and footholds (gravity-aligned frame H, relative to the base), searched over pitch and a
/// fore-aft shift (grid) with the height solved per pose (Gauss-Newton) for the smallest sum of
/// squared differences between each hip-foothold distance and the leg's nominal length, plus
/// `pitch_weight` (pitch - pitch_ref)^2 and `shift_weight` shift^2. Feet order as the hips.
struct ReachQuery {
  std::vector<Vec3> hips_B;
  std::vector<double> nominal;   ///< m, each leg's hip-foot distance in the default pose
  std::vector<Vec3> feet_H;
  double max_pitch = 0.5;        ///< rad, searched in [-max_pitch_up, max_pitch], 0.025 steps
  double max_pitch_up = -1.0;    ///< rad, the nose-up end of that range (negative: max_pitch)
  double max_shift = 0.15;       ///< m, searched in [-max_shift, max_shift], 0.025 steps
  double pitch_ref = 0.0;        ///< rad
  double pitch_weight = 0.5;     ///< m^2 / rad^2
  double shift_weight = 0.02;    ///< m^2 / m^2
};
struct ReachPose {
  double pitch = 0.0;   ///< rad, nose down positive (as StanceDrive's pitch)
  double height = 0.0;  ///< m, base origin above its current place (H frame)
  double shift = 0.0;   ///< m, forward along the heading
  double cost = 0.0;
};
ReachPose reachPlacement(const ReachQuery& q);
/// A query with `kin`'s hips and default leg lengths, its footholds the default pose's feet
/// (base frame); the callers set the footholds, ranges and weights they search with.
ReachQuery defaultReachQuery(const QuadrupedKinematics& kin);

/// `v` scaled down to length `max` when it is longer (a zero vector and a shorter one as they are).
template <class Derived>
typename Derived::PlainObject clampNorm(const Eigen::MatrixBase<Derived>& v, double max) {
  using Plain = typename Derived::PlainObject;
  const Plain p = v;
  const double n = p.norm();
  return n > max && n > 0 ? Plain(p * (max / n)) : p;
}

/// Smooth step: 0 below 0, 1 above 1, 3x^2 - 2x^3 between.
double smoothstep(double x);

/// How stance feet carry the body (both trots): each stance foot is commanded where it would be,
/// seen from the base, if the base had moved `drive_time` along the reference motion and stood
/// `base_height` above the ground estimate, level (or at `pitch`); `pose_gain` scales that
/// correction, and the per-step translation and rotation are capped so that a large error never
/// asks the PD joints for a jump.
struct StanceDrive {
  double base_height = 0.52;     ///< base origin above the ground estimate, m
  double drive_time = 0.04;      ///< s
  double pose_gain = 1.5;
  double max_translation = 0.05; ///< m per step
  double max_rotation = 0.1;     ///< rad per step
};
/// Stance-foot commands (base frame) for the measured feet `pB` (base frame) under the reference
/// horizontal velocity `v_ref` and yaw rate `w_ref` (gravity-aligned frame H, R_HB from
/// horizontalFromBase), the ground height `ground` (H frame, relative to the base) and a desired
/// body pitch (rad, nose down positive). Only entries with stance[i] are written.
void stanceCommands(const StanceDrive& d, const Mat3& R_HB, const std::vector<Vec3>& pB, const Vec2& v_ref,
                    double w_ref, double ground, double pitch, const std::vector<bool>& stance,
                    std::vector<Vec3>* cmd);

/// Changes the targets `q_des` of the legs marked `held` so that the force each of those feet asks
/// of the ground stays inside a friction cone of coefficient `mu` and does not pull. The force is
/// what a PD of stiffness `stiffness` exerts at the start of the step, tau = stiffness (q_des - q),
/// with the leg's own weight carried (tau = -J^T f - gravity torque); near a straight leg the
/// force is taken by damped least squares. Without it a lightly loaded foot that the stance drive
/// pushes sideways slides, and on a stone or a tread it slides off the edge.
void limitToFriction(const QuadrupedKinematics& kin, const VecX& q, const Vec3& g_B, double gravity,
                     const std::vector<bool>& held, double mu, double stiffness, VecX* q_des);

/// Joint targets (policy order) for foot commands `cmd` (base frame): analytic IK, plus the
/// feedforward a PD of stiffness `ff_stiffness` needs (legs' own gravity and each stance foot's
/// share of the weight, J^T f / kp; 0 disables), clamped to the joint limits. `push_H` (N,
/// gravity-aligned frame) is a horizontal force the stance feet add, each in proportion to its
/// share of the weight, with the shares shifted to take its moment about the COM. `gravity` m/s^2.
VecX jointTargets(const QuadrupedKinematics& kin, const VecX& q, const Vec3& g_B, double gravity,
                  const std::vector<Vec3>& cmd, const std::vector<bool>& stance, double ff_stiffness,
                  const Vec2& push_H = Vec2::Zero());

/// What both trots share per environment: the clock, the measured feet, the velocity-error
/// integral, and the stance stage (drive, settle). Diagonal pairs: pair 0 = LF + RH, pair 1 = RF + LH.
class TrotCore {
 public:
  /// Feet measured from the joints (forward kinematics) in B and H, and the base's velocities in H.
  struct Sensed {
    Mat3 R_HB = Mat3::Identity();
    std::vector<Vec3> pB, p;   ///< feet, B and H
    Vec3 v_H = Vec3::Zero(), w_H = Vec3::Zero();
  };
  TrotCore(const QuadrupedKinematics& kin, ControlTiming timing);
  /// Both trots' stance drive at `base_height`: feet commanded 0.04 s ahead along the reference
  /// motion, gain 1.5, at most `max_translation` (the params' drive_max_translation) and 0.1 rad
  /// per step.
  static StanceDrive drive(double base_height, double max_translation) {
    return StanceDrive{base_height, 0.04, 1.5, max_translation, 0.1};
  }
  const QuadrupedKinematics& kinematics() const { return *kin_; }
  const ControlTiming& timing() const { return timing_; }
  /// Feet at the default pose, B.
  const std::vector<Vec3>& nominalFeet() const { return nominal_B_; }
  int pairOf(int leg) const { return kin_->isFront(leg) == kin_->isLeft(leg) ? 0 : 1; }
  const Vec3& integral() const { return integral_; }

  /// Stage: the feet and base velocities of `in` in B and H.
  Sensed sense(const ReferenceInput& in) const;

 protected:
  /// Advances the clock one step; true while the start's settle time has not passed.
  bool tick(double settle_time);
  /// Adds `rate` dt (e_v, e_w) to the velocity-error integral, each component capped at +-cap.
  void integrate(const Vec2& e_v, double e_w, double rate, double cap);
  /// Stage: stance feet commands (cmd, B) that carry the body along (v_ref, w_ref) at `ground` +
  /// drive.base_height, pitched `pitch`; while settling the stance feet hold the default pose.
  void carry(const StanceDrive& drive, const Sensed& s, const Vec2& v_ref, double w_ref, double ground,
             double pitch, const std::vector<bool>& stance, bool settling, std::vector<Vec3>* cmd) const;
  void resetCore();

  const QuadrupedKinematics* kin_;
  ControlTiming timing_;
  std::vector<Vec3> nominal_B_;
  int steps_ = 0;
  Vec3 integral_ = Vec3::Zero();  ///< (vx, vy, wz) error integral, m/s and rad/s
};

}  // namespace gecco::policy::reference
