#include <gtest/gtest.h>

#include <set>

#include "gecco/core/error.hpp"
#include "gecco/plan/gait.hpp"

using namespace gecco;
using namespace gecco::plan;

namespace {
// Feet named by leg, as sets, so the test does not depend on the order inside a phase.
std::vector<std::set<std::string>> named(const std::vector<std::vector<int>>& phases,
                                         const std::vector<std::string>& names) {
  std::vector<std::set<std::string>> out;
  for (const auto& ph : phases) {
    std::set<std::string> s;
    for (int i : ph) s.insert(names[static_cast<std::size_t>(i)].substr(0, 2));
    out.push_back(s);
  }
  return out;
}
}  // namespace

TEST(Gait, SkeletonsMoveTheRightLegs) {
  using S = std::vector<std::set<std::string>>;
  const auto names = defaultFootNames();
  EXPECT_EQ(named(gaitPhases(Gait::Trot, names), names), (S{{"LF", "RH"}, {"RF", "LH"}}));
  EXPECT_EQ(named(gaitPhases(Gait::Pace, names), names), (S{{"LF", "LH"}, {"RF", "RH"}}));
  EXPECT_EQ(named(gaitPhases(Gait::Bound, names), names), (S{{"LF", "RF"}, {"LH", "RH"}}));
  EXPECT_EQ(named(gaitPhases(Gait::Pronk, names), names), (S{{"LF", "LH", "RF", "RH"}}));
  EXPECT_EQ(named(gaitPhases(Gait::SingleStep, names), names), (S{{"LH"}, {"LF"}, {"RH"}, {"RF"}}));
  // Another foot order gives the same legs.
  const std::vector<std::string> other = {"RH_FOOT", "LF_FOOT", "LH_FOOT", "RF_FOOT"};
  EXPECT_EQ(named(gaitPhases(Gait::Trot, other), other), (S{{"LF", "RH"}, {"RF", "LH"}}));
  // robot.yaml order: LF=0, LH=1, RF=2, RH=3.
  EXPECT_EQ(gaitPhases(Gait::Trot, names), (std::vector<std::vector<int>>{{0, 3}, {2, 1}}));
}

TEST(Gait, NamesAndBadInput) {
  for (Gait g : allGaits()) EXPECT_EQ(gaitFromName(gaitName(g)), g);
  EXPECT_EQ(gaitFromName("crawl"), Gait::SingleStep);
  EXPECT_THROW(gaitFromName("gallop"), Error);
  EXPECT_THROW(gaitPhases(Gait::Trot, {"LF_FOOT", "LH_FOOT", "RF_FOOT"}), Error);
  EXPECT_THROW(gaitPhases(Gait::Trot, {"LF_FOOT", "LF_FOOT", "RF_FOOT", "RH_FOOT"}), Error);
  EXPECT_THROW(footRole("foot1"), Error);
  EXPECT_THROW(footRole("LL_foot"), Error);
}

TEST(Gait, UnitreeFootNamesGiveTheirLegs) {
  // Front/rear first, then left/right: the Go2's robot.yaml order FL, FR, RL, RR.
  const std::vector<std::string> go2{"FL_foot", "FR_foot", "RL_foot", "RR_foot"};
  const FootRole fl = footRole("FL_foot"), fr = footRole("FR_foot"), rl = footRole("RL_foot"), rr = footRole("RR_foot");
  EXPECT_TRUE(fl.fore && fl.left);
  EXPECT_TRUE(fr.fore && !fr.left);
  EXPECT_TRUE(!rl.fore && rl.left);
  EXPECT_TRUE(!rr.fore && !rr.left);
  // A trot moves FL with RR, then FR with RL.
  EXPECT_EQ(gaitPhases(Gait::Trot, go2), (std::vector<std::vector<int>>{{0, 3}, {1, 2}}));
  // ANYmal's names keep their reading (RF is right fore, not rear-something).
  EXPECT_TRUE(footRole("RF_FOOT").fore && !footRole("RF_FOOT").left);
  EXPECT_TRUE(!footRole("RH_FOOT").fore && !footRole("RH_FOOT").left);
}

TEST(Gait, LayoutGeometry) {
  for (Gait g : allGaits()) {
    SCOPED_TRACE(gaitName(g));
    GaitLayout L;
    L.gait = g;
    L.step_length = 0.2;
    L.distance = 1.0;  // 5 cycles
    L.start_W = Vec3(1.0, 2.0, 0.5);
    const ContactPlan p = layoutGait(L);
    const std::size_t per_cycle = gaitPhases(g, L.foot_names).size();
    ASSERT_EQ(p.stages.size(), 1 + 5 * per_cycle);
    // Stage 0: the square stance, 0.2 m wide, 0.9054 m long, targets 0.03 m above the ground.
    const auto& s0 = p.stages.front().feet;
    EXPECT_NEAR(s0[0].center_W.x(), 1.0 + 0.4527, 1e-12);  // LF
    EXPECT_NEAR(s0[0].center_W.y(), 2.1, 1e-12);
    EXPECT_NEAR(s0[1].center_W.x(), 1.0 - 0.4527, 1e-12);  // LH
    EXPECT_NEAR(s0[2].center_W.y(), 1.9, 1e-12);           // RF
    EXPECT_NEAR(s0[3].center_W.z(), 0.53, 1e-12);
    EXPECT_EQ(p.stages[0].feet[0].duration, L.initial_duration);
    EXPECT_EQ(p.stages[1].feet[0].duration, L.duration);
    // After the last cycle every foot has moved 5 steps of 0.2 m; the base is 1 m on.
    const auto& last = p.stages.back();
    for (std::size_t i = 0; i < 4; ++i)
      EXPECT_NEAR(last.feet[i].center_W.x() - s0[i].center_W.x(), 1.0, 1e-12);
    EXPECT_NEAR(last.base->p_W.x(), 2.0, 1e-12);
    EXPECT_NEAR(last.base->p_W.z(), 1.05, 1e-12);
    // Between consecutive stages exactly the feet of that phase move, each by one step.
    for (std::size_t s = 1; s < p.stages.size(); ++s) {
      const auto ph = gaitPhases(g, L.foot_names)[(s - 1) % per_cycle];
      for (std::size_t i = 0; i < 4; ++i) {
        const bool moves = std::find(ph.begin(), ph.end(), static_cast<int>(i)) != ph.end();
        const double dx = p.stages[s].feet[i].center_W.x() - p.stages[s - 1].feet[i].center_W.x();
        EXPECT_NEAR(dx, moves ? 0.2 : 0.0, 1e-12);
      }
    }
  }
}

TEST(Gait, LayoutFollowsHeadingAndDirection) {
  GaitLayout L;
  L.gait = Gait::Pronk;
  L.step_length = 0.1;
  L.distance = 0.3;
  L.heading = M_PI / 2;  // walking along +y
  L.direction = -1.0;    // backwards: towards -y
  const ContactPlan p = layoutGait(L);
  ASSERT_EQ(p.stages.size(), 4u);
  // LF sits at +x forward in the base = +y in the world, left = -x.
  EXPECT_NEAR(p.stages[0].feet[0].center_W.y(), 0.4527, 1e-12);
  EXPECT_NEAR(p.stages[0].feet[0].center_W.x(), -0.1, 1e-12);
  EXPECT_NEAR(p.stages[3].feet[0].center_W.y(), 0.4527 - 0.3, 1e-12);
  EXPECT_NEAR(p.stages[3].base->p_W.y(), -0.3, 1e-12);
  EXPECT_NEAR(p.stages[3].base->yaw, M_PI / 2, 1e-15);
}
