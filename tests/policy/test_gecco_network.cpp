// A GeCCo-layout network (77 -> [512, 256, 128] Mish -> 12), written here as ONNX through libonnx's
// protobuf classes, run through the harness against a hand-made contact plan: inputs are checked
// term by term against values assembled in this test, outputs against an Eigen forward pass.
#include <gtest/gtest.h>

#include "gecco/core/rng.hpp"
#include "gecco/plan/contact_plan.hpp"
#include "gecco/plan/tracker.hpp"
#include "gecco/policy/onnx_policy.hpp"
#include "gecco/policy/policy.hpp"
#include "policy_test_support.hpp"

namespace gp = gecco::policy;
using namespace gecco;

namespace {

struct Env {
  robot::RobotState state;
  plan::TrackerOutput tracker;
  VecX last_action = VecX::Zero(12);
};

/// A random but plausible state: base pose, velocities, joints; feet placed around the base.
robot::RobotState randomState(Rng& rng) {
  robot::RobotState s;
  s.p_WB = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0.45, 0.6));
  s.q_WB = quatFromRpy(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-M_PI, M_PI));
  s.v_WBcom_B = Vec3(rng.uniform(-1, 1), rng.uniform(-0.3, 0.3), rng.uniform(-0.1, 0.1));
  s.w_WB_B = Vec3(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5));
  s.gravity_B = projectedGravity(s.q_WB);
  s.q.resize(12);
  s.qd.resize(12);
  for (int i = 0; i < 12; ++i) {
    s.q[i] = rng.uniform(-1, 1);
    s.qd[i] = rng.uniform(-3, 3);
  }
  const Mat3 R = s.q_WB.toRotationMatrix();
  for (int f = 0; f < 4; ++f) {
    robot::FootState fs;
    fs.p_B = Vec3((f == 0 || f == 2) ? 0.36 : -0.36, f < 2 ? 0.2 : -0.2, -0.5) +
             Vec3(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05));
    fs.p_W = s.p_WB + R * fs.p_B;
    fs.contact = rng.bernoulli(0.7);
    s.feet.push_back(fs);
  }
  return s;
}

/// What a tracker reports for `stage` of `plan`, computed by hand from the definition
/// (benchmark spec): error = target centre - foot, in the base frame; satisfied = inside the sphere
/// and, for ground targets, touching.
plan::TrackerOutput trackByHand(const plan::ContactPlan& plan, int stage, const robot::RobotState& s) {
  plan::TrackerOutput t;
  t.stage = stage;
  const Mat3 R = s.q_WB.toRotationMatrix();
  for (int f = 0; f < 4; ++f) {
    const auto& target = plan.stages[stage].feet[f];
    const Vec3 d_W = target.center_W - s.feet[f].p_W;
    t.error_B.push_back(R.transpose() * d_W);
    const bool inside = d_W.norm() <= target.radius;
    const bool ok = inside && (target.mode == plan::ContactMode::Manipulation || s.feet[f].contact);
    t.satisfied.push_back(ok);
    t.in_contact.push_back(s.feet[f].contact);
    t.counter.push_back(0);
    t.first_contact_time.push_back(-1.0);
  }
  return t;
}

}  // namespace

TEST(GeccoNetwork, RunsEndToEndAgainstAContactPlanWithInputsAndOutputsCheckedIndependently) {
  const auto mlp = gp::testing::randomMlp({77, 512, 256, 128, 12}, /*mish=*/true, 2024);
  const auto net = gp::testing::outDir() / "gecco_actor_77_mish.onnx";
  gp::testing::writeOnnx(mlp, net, 13, 0);
  const auto file = gp::testing::outDir() / "gecco_test_policy.yaml";
  gp::testing::writeText(file, "name: gecco_test\nkind: onnx\ncheckpoint: gecco_actor_77_mish.onnx\n"
                               "layout: " + gp::testing::sourceFile("policies/layouts/gecco_actor_77.yaml").string() +
                               "\ncommand: contact_plan\naction: {scale: 0.5, offset: default_pose}\n");
  const auto robot = gp::testing::anymalConfig();
  gp::LoadedPolicy lp = gp::loadPolicy(file, robot);
  ASSERT_EQ(lp.observation.size(), 77);
  EXPECT_EQ(lp.spec.command, gp::CommandKind::ContactPlan);

  // A two-stage plan: stage 0 holds the current footholds, stage 1 steps LF and RH 0.15 m forward;
  // LH is a manipulation target in the air.
  Rng rng = Rng::forKey(TrialKey{1, "policy_test", 0, 0}, "state");
  const int B = 3;
  std::vector<Env> envs(B);
  std::vector<plan::ContactPlan> plans(B);
  for (int e = 0; e < B; ++e) {
    envs[e].state = randomState(rng);
    auto& p = plans[e];
    p.foot_names = {"LF_FOOT", "LH_FOOT", "RF_FOOT", "RH_FOOT"};
    for (int st = 0; st < 2; ++st) {
      plan::Stage stage;
      for (int f = 0; f < 4; ++f) {
        plan::FootTarget t;
        t.center_W = envs[e].state.feet[f].p_W;
        if (st == 1 && (f == 0 || f == 3)) t.center_W += quatFromYaw(yawOf(envs[e].state.q_WB)) * Vec3(0.15, 0, 0);
        if (st == 1 && f == 1) {
          t.center_W.z() += 0.3;
          t.mode = plan::ContactMode::Manipulation;
        }
        t.radius = 0.1;
        t.duration = 5;
        stage.feet.push_back(t);
      }
      p.stages.push_back(stage);
    }
  }

  // Env 0 and 1 follow their plans through the plan module's ContactTracker; env 2 gets a
  // TrackerOutput filled by hand, switching to stage 1 at step 2.
  std::vector<plan::ContactTracker> trackers;
  for (int e = 0; e < B; ++e) trackers.emplace_back(plans[e], 0.02, plans[e].foot_names);
  MatX obs(B, 77), actions;
  std::vector<gp::ObservationContext> ctx(B);
  for (int step = 0; step < 4; ++step) {
    for (int e = 0; e < B; ++e) {
      if (e < 2) {
        const plan::TrackerOutput& t =
            step == 0 ? trackers[e].observe(envs[e].state) : trackers[e].update(envs[e].state);
        envs[e].tracker = t;
        // The tracker's errors and flags agree with the definition, for the stage it reports.
        const plan::TrackerOutput hand = trackByHand(plans[e], t.stage, envs[e].state);
        for (int f = 0; f < 4; ++f) {
          EXPECT_NEAR((t.error_B[f] - hand.error_B[f]).norm(), 0.0, 1e-12);
          EXPECT_EQ(t.satisfied[f], hand.satisfied[f]);
        }
      } else {
        envs[e].tracker = trackByHand(plans[e], step < 2 ? 0 : 1, envs[e].state);
      }
      ctx[e].state = &envs[e].state;
      ctx[e].tracker = &envs[e].tracker;
      ctx[e].last_action = &envs[e].last_action;
      lp.observation.build(ctx[e], obs, e);
    }
    lp.policy->act(obs, actions);
    ASSERT_EQ(actions.rows(), B);
    ASSERT_EQ(actions.cols(), 12);

    for (int e = 0; e < B; ++e) {
      const auto& s = envs[e].state;
      const auto& t = envs[e].tracker;
      // The paper's order, assembled here from the state, the tracker and the last action.
      VecX want(77);
      int k = 0;
      auto put = [&](double v) { want[k++] = v; };
      for (int i = 0; i < 3; ++i) put(s.v_WBcom_B[i]);
      for (int i = 0; i < 3; ++i) put(s.w_WB_B[i]);
      const Vec3 g = s.q_WB.toRotationMatrix().transpose() * Vec3(0, 0, -1);
      for (int i = 0; i < 3; ++i) put(g[i]);
      for (int f = 0; f < 4; ++f) put(s.feet[f].contact ? 1.0 : 0.0);
      for (int f = 0; f < 4; ++f)
        for (int i = 0; i < 3; ++i) put(s.feet[f].p_B[i]);
      for (int f = 0; f < 4; ++f)
        for (int i = 0; i < 3; ++i) put(t.error_B[f][i]);
      for (int f = 0; f < 4; ++f) put(t.satisfied[f] ? 1.0 : 0.0);
      for (int i = 0; i < 12; ++i) put(s.q[i] - robot.default_joint_pos[i]);
      for (int i = 0; i < 12; ++i) put(s.qd[i]);
      for (int i = 0; i < 12; ++i) put(envs[e].last_action[i]);
      ASSERT_EQ(k, 77);
      const char* names[] = {"base_lin_vel", "base_ang_vel", "projected_gravity", "foot_contact",
                             "foot_pos_base", "contact_command_error_base", "contact_satisfied",
                             "joint_pos_rel", "joint_vel", "last_action"};
      const int sizes[] = {3, 3, 3, 4, 12, 12, 4, 12, 12, 12};
      int off = 0;
      for (int term = 0; term < 10; ++term) {
        for (int i = 0; i < sizes[term]; ++i)
          EXPECT_NEAR(obs(e, off + i), want[off + i], 1e-12)
              << "env " << e << " step " << step << " term " << names[term] << "[" << i << "]";
        off += sizes[term];
      }
      // The network's output against the Eigen forward pass of the same weights.
      const VecX a_ref = gp::testing::forward(mlp, want);
      for (int j = 0; j < 12; ++j)
        EXPECT_NEAR(actions(e, j), a_ref[j], 2e-5 * (1.0 + std::abs(a_ref[j])))
            << "env " << e << " step " << step << " action " << j;
      ASSERT_TRUE(gp::allFinite(actions.row(e)));
      // Actions become targets; the next observation sees them as the last action.
      VecX q_des(12);
      lp.action_map.apply(actions.row(e).transpose(), q_des);
      for (int j = 0; j < 12; ++j)
        EXPECT_NEAR(q_des[j], robot.default_joint_pos[j] + 0.5 * actions(e, j), 1e-12);
      envs[e].last_action = actions.row(e).transpose();
      // Move the robot a little (as if it had stepped) so the next step's inputs differ.
      envs[e].state.q = 0.5 * envs[e].state.q + 0.5 * q_des;
      envs[e].state.feet[0].contact = !envs[e].state.feet[0].contact;
    }
  }
  // In stage 1 the manipulation foot (LH) is 0.3 m below its target: never satisfied.
  EXPECT_EQ(envs[2].tracker.stage, 1);
  EXPECT_FALSE(envs[2].tracker.satisfied[1]);
}
