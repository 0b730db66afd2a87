#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "gecco/plan/sampler.hpp"
#include "gecco/plan/velocity_command.hpp"

using namespace gecco;
using namespace gecco::plan;

TEST(CourseCommand, IsaacLabHeadingControl) {
  terrain::Course c;
  CourseCommandParams P;
  P.speed = 0.6;
  P.lateral_gain = 0.0;
  const CourseCommand cmd(c, P);
  struct Row {
    double yaw, wz;
  };
  // wz = clip(0.5 * wrap(0 - yaw), -1, 1), by hand.
  for (const Row& r : {Row{0.0, 0.0}, Row{0.4, -0.2}, Row{-1.0, 0.5}, Row{2.5, -1.0}, Row{-3.0, 1.0},
                       Row{5.0, 0.5 * (2 * M_PI - 5.0)}}) {
    const VelocityCommand v = cmd(Vec3(1, 0.3, 0.5), quatFromYaw(r.yaw));
    EXPECT_NEAR(v.wz, r.wz, 1e-12) << r.yaw;
    EXPECT_EQ(v.vx, 0.6);
    EXPECT_EQ(v.vy, 0.0);
  }
}

TEST(CourseCommand, LateralCorrectionPullsTowardTheLine) {
  terrain::Course c;
  const CourseCommand cmd(c, CourseCommandParams{});  // speed 0.5, gain 1, limit 0.3
  // 0.1 m left of the line, facing along the course: vy = -0.1, vx = speed.
  VelocityCommand v = cmd(Vec3(2, 0.1, 0.5), Quat::Identity());
  EXPECT_NEAR(v.vx, 0.5, 1e-12);
  EXPECT_NEAR(v.vy, -0.1, 1e-12);
  // Far right: clipped at 0.3 m/s to the left.
  v = cmd(Vec3(2, -2.0, 0.5), Quat::Identity());
  EXPECT_NEAR(v.vy, 0.3, 1e-12);
  // Facing +y (yaw 90 deg) while 0.1 m left: the world velocity (0.5, -0.1) in the base frame is
  // (vx, vy) = (-0.1, -0.5).
  v = cmd(Vec3(2, 0.1, 0.5), quatFromYaw(M_PI / 2));
  EXPECT_NEAR(v.vx, -0.1, 1e-12);
  EXPECT_NEAR(v.vy, -0.5, 1e-12);
  EXPECT_NEAR(v.wz, -std::min(1.0, 0.5 * M_PI / 2), 1e-12);
}

TEST(CourseCommand, CourseWithHeadingAndStop) {
  terrain::Course c;
  c.start = Vec3(1, 1, 0);
  c.heading = M_PI / 2;  // course along +y
  CourseCommandParams P;
  P.stop_after = 5.0;
  const CourseCommand cmd(c, P);
  // On the line, facing the course.
  VelocityCommand v = cmd(Vec3(1, 3, 0.5), quatFromYaw(M_PI / 2));
  EXPECT_NEAR(v.vx, 0.5, 1e-12);
  EXPECT_NEAR(v.vy, 0.0, 1e-12);
  EXPECT_NEAR(v.wz, 0.0, 1e-12);
  // x = 1.2 is 0.2 m to the RIGHT of a course heading +y: pull left (+vy) at 0.2 m/s.
  v = cmd(Vec3(1.2, 3, 0.5), quatFromYaw(M_PI / 2));
  EXPECT_NEAR(v.vy, 0.2, 1e-12);
  v = cmd(Vec3(1, 6.5, 0.5), quatFromYaw(M_PI / 2));
  EXPECT_EQ(v.vx, 0.0);
  EXPECT_EQ(v.wz, 0.0);
}

TEST(PlanSampler, DrawsFromTheTable) {
  std::map<Gait, int> gaits;
  int independent = 0, manip = 0, backward = 0, n = 2000, dropped = 0;
  double width_sum = 0;
  std::vector<int> durations(51, 0);
  for (int t = 0; t < n; ++t) {
    Rng rng = Rng::forKey(TrialKey{3, "flat", 0, static_cast<std::uint32_t>(t)}, "plan_sample");
    SampledPlanInfo info;
    const ContactPlan p = samplePlan(rng, StartPose{}, SamplerParams{}, nullptr, &info);
    ASSERT_EQ(p.stages.size(), 21u);
    gaits[info.gait]++;
    independent += info.independent;
    manip += info.manipulation;
    backward += info.backward;
    width_sum += info.width;
    dropped += info.dropped_contacts;
    for (std::size_t s = 1; s < p.stages.size(); ++s) {
      const auto& st = p.stages[s];
      EXPECT_EQ(st.independent, info.independent);
      for (std::size_t i = 0; i < 4; ++i) {
        const auto& f = st.feet[i];
        ASSERT_GE(f.duration, 1);
        ASSERT_LE(f.duration, 50);
        durations[static_cast<std::size_t>(f.duration)]++;
        // The feasibility filter: no contact commanded at or beyond 1 m from the stage's base.
        if (f.center_W != p.stages[s - 1].feet[i].center_W) {
          EXPECT_LT((f.center_W - st.base->p_W).norm(), 1.0);
        }
        if (f.mode == ContactMode::Manipulation) {
          EXPECT_EQ(static_cast<int>(i), info.manip_foot);
        }
      }
      if (!info.independent) {
        EXPECT_EQ(st.feet[0].duration, st.feet[3].duration);
      }
    }
  }
  // Binomial bounds at about 5 sigma.
  for (Gait g : allGaits()) EXPECT_NEAR(gaits[g], 0.2 * n, 5 * std::sqrt(n * 0.16)) << gaitName(g);
  EXPECT_NEAR(independent, 0.1 * n, 5 * std::sqrt(n * 0.09));
  EXPECT_NEAR(manip, 0.3 * n, 5 * std::sqrt(n * 0.21));
  EXPECT_NEAR(backward, 0.5 * n, 5 * std::sqrt(n * 0.25));
  EXPECT_NEAR(width_sum / n, 0.2, 0.01);
  EXPECT_GT(durations[1], 0);
  EXPECT_GT(durations[50], 0);
}

TEST(PlanSampler, SameStreamSamePlan) {
  Rng a = Rng::forKey(TrialKey{3, "flat", 0, 7}, "plan_sample");
  Rng b = Rng::forKey(TrialKey{3, "flat", 0, 7}, "plan_sample");
  EXPECT_EQ(samplePlan(a, StartPose{}), samplePlan(b, StartPose{}));
}

TEST(PlanSampler, BaseDeviationsWithinTheTable) {
  SamplerParams P;
  P.p_manipulation = 0.0;
  for (int t = 0; t < 200; ++t) {
    Rng rng(1000 + t);
    const ContactPlan p = samplePlan(rng, StartPose{}, P);
    for (std::size_t s = 1; s < p.stages.size(); ++s) {
      const Vec3 d = p.stages[s].base->p_W - p.stages[s - 1].base->p_W;
      EXPECT_LE(std::hypot(d.x(), d.y()), 0.4 + 1e-12);
      EXPECT_LE(std::abs(wrapAngle(p.stages[s].base->yaw - p.stages[s - 1].base->yaw)), M_PI / 8 + 1e-12);
    }
  }
}

TEST(PlanSampler, FarContactsAreDropped) {
  // With the table's ranges nothing lands 1 m away on flat ground; a tighter limit shows the filter.
  SamplerParams P;
  P.max_body_distance = 0.75;
  P.p_manipulation = 1.0;
  int dropped = 0;
  for (int t = 0; t < 100; ++t) {
    Rng rng(77 + t);
    SampledPlanInfo info;
    const ContactPlan p = samplePlan(rng, StartPose{}, P, nullptr, &info);
    dropped += info.dropped_contacts;
    for (std::size_t s = 1; s < p.stages.size(); ++s)
      for (std::size_t i = 0; i < 4; ++i)
        if (p.stages[s].feet[i].center_W != p.stages[s - 1].feet[i].center_W) {
          EXPECT_LT((p.stages[s].feet[i].center_W - p.stages[s].base->p_W).norm(), 0.75);
        }
  }
  EXPECT_GT(dropped, 0);
}
