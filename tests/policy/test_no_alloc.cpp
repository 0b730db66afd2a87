// The observation builder and the action map run every policy step for every environment: they
// must not allocate. Counted by replacing the global operator new for this test binary (counting
// only while a flag is set on the calling thread).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "gecco/policy/action_map.hpp"
#include "gecco/policy/observation.hpp"
#include "policy_test_support.hpp"

namespace {
thread_local bool g_counting = false;
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace gp = gecco::policy;
using namespace gecco;

TEST(NoAllocation, BuildingObservationsAndMappingActionsDoesNotAllocate) {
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

  g_allocations = 0;
  g_counting = true;
  for (int r = 0; r < 8; ++r) {
    rough.build(ctx, o235, r);
    gecco77.build(ctx, o77, r);
    am.apply(last, q_des);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  // The counter does count: a vector allocation while counting is seen.
  g_counting = true;
  std::vector<double>* v = new std::vector<double>(3);
  g_counting = false;
  delete v;
  EXPECT_GE(g_allocations.load(), 1);
  EXPECT_NEAR(o235(3, 48), 0.55 - 0.5, 1e-12);
}
