// The tracker's semantics, pinned case by case (see the comment at the top of tracker.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "gecco/core/error.hpp"
#include "gecco/plan/tracker.hpp"

using namespace gecco;
using namespace gecco::plan;

namespace {

FootTarget ground(double x, double y, int dur, double r = 0.1) {
  FootTarget t;
  t.center_W = Vec3(x, y, 0.0);
  t.radius = r;
  t.duration = dur;
  return t;
}
FootTarget manip(double x, double y, double z, int dur) {
  FootTarget t = ground(x, y, dur);
  t.center_W.z() = z;
  t.mode = ContactMode::Manipulation;
  return t;
}
ContactPlan makePlan(std::vector<std::vector<FootTarget>> stages, std::vector<bool> independent = {}) {
  ContactPlan p;
  for (std::size_t i = 0; i < stages.front().size(); ++i) p.foot_names.push_back("F" + std::to_string(i));
  for (std::size_t s = 0; s < stages.size(); ++s) {
    Stage st;
    st.feet = stages[s];
    st.independent = s < independent.size() && independent[s];
    p.stages.push_back(st);
  }
  return p;
}

// One update: foot positions and contacts in, what must come out.
struct Step {
  std::vector<Vec3> p;
  std::vector<bool> contact;
  int stage;                    // expected reported stage
  std::vector<bool> satisfied;  // expected, against the targets in force after the update
  std::vector<int> counter;     // expected
  std::vector<int> foot_stage = {};  // expected when given
  bool finished = false;
};
struct Case {
  const char* name;
  ContactPlan plan;
  std::vector<Step> steps;
};

const Vec3 kAt0(0.0, 0.0, 0.0), kAt1(1.0, 0.0, 0.0), kInside(0.06, 0.0, 0.05), kOut(0.3, 0.0, 0.0);

std::vector<Case> cases() {
  std::vector<Case> c;
  // Inside the region but in the air: not satisfied; touching down there: satisfied.
  c.push_back({"in_region_airborne_is_not_satisfied",
               makePlan({{ground(0, 0, 5)}, {ground(1, 0, 1)}}),
               {{{kInside}, {false}, 0, {false}, {0}},
                {{kInside}, {true}, 0, {true}, {1}},
                {{kOut}, {true}, 0, {false}, {0}}}});
  // The region is a closed ball: exactly on the boundary counts, just outside does not.
  c.push_back({"region_boundary_is_inclusive",
               makePlan({{ground(0, 0, 5, 0.5)}, {ground(1, 0, 1)}}),
               {{{Vec3(0.5, 0, 0)}, {true}, 0, {true}, {1}},
                {{Vec3(0.3, 0.4000001, 0)}, {true}, 0, {false}, {0}}}});
  // A manipulation target is satisfied in the air, and contact does not hurt either.
  c.push_back({"manipulation_satisfied_in_the_air",
               makePlan({{manip(0, 0, 0.8, 2)}, {ground(1, 0, 1)}}),
               {{{Vec3(0.05, 0, 0.75)}, {false}, 0, {true}, {1}},
                {{Vec3(0.05, 0, 0.75)}, {true}, 1, {false}, {0}}}});
  // Durations count updates (policy steps): duration 3 progresses at the third satisfied update.
  c.push_back({"duration_counts_policy_steps",
               makePlan({{ground(0, 0, 3)}, {ground(1, 0, 2)}}),
               {{{kAt0}, {true}, 0, {true}, {1}},
                {{kAt0}, {true}, 0, {true}, {2}},
                {{kAt0}, {true}, 1, {false}, {0}},   // progressed: now tracking (1, 0)
                {{kAt1}, {true}, 1, {true}, {1}},
                {{kAt1}, {true}, 1, {true}, {0}, {}, true}}});  // finished: counters are spent
  // Consecutive, not cumulative: a lost contact restarts the count.
  c.push_back({"duration_must_be_consecutive",
               makePlan({{ground(0, 0, 3)}, {ground(1, 0, 1)}}),
               {{{kAt0}, {true}, 0, {true}, {1}},
                {{kAt0}, {true}, 0, {true}, {2}},
                {{kAt0}, {false}, 0, {false}, {0}},
                {{kAt0}, {true}, 0, {true}, {1}},
                {{kAt0}, {true}, 0, {true}, {2}},   // 4 satisfied updates in all, still stage 0
                {{kAt0}, {true}, 1, {false}, {0}}}});
  // Shared: the stage waits until both feet are satisfied together for the duration; the counter
  // shown is the shared one (updates in a row with both satisfied).
  c.push_back({"shared_progression_needs_all_feet_together",
               makePlan({{ground(0, 0, 2), ground(1, 0, 2)}, {ground(0, 1, 1), ground(1, 1, 1)}}),
               {{{kAt0, kOut}, {true, true}, 0, {true, false}, {0, 0}},
                {{kAt0, kOut}, {true, true}, 0, {true, false}, {0, 0}},
                {{kOut, kAt1}, {true, true}, 0, {false, true}, {0, 0}},  // alternating never progresses
                {{kAt0, kAt1}, {true, true}, 0, {true, true}, {1, 1}},
                {{kAt0, kAt1}, {true, true}, 1, {false, false}, {0, 0}, {1, 1}}}});
  // Independent: each foot moves on by itself; the reported stage is the slowest foot's.
  c.push_back({"independent_feet_progress_alone",
               makePlan({{ground(0, 0, 1), ground(1, 0, 3)}, {ground(0, 1, 1), ground(1, 1, 1)}}, {true, true}),
               {{{kAt0, kAt1}, {true, true}, 0, {false, true}, {0, 1}, {1, 0}},
                {{Vec3(0, 1, 0), kAt1}, {true, true}, 0, {true, true}, {0, 2}, {1, 0}, false},  // foot 0 done, on its last target
                {{Vec3(0, 1, 0), kAt1}, {true, true}, 1, {true, false}, {0, 0}, {1, 1}, false},
                {{Vec3(0, 1, 0), Vec3(1, 1, 0)}, {true, true}, 1, {true, true}, {0, 0}, {1, 1}, true}}});
  // A shared stage after an independent one is a barrier: the early foot waits for the other.
  c.push_back({"shared_stage_waits_for_every_foot",
               makePlan({{ground(0, 0, 1), ground(1, 0, 3)}, {ground(0, 1, 1), ground(1, 1, 1)},
                         {ground(0, 2, 1), ground(1, 2, 1)}},
                        {true, false, false}),
               {{{kAt0, kAt1}, {true, true}, 0, {false, true}, {0, 1}, {1, 0}},
                {{Vec3(0, 1, 0), kAt1}, {true, true}, 0, {true, true}, {1, 2}, {1, 0}},
                {{Vec3(0, 1, 0), kAt1}, {true, true}, 1, {true, false}, {0, 0}, {1, 1}},
                {{Vec3(0, 1, 0), Vec3(1, 1, 0)}, {true, true}, 2, {false, false}, {0, 0}, {2, 2}}}});
  return c;
}

}  // namespace

TEST(ContactTracker, TableOfSemantics) {
  for (const Case& k : cases()) {
    SCOPED_TRACE(k.name);
    ContactTracker tr(k.plan, 0.02);
    int n = 0;
    for (const Step& s : k.steps) {
      SCOPED_TRACE("update " + std::to_string(++n));
      const TrackerOutput& o = tr.update(s.p, s.contact, Vec3::Zero(), Quat::Identity());
      EXPECT_EQ(o.stage, s.stage);
      EXPECT_EQ(o.finished, s.finished);
      EXPECT_EQ(o.satisfied, s.satisfied);
      EXPECT_EQ(o.counter, s.counter);
      if (!s.foot_stage.empty()) {
        EXPECT_EQ(o.foot_stage, s.foot_stage);
      }
      EXPECT_EQ(o.in_contact, s.contact);
    }
  }
}

TEST(ContactTracker, StallTimerCountsSinceLastProgression) {
  ContactTracker tr(makePlan({{ground(0, 0, 1)}, {ground(1, 0, 1)}, {ground(2, 0, 1)}}), 0.02);
  // 400 policy steps of 0.02 s without progress: the 8 s stall.
  for (int i = 1; i <= 400; ++i) {
    const auto& o = tr.update({kOut}, {true}, Vec3::Zero(), Quat::Identity());
    EXPECT_NEAR(o.time_in_stage, i * 0.02, 1e-12);
    EXPECT_FALSE(o.progressed);
  }
  EXPECT_NEAR(tr.output().time_in_stage, 8.0, 1e-9);
  const auto& o = tr.update({kAt0}, {true}, Vec3::Zero(), Quat::Identity());
  EXPECT_TRUE(o.progressed);
  EXPECT_EQ(o.stage, 1);
  EXPECT_EQ(o.time_in_stage, 0.0);
  tr.update({kOut}, {true}, Vec3::Zero(), Quat::Identity());
  EXPECT_NEAR(tr.output().time_in_stage, 0.02, 1e-12);
  EXPECT_EQ(tr.steps(), 402);
}

TEST(ContactTracker, FirstContactTimeIsMeasuredFromStageStart) {
  ContactTracker tr(makePlan({{ground(0, 0, 2)}, {ground(1, 0, 2)}}), 0.02);
  tr.update({kOut}, {true}, Vec3::Zero(), Quat::Identity());
  EXPECT_EQ(tr.output().first_contact_time[0], -1.0);
  tr.update({kOut}, {true}, Vec3::Zero(), Quat::Identity());
  tr.update({kAt0}, {true}, Vec3::Zero(), Quat::Identity());  // third update of the stage
  EXPECT_NEAR(tr.output().first_contact_time[0], 0.06, 1e-12);
  tr.update({kOut}, {true}, Vec3::Zero(), Quat::Identity());  // lost: the first time stays
  EXPECT_NEAR(tr.output().first_contact_time[0], 0.06, 1e-12);
  tr.update({kAt0}, {true}, Vec3::Zero(), Quat::Identity());
  tr.update({kAt0}, {true}, Vec3::Zero(), Quat::Identity());  // progresses
  EXPECT_EQ(tr.output().stage, 1);
  EXPECT_EQ(tr.output().first_contact_time[0], -1.0);
  tr.update({kAt1}, {true}, Vec3::Zero(), Quat::Identity());  // first update of stage 1
  EXPECT_NEAR(tr.output().first_contact_time[0], 0.02, 1e-12);
}

TEST(ContactTracker, ErrorsAreInTheBaseFrame) {
  // Target at (1, 2, 0.5); foot at (0.5, 1, 0.5): world error (0.5, 1, 0).
  ContactPlan plan = makePlan({{ground(1, 2, 1)}});
  plan.stages[0].feet[0].center_W.z() = 0.5;
  const Vec3 foot(0.5, 1.0, 0.5);
  struct R {
    const char* name;
    Quat q;
    Vec3 expected;  // by hand: the world error's components along the base axes
  };
  const double s = std::sqrt(0.5);
  const std::vector<R> rows = {
      {"identity", Quat::Identity(), Vec3(0.5, 1.0, 0.0)},
      // yaw +90 deg: x_B = +y_W, y_B = -x_W, z_B = z_W.
      {"yaw90", quatWxyz(s, 0, 0, s), Vec3(1.0, -0.5, 0.0)},
      // roll +90 deg: x_B = x_W, y_B = +z_W, z_B = -y_W.
      {"roll90", quatWxyz(s, s, 0, 0), Vec3(0.5, 0.0, -1.0)},
      // yaw 180 deg: x_B = -x_W, y_B = -y_W.
      {"yaw180", quatWxyz(0, 0, 0, 1), Vec3(-0.5, -1.0, 0.0)},
  };
  for (const R& r : rows) {
    SCOPED_TRACE(r.name);
    ContactTracker tr(plan);
    // The base position does not enter: the error is an offset.
    const auto& o = tr.update({foot}, {true}, Vec3(7, -3, 2), r.q);
    EXPECT_NEAR((o.error_B[0] - r.expected).norm(), 0.0, 1e-12) << o.error_B[0].transpose();
    EXPECT_EQ(o.target_W[0], Vec3(1, 2, 0.5));
  }
}

TEST(ContactTracker, ObserveDoesNotAdvance) {
  ContactTracker tr(makePlan({{ground(0, 0, 1)}, {ground(1, 0, 1)}}));
  const auto& o = tr.observe({kAt0}, {true}, Vec3::Zero(), Quat::Identity());
  EXPECT_TRUE(o.satisfied[0]);
  EXPECT_EQ(o.stage, 0);
  EXPECT_EQ(o.counter[0], 0);
  EXPECT_EQ(tr.steps(), 0);
  EXPECT_EQ(tr.update({kAt0}, {true}, Vec3::Zero(), Quat::Identity()).stage, 1);
}

TEST(ContactTracker, FinishedPlanKeepsLastTargets) {
  ContactTracker tr(makePlan({{ground(0, 0, 1)}, {ground(1, 0, 1)}}));
  tr.update({kAt0}, {true}, Vec3::Zero(), Quat::Identity());
  const auto& o = tr.update({kAt1}, {true}, Vec3::Zero(), Quat::Identity());
  EXPECT_TRUE(o.finished);
  EXPECT_EQ(o.stage, 1);
  EXPECT_EQ(o.stages_completed, 2);
  EXPECT_EQ(o.target_W[0], Vec3(1, 0, 0));
  tr.update({kAt1}, {true}, Vec3::Zero(), Quat::Identity());
  EXPECT_TRUE(tr.output().finished);
  EXPECT_FALSE(tr.output().progressed);
}

TEST(ContactTracker, RobotStateFeetMappedByName) {
  ContactPlan plan;
  plan.foot_names = {"LF_FOOT", "RH_FOOT"};
  Stage st;
  st.feet = {ground(0, 0, 1), ground(1, 0, 1)};
  plan.stages = {st, st};
  ContactTracker tr(plan, 0.02, {"LF_FOOT", "LH_FOOT", "RF_FOOT", "RH_FOOT"});
  robot::RobotState s;
  s.feet.resize(4);
  s.feet[0].p_W = kAt0;
  s.feet[0].contact = true;
  s.feet[3].p_W = kAt1;
  s.feet[3].contact = true;
  s.feet[1].p_W = kOut;  // LH and RF are not in the plan
  EXPECT_EQ(tr.update(s).stage, 1);
  EXPECT_THROW(ContactTracker(plan, 0.02, {"LF_FOOT", "LH_FOOT"}), Error);
}

TEST(ContactTracker, WrongInputSizesAreErrors) {
  ContactTracker tr(makePlan({{ground(0, 0, 1), ground(1, 0, 1)}}));
  EXPECT_THROW(tr.update({kAt0}, {true}, Vec3::Zero(), Quat::Identity()), Error);
  EXPECT_THROW(tr.update({kAt0, kAt1}, {true}, Vec3::Zero(), Quat::Identity()), Error);
}
