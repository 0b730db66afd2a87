#pragma once
// ANYmal's leg kinematics for the controller tests, and a contact_ref observation of a robot
// standing still in its default pose, every foot on the ground at its target (the tests edit
// targets and flags from there).
#include "episode.hpp"
#include "gecco/policy/reference/trot_core.hpp"
#include "gecco/robot/leg_kinematics.hpp"

namespace refctl_test {

/// ANYmal C's leg kinematics, built once.
inline const gecco::robot::QuadrupedKinematics& anymalKinematics() {
  static const gecco::robot::QuadrupedKinematics k(anymal());
  return k;
}

inline gecco::policy::reference::ReferenceInput standingInput(const gecco::robot::QuadrupedKinematics& kin) {
  gecco::policy::reference::ReferenceInput in;
  const int n = kin.numLegs();
  in.q = kin.defaultJointPos();
  in.qd = gecco::VecX::Zero(in.q.size());
  in.contact.assign(n, true);
  in.satisfied.assign(n, true);
  in.error_B.assign(n, gecco::Vec3::Zero());
  for (int i = 0; i < n; ++i) in.foot_B.push_back(kin.footPosition(i, kin.legJoints(i, in.q)));
  return in;
}

}  // namespace refctl_test
