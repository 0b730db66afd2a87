// The per-physics-step paths must not allocate: they run 200 times per simulated second per robot.
// malloc is interposed in this test binary (glibc) to count heap allocations around the calls.
#include <gtest/gtest.h>

#include <filesystem>

#include "gecco/robot/config.hpp"
#include "gecco/sim/actuator.hpp"
#include "gecco/sim/world.hpp"
#include "support/alloc_counter.hpp"
#include "support/flat_world.hpp"
#include "support/shared_data.hpp"

using namespace gecco;
namespace fs = std::filesystem;
using gecco::testing::allocationsDuring;

TEST(NoAllocation, TheCountingHookSeesAnAllocation) {
  GECCO_REQUIRE_ALLOCATION_COUNTING();
  // Guards the guard: if malloc were not interposed the tests below could not fail.
  const long n = allocationsDuring([] {
    VecX v(1000);
    v.setZero();
    ASSERT_EQ(v.size(), 1000);
  });
  EXPECT_GE(n, 1);
}

TEST(NoAllocation, ActuatorComputeDoesNotAllocate) {
  GECCO_REQUIRE_SHARED();
  GECCO_REQUIRE_ALLOCATION_COUNTING();
  robot::ActuatorConfig cfg;
  cfg.network = fs::path(GECCO_SHARED_DIR) / "actuators/anydrive_v3_lstm/anydrive_v3_lstm.onnx";
  for (const char* type : {"pd", "dc_motor", "lstm"}) {
    cfg.type = type;
    auto a = sim::makeActuator(cfg, 12);
    VecX q_des = VecX::Constant(12, 0.3), q = VecX::Zero(12), qd = VecX::Constant(12, 0.5), tau(12);
    a->compute(q_des, q, qd, tau);
    EXPECT_EQ(allocationsDuring([&] {
                for (int k = 0; k < 100; ++k) a->compute(q_des, q, qd, tau);
              }),
              0)
        << type;
  }
}

TEST(NoAllocation, SteadyStateStepAndReadStateDoNotAllocate) {
  GECCO_REQUIRE_ALLOCATION_COUNTING();
  auto r = robot::loadRobot(fs::path(GECCO_SOURCE_DIR) / "robots/anymal_c/robot.yaml");
  sim::World w(r);
  w.addTerrain(test::flatGround(10.0));
  w.reset(Vec3(0, 0, r.config.spawn_height), Quat::Identity(), r.config.default_joint_pos);
  robot::RobotState s;
  for (int k = 0; k < 600; ++k) w.step();  // landed and standing: Bullet's arrays have grown
  w.readState(s);
  EXPECT_EQ(allocationsDuring([&] {
              for (int k = 0; k < 100; ++k) {
                w.step();
                w.readState(s);
              }
            }),
            0);
}
