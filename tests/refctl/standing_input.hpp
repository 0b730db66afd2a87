#pragma once
// ANYmal's leg kinematics for the controller tests, and a contact-trot observation of a robot
// standing still in its default pose, every foot on the ground at its target (the tests edit
// targets and flags from there).
#include "episode.hpp"
#include "gecco/policy/reference/contact_trot.hpp"
#include "gecco/policy/reference/leg_kinematics.hpp"

namespace refctl_test {

/// ANYmal C's leg kinematics, built once.
inline const gecco::policy::reference::QuadrupedKinematics& anymalKinematics() {
  static const gecco::policy::reference::QuadrupedKinematics k(anymal());
  return k;
}

inline gecco::policy::reference::ContactTrotInput standingInput(const gecco::policy::reference::QuadrupedKinematics& kin) {
  gecco::policy::reference::ContactTrotInput in;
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
