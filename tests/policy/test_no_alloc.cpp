// The observation builder and the action map run every policy step for every environment: they
// must not allocate. Counted by interposing malloc, calloc and realloc for this test binary (glibc):
// operator new lands in malloc too, and Eigen's dynamic matrices call malloc directly, so counting
// operator new alone would miss a temporary VecX.
#include <gtest/gtest.h>

#include <vector>

#include "gecco/policy/action_map.hpp"
#include "gecco/policy/observation.hpp"
#include "policy_test_support.hpp"
#include "support/alloc_counter.hpp"

using gecco::testing::allocationsDuring;

namespace gp = gecco::policy;
using namespace gecco;

TEST(NoAllocation, BuildingObservationsAndMappingActionsDoesNotAllocate) {
  GECCO_REQUIRE_ALLOCATION_COUNTING();
  const auto robot = gp::testing::anymalConfig();
  gp::ObservationBuilder rough(
      gp::loadObservationLayout(gp::testing::sourceFile("policies/layouts/isaaclab_velocity_rough_235.yaml")),
      robot, {0, 4, 8, 2, 6, 10, 1, 5, 9, 3, 7, 11});
  gp::ObservationBuilder gecco77(
      gp::loadObservationLayout(gp::testing::sourceFile("policies/layouts/gecco_actor_77.yaml")), robot);
  robot::RobotState s;
  s.p_WB = Vec3(0.3, 0.2, 0.55);
  s.q_WB = quatFromYaw(0.4);
  s.q = robot.default_joint_pos;
  s.qd = VecX::Zero(12);
  s.feet.resize(4);
  plan::TrackerOutput tr;
  tr.error_B.assign(4, Vec3(0.1, 0, 0));
  tr.satisfied.assign(4, true);
  plan::VelocityCommand cmd{1, 0, 0};
  VecX last = VecX::Constant(12, 0.1), q_des(12);
  gp::FlatGroundScanner ground;
  gp::ObservationContext ctx;
  ctx.state = &s;
  ctx.tracker = &tr;
  ctx.velocity_command = &cmd;
  ctx.last_action = &last;
  ctx.height_scanner = &ground;
  MatX o235(8, 235), o77(8, 77);
  gp::ActionMap am(VecX::Constant(12, 0.5), robot.default_joint_pos, {0, 4, 8, 2, 6, 10, 1, 5, 9, 3, 7, 11});

  EXPECT_EQ(allocationsDuring([&] {
              for (int r = 0; r < 8; ++r) {
                rough.build(ctx, o235, r);
                gecco77.build(ctx, o77, r);
                am.apply(last, q_des);
              }
            }),
            0);
  // The counter does count: both an operator new and an Eigen heap matrix while counting are seen.
  std::vector<double>* v = nullptr;
  EXPECT_GE(allocationsDuring([&] { v = new std::vector<double>(3); }), 1);
  delete v;
  EXPECT_GE(allocationsDuring([&] {
              VecX tmp = VecX::Constant(64, 1.0);
              last[0] += tmp.sum() * 0.0;
            }),
            1);
  EXPECT_NEAR(o235(3, 48), 0.55 - 0.5, 1e-12);
}
