#pragma once
// RobotState: plain data read from the simulation once per policy step (or physics step).
// Everything a policy, a tracker or a termination needs, and nothing that refers back to the engine.
//
// Frames and order (monogram notation): p_WB = position of the base-link origin B in world W;
// q_WB = orientation of B in W, (w, x, y, z); *_B = expressed in the base frame.
// Joint vectors are in the robot's POLICY joint order (robot.yaml `joint_order`), never URDF order.
// Feet are in robot.yaml `feet` order.
#include <vector>

#include "gecco/core/types.hpp"

namespace gecco::robot {

struct FootState {
  Vec3 p_W = Vec3::Zero();    ///< contact-sphere centre, world frame
  Vec3 p_B = Vec3::Zero();    ///< contact-sphere centre relative to base origin, base frame
  Vec3 v_W = Vec3::Zero();    ///< velocity of the contact-sphere centre, world frame
  bool contact = false;       ///< touching the terrain (normal force above the contact threshold)
  double normal_force = 0.0;  ///< summed normal force from the terrain on the foot (RobotConfig::foot_contact), N
  /// Summed normal force of the terrain on the rest of the foot's leg (its bodies up to the base,
  /// what normal_force counts left out): a shank on a nosing, a knee on the ground, N.
  double leg_force = 0.0;
};

struct RobotState {
  double time = 0.0;  ///< simulated time since the reset, s

  Vec3 p_WB = Vec3::Zero();                 ///< base-link origin (URDF frame, not Bullet's inertial frame)
  Quat q_WB = Quat::Identity();             ///< base-link orientation
  Vec3 p_WBcom = Vec3::Zero();              ///< base centre of mass, world
  Vec3 v_WBcom_B = Vec3::Zero();            ///< base COM linear velocity, base frame (IsaacLab's base_lin_vel)
  Vec3 w_WB_B = Vec3::Zero();               ///< base angular velocity, base frame (IsaacLab's base_ang_vel)
  Vec3 v_WBcom_W = Vec3::Zero();            ///< base COM linear velocity, world frame
  Vec3 w_WB_W = Vec3::Zero();               ///< base angular velocity, world frame
  Vec3 gravity_B = Vec3(0.0, 0.0, -1.0);    ///< unit gravity direction in the base frame

  VecX q;    ///< joint positions, policy order, rad
  VecX qd;   ///< joint velocities, policy order, rad/s
  VecX tau;  ///< joint torques applied during the last physics step, policy order, N m

  std::vector<FootState> feet;  ///< robot.yaml feet order

  /// Per moving body (RobotModel body index, base = 0): summed normal force of terrain contacts, N.
  std::vector<double> body_contact_force;
  /// Per moving body: lowest world z of the body's collision shapes' origins/centres (for the
  /// "no body below 0.1 m" acceptance), m.
  std::vector<double> body_min_z;
  /// True when a body listed in robot.yaml `termination_bodies` touches the terrain.
  bool terminating_contact = false;
};

}  // namespace gecco::robot
