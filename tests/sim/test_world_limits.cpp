// The World's URDF joint limits and self-collision, each against the same World with the option off:
// a base welded in the air, one joint driven hard past where it may go.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "gecco/robot/config.hpp"
#include "gecco/sim/world.hpp"

using namespace gecco;
using namespace gecco::sim;
namespace fs = std::filesystem;

namespace {

robot::Robot stiffAnymal() {
  robot::Robot r = robot::loadRobot(fs::path(GECCO_SOURCE_DIR) / "robots/anymal_c/robot.yaml");
  r.config.actuator.type = "pd";
  r.config.actuator.kp = 200.0;
  r.config.actuator.kd = 5.0;
  r.config.actuator.effort_limit = 80.0;
  return r;
}

int jointIndex(const robot::Robot& r, const std::string& joint) {
  for (std::size_t i = 0; i < r.config.joint_order.size(); ++i)
    if (r.config.joint_order[i] == joint) return static_cast<int>(i);
  return -1;
}

// Welded 1 m up, default pose, then `joint` commanded to `target` for 2 s: where it ends.
double drive(const robot::Robot& r, const WorldOptions& base_opt, const std::string& joint, double target) {
  WorldOptions opt = base_opt;
  opt.fixed_base = true;
  World w(r, opt);
  w.reset(Vec3(0, 0, 1.0), Quat::Identity(), r.config.default_joint_pos);
  VecX q_des = r.config.default_joint_pos;
  const int j = jointIndex(r, joint);
  q_des[j] = target;
  w.setJointTargets(q_des);
  for (int k = 0; k < 400; ++k) w.step();
  robot::RobotState s;
  w.readState(s);
  return s.q[j];
}

}  // namespace

// LF_HAA's URDF range is [-0.72, 0.49] rad; commanded to 1.2 rad (outward, clear of the body).
TEST(WorldJointLimits, TheUrdfUpperLimitHoldsAJointDrivenPastItAndNothingHoldsItWithoutLimits) {
  const robot::Robot r = stiffAnymal();
  WorldOptions on, off;
  off.joint_limits = false;
  const double limited = drive(r, on, "LF_HAA", 1.2);
  const double free = drive(r, off, "LF_HAA", 1.2);
  EXPECT_LT(limited, 0.49 + 0.01);
  EXPECT_GT(limited, 0.49 - 0.02);  // it does get there: the drive is strong enough
  EXPECT_GT(free, 0.49 + 0.3);
}

// LF_HAA swung 2.5 rad inward with the URDF limits off: the left fore leg sweeps under the base
// into the right one's space, which self-collision stops (at about -1.4 rad; the legs and the base
// are not parent and child) and nothing else does.
TEST(WorldSelfCollision, ALegSwungUnderTheBodyStopsOnlyWithSelfCollision) {
  const robot::Robot r = stiffAnymal();
  WorldOptions on, off;
  on.joint_limits = off.joint_limits = false;
  off.self_collision = false;
  const double target = r.config.default_joint_pos[jointIndex(r, "LF_HAA")] - 2.5;
  const double blocked = drive(r, on, "LF_HAA", target);
  const double through = drive(r, off, "LF_HAA", target);
  EXPECT_NEAR(through, target, 0.1);
  EXPECT_GT(blocked, target + 0.8) << "the leg went through the body";
}
