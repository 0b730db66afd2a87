#pragma once
// Leg kinematics of a quadruped with ANYmal's 3-joint legs (HAA, HFE, KFE), built from the robot
// model rather than from hard-coded lengths: every joint frame, axis and the foot point come from
// the merged URDF (RobotModel) and robot.yaml (feet, policy joint order, default pose).
//
// Frames: everything is in the base-link frame B (x forward, y left, z up). A leg's joint vector
// q_leg is (HAA, HFE, KFE) in radians; policy-order joint vectors are converted with legJoints /
// setLegJoints. The foot point is the contact-sphere centre (robot.yaml feet[i].frame + offset_F),
// the same point RobotState::FootState::p_B and the GeCCo observation use.
//
// The analytic inverse needs the structure ANYmal has at q = 0: the HAA axis parallel to base x
// and the HFE and KFE axes parallel to base y (the URDF's fixed rotations put them there). The
// constructor checks this and throws gecco::Error naming the leg if a model does not have it.
#include <array>
#include <string>
#include <vector>

#include "gecco/core/types.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/robot/model.hpp"

namespace gecco::robot {

struct LegIk {
  Vec3 q = Vec3::Zero();   ///< (HAA, HFE, KFE), rad
  bool reachable = true;   ///< false: the point was out of reach and q is the nearest clamp
};

class QuadrupedKinematics {
 public:
  /// Legs in robot.yaml `feet` order. Throws gecco::Error if a foot's chain to the base is not
  /// three revolute joints with the axes described above.
  QuadrupedKinematics(const RobotModel& model, const RobotConfig& config);
  explicit QuadrupedKinematics(const Robot& robot)
      : QuadrupedKinematics(robot.model, robot.config) {}

  int numLegs() const { return static_cast<int>(legs_.size()); }
  int numJoints() const { return num_joints_; }
  const std::string& footName(int leg) const { return legs_[leg].foot; }
  /// Policy-order indices of the leg's (HAA, HFE, KFE).
  const std::array<int, 3>& jointIndices(int leg) const { return legs_[leg].joint; }
  /// True for legs in front of the base origin at q = 0 (the default pose bends these knees the
  /// other way than the hind ones).
  bool isFront(int leg) const { return legs_[leg].o_haa.x() > 0.0; }
  bool isLeft(int leg) const { return legs_[leg].o_haa.y() > 0.0; }

  Vec3 legJoints(int leg, const VecX& q_policy) const;
  void setLegJoints(int leg, const Vec3& q_leg, VecX* q_policy) const;
  const VecX& defaultJointPos() const { return q_default_; }
  /// Joint position limits, policy order.
  const VecX& lowerLimits() const { return lower_; }
  const VecX& upperLimits() const { return upper_; }

  /// Foot point in the base frame (forward kinematics through the model's joint chain).
  Vec3 footPosition(int leg, const Vec3& q_leg) const;
  /// Poses in the base frame of the leg's three moving bodies (HAA, HFE, KFE bodies, each in its
  /// joint's frame), and their model body indices.
  std::array<Iso3, 3> linkPoses(int leg, const Vec3& q_leg) const;
  const std::array<int, 3>& linkBodies(int leg) const { return legs_[leg].body; }
  /// d footPosition / d q_leg (3x3), base frame.
  Mat3 footJacobian(int leg, const Vec3& q_leg) const;
  /// Analytic inverse: foot point in the base frame -> joints, on the knee branch of the default
  /// pose, each angle taken nearest to its default value. Unreachable points give the nearest
  /// configuration on that branch and reachable = false.
  LegIk inverse(int leg, const Vec3& p_B) const;

  /// Joint torques (HAA, HFE, KFE) that gravity exerts on the leg's own links, for a unit gravity
  /// direction g_B in the base frame (projected gravity) and the given magnitude. An actuator
  /// compensates them by adding their negative.
  Vec3 legGravityTorque(int leg, const Vec3& q_leg, const Vec3& g_B, double g) const;
  /// Centre of mass of the whole robot in the base frame, joints in policy order.
  Vec3 centerOfMass(const VecX& q_policy) const;
  double totalMass() const { return total_mass_; }
  /// Thigh + shank of leg `leg` in its sagittal plane: HFE origin to KFE origin plus KFE origin to
  /// the foot point, each in base-frame (x, z) at q = 0 (lateral offsets are not leg length).
  double legLength(int leg) const { return legs_[leg].l1.norm() + legs_[leg].l2.norm(); }
  /// The mean of legLength over the legs.
  double meanLegLength() const;

 private:
  struct Leg {
    std::string foot;
    std::array<int, 3> joint{};  ///< policy indices
    std::array<int, 3> body{};   ///< model body indices (HAA body first)
    std::array<Iso3, 3> T_PJ;    ///< each joint frame in its parent body frame
    std::array<Vec3, 3> axis_J;  ///< each axis in its joint frame
    Vec3 p_foot_K = Vec3::Zero();  ///< foot point in the KFE body frame
    std::array<double, 3> mass{};
    std::array<Vec3, 3> com{};   ///< link COMs in their body frames
    // Analytic-IK geometry at q = 0, base frame.
    Vec3 o_haa = Vec3::Zero();
    double s_haa = 1, s_hfe = 1, s_kfe = 1;  ///< axis signs along base x, y, y
    Vec3 r01 = Vec3::Zero();     ///< HAA origin -> HFE origin
    Vec2 l1 = Vec2::Zero(), l2 = Vec2::Zero();  ///< (x, z) of HFE->KFE and KFE->foot
    double lateral = 0;          ///< total y offset of the foot from the HAA axis plane, in the HAA frame
    int knee_sign = 1;           ///< sign of the knee angle gamma on the default branch
    Vec3 q_default = Vec3::Zero();
  };
  // Joint frames in the base frame after rotating joints 0..i (poses of the three moving bodies).
  void chain(const Leg& leg, const Vec3& q, std::array<Iso3, 3>* T_B) const;

  std::vector<Leg> legs_;
  int num_joints_ = 0;
  VecX q_default_, lower_, upper_;
  // Whole-body COM: per model body, its parent, joint frame, axis and policy joint index (-1 base).
  struct BodyRec {
    int parent = -1;
    int joint = -1;
    Iso3 T_PJ = Iso3::Identity();
    Vec3 axis_J = Vec3::UnitX();
    double mass = 0;
    Vec3 com = Vec3::Zero();
  };
  std::vector<BodyRec> bodies_;
  double total_mass_ = 0;
};

}  // namespace gecco::robot
