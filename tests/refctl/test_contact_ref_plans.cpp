// contact-ref (policies/contact_ref.yaml, the trot plan follower) on the plans the project's gait
// skeletons make on flat ground: trot, pronk and the single-step crawl. A plan is followed when
// every stage is reached in order (the tracker's "all feet satisfied for the stage's duration")
// without a fall; REFCTL_TRACE=<n> prints every n-th step.
#include <gtest/gtest.h>

#include <cstdio>

#include "episode.hpp"
#include "gecco/plan/gait.hpp"

using namespace gecco;
using namespace refctl_test;

namespace {

EpisodeResult runSkeleton(plan::Gait gait, double distance, double max_time, double step_length) {
  plan::GaitLayout g;
  g.gait = gait;
  g.step_length = step_length;
  g.distance = distance;
  g.duration = 2;
  g.initial_duration = 10;
  EpisodeSetup s;
  s.policy_file = "policies/contact_ref.yaml";
  s.plan = plan::layoutGait(g);
  s.max_time = max_time;
  const EpisodeResult r = runEpisode(s);
  std::printf("%s step %.2f: stages %d/%d finished %d fell %d (%s) t %.2f base (%.3f %.3f %.3f) "
              "longest stage %.2f s\n",
              plan::gaitName(gait), step_length, r.stages_completed, r.num_stages, r.finished, r.fell,
              r.fall_reason.c_str(), r.time, r.final_base.x(), r.final_base.y(), r.final_base.z(), r.max_stage_time);
  return r;
}

// At both ends of the evaluation planner's step-length range: every stage reached, no fall, and the
// body really travelled with the plan.
void expectFollowed(plan::Gait gait, double distance, double max_time) {
  for (double step : {0.15, 0.20}) {
    const EpisodeResult r = runSkeleton(gait, distance, max_time, step);
    EXPECT_FALSE(r.fell) << plan::gaitName(gait) << " step " << step << ": " << r.fall_reason;
    EXPECT_TRUE(r.finished) << plan::gaitName(gait) << " step " << step;
    EXPECT_GT(r.final_base.x(), 0.9 * distance) << plan::gaitName(gait) << " step " << step;
  }
}

}  // namespace

TEST(ContactRefPlans, FollowsATrotSkeletonToItsLastStage) { expectFollowed(plan::Gait::Trot, 2.0, 30.0); }

// All four feet change target at once; it steps them a diagonal pair at a time (no flight phase),
// which the tracker accepts: a stage asks where the feet are in contact, not how they got there.
TEST(ContactRefPlans, FollowsAPronkSkeletonToItsLastStage) { expectFollowed(plan::Gait::Pronk, 2.0, 30.0); }

TEST(ContactRefPlans, FollowsASingleStepSkeletonToItsLastStage) {
  expectFollowed(plan::Gait::SingleStep, 1.0, 40.0);
}
