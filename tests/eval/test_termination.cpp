#include <gtest/gtest.h>

#include <cmath>

#include "gecco/eval/termination.hpp"

using namespace gecco;
using namespace gecco::eval;

namespace {
robot::RobotState standing() {
  robot::RobotState s;
  s.p_WB = Vec3(1.0, 0.0, 0.5);
  s.q = VecX::Zero(12);
  s.qd = VecX::Zero(12);
  s.feet.resize(4);
  s.time = 3.0;
  return s;
}
}  // namespace

struct Case {
  const char* name;
  void (*mutate)(robot::RobotState&, TerminationInput&, TerminationConfig&);
  std::optional<Outcome> expected;
};

TEST(Termination, TableOfRules) {
  const Case cases[] = {
      {"walking on goes on", [](auto&, auto&, auto&) {}, std::nullopt},
      {"nan in joint velocity is invalid state", [](auto& s, auto&, auto&) { s.qd[3] = NAN; }, Outcome::InvalidState},
      {"nan in base position", [](auto& s, auto&, auto&) { s.p_WB.x() = NAN; }, Outcome::InvalidState},
      {"far off the course sideways", [](auto&, auto& in, auto&) { in.lateral = 2.5; }, Outcome::InvalidState},
      {"within course plus margin", [](auto&, auto& in, auto&) { in.lateral = 1.9; }, std::nullopt},
      {"tunnelled below the terrain", [](auto& s, auto& in, auto&) { in.terrain_height_under_base = s.p_WB.z() + 0.2; }, Outcome::InvalidState},
      {"base slightly below a high tread is not tunnelling", [](auto& s, auto& in, auto&) { in.terrain_height_under_base = s.p_WB.z() + 0.05; }, std::nullopt},
      {"non-finite action", [](auto&, auto& in, auto&) { in.action_finite = false; }, Outcome::InvalidAction},
      {"base touches terrain", [](auto& s, auto&, auto&) { s.terminating_contact = true; }, Outcome::BodyContact},
      {"fall past the goal is still a fall", [](auto& s, auto& in, auto&) { s.terminating_contact = true; in.progress = 6.0; }, Outcome::BodyContact},
      {"reaching 5 m is success", [](auto&, auto& in, auto&) { in.progress = 5.0; }, Outcome::Success},
      {"4.99 m is not yet", [](auto&, auto& in, auto&) { in.progress = 4.99; }, std::nullopt},
      {"stall ends contact-plan trials", [](auto&, auto& in, auto& c) { c.uses_contact_plan = true; in.time_in_stage = 8.0; }, Outcome::StageStall},
      {"stall does not apply to velocity policies", [](auto&, auto& in, auto&) { in.time_in_stage = 9.0; }, std::nullopt},
      {"7.9 s in a stage is not a stall", [](auto&, auto& in, auto& c) { c.uses_contact_plan = true; in.time_in_stage = 7.9; }, std::nullopt},
      {"plan exhausted before the goal", [](auto&, auto& in, auto& c) { c.uses_contact_plan = true; in.plan_finished = true; }, Outcome::PlanExhausted},
      {"time limit", [](auto& s, auto&, auto&) { s.time = 60.0; }, Outcome::TimeLimit},
      {"success wins over time limit at the same step", [](auto& s, auto& in, auto&) { s.time = 60.0; in.progress = 5.2; }, Outcome::Success},
      {"walking backwards out of the course", [](auto&, auto& in, auto&) { in.progress = -1.5; in.behind_limit = -1.0; }, Outcome::InvalidState},
  };
  for (const Case& c : cases) {
    robot::RobotState s = standing();
    TerminationConfig cfg;
    TerminationInput in;
    in.progress = 1.0;
    in.behind_limit = -1.0;
    c.mutate(s, in, cfg);
    in.state = &s;
    const auto got = checkTermination(cfg, in);
    EXPECT_EQ(got.has_value(), c.expected.has_value()) << c.name;
    if (got && c.expected) {
      EXPECT_EQ(outcomeName(*got), std::string(outcomeName(*c.expected))) << c.name;
    }
  }
}

TEST(Termination, OutcomeNamesRoundTrip) {
  for (Outcome o : {Outcome::Success, Outcome::BodyContact, Outcome::StageStall, Outcome::TimeLimit,
                    Outcome::InvalidState, Outcome::InvalidAction, Outcome::PlanExhausted}) {
    Outcome back;
    ASSERT_TRUE(parseOutcome(outcomeName(o), &back));
    EXPECT_EQ(back, o);
  }
  Outcome x;
  EXPECT_FALSE(parseOutcome("fell_over", &x));
}
