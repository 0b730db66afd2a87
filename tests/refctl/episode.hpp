#pragma once
// A small episode loop for the reference-controller tests: World + ContactTracker (or a velocity
// command) + ObservationBuilder + the policy at 50 Hz, physics at 200 Hz, exactly the data path a
// runner takes (observation row -> Policy::act -> ActionMap -> joint targets).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "gecco/plan/contact_plan.hpp"
#include "gecco/plan/tracker.hpp"
#include "gecco/plan/velocity_command.hpp"
#include "gecco/policy/policy.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/sim/actuator.hpp"
#include "gecco/sim/world.hpp"
#include "gecco/terrain/geometry.hpp"
#include "support/flat_world.hpp"

namespace refctl_test {

using namespace gecco;

using test::anymal;

struct EpisodeResult {
  int steps = 0;
  int stages_completed = 0;
  int num_stages = 0;
  bool finished = false;
  bool fell = false;            ///< base touched the ground, tipped over, or dropped below 0.25 m
  std::string fall_reason;
  double time = 0.0;
  Vec3 final_base = Vec3::Zero();
  double max_stage_time = 0.0;  ///< longest time spent in one stage, s
  double mean_vx_late = 0.0;    ///< mean forward (world x) base velocity over the second half, m/s
  double lateral_drift = 0.0;   ///< final |y| of the base, m
  std::uint64_t digest = 1469598103934665603ull;  ///< FNV-1a over every step's joint targets
};

inline void mixDigest(std::uint64_t* h, const VecX& v) {
  for (int i = 0; i < v.size(); ++i) {
    std::uint64_t bits;
    const double d = v[i];
    std::memcpy(&bits, &d, sizeof bits);
    for (int k = 0; k < 8; ++k) {
      *h ^= (bits >> (8 * k)) & 0xff;
      *h *= 1099511628211ull;
    }
  }
}

struct EpisodeSetup {
  std::string policy_file;
  terrain::Geometry terrain = test::flatGround(50.0);
  std::optional<plan::ContactPlan> plan;
  plan::VelocityCommand command;  ///< used when there is no plan
  double max_time = 30.0;
  Vec3 start = Vec3(0, 0, 0);     ///< ground point under the spawn
  double yaw = 0.0;
  double stop_after_finish = 1.0; ///< keep running this long after the plan finishes, s
};

/// How these tests run a policy: the runner's default world, 4 physics steps per policy step.
inline policy::LoadOptions runOptions() {
  const sim::WorldOptions w;
  policy::LoadOptions o;
  o.run = policy::RunSettings{w.dt * 4, w.gravity};
  return o;
}

inline EpisodeResult runEpisode(const EpisodeSetup& setup) {
  const robot::Robot& robot = anymal();
  // REFCTL_POLICY replaces the policy file (parameter studies); tests never set it.
  const std::string file = std::getenv("REFCTL_POLICY") ? std::string(std::getenv("REFCTL_POLICY"))
                         : setup.policy_file.front() == '/' ? setup.policy_file
                                                            : GECCO_SOURCE_DIR "/" + setup.policy_file;
  policy::LoadedPolicy lp = policy::loadPolicy(file, robot, runOptions());
  sim::World world(robot);
  world.addTerrain(setup.terrain);
  world.setActuator(sim::makeActuator(lp.actuator, world.numJoints()));
  const Quat q0 = quatFromYaw(setup.yaw);
  world.reset(setup.start + Vec3(0, 0, robot.config.spawn_height), q0, robot.config.default_joint_pos);

  std::vector<std::string> feet;
  for (const auto& f : robot.config.feet) feet.push_back(f.name);
  std::optional<plan::ContactTracker> tracker;
  if (setup.plan) tracker.emplace(*setup.plan, 0.02, feet);

  lp.policy->setNumEnvs(1);
  lp.policy->reset({0});
  policy::ObservationBuilder obs = lp.observation;
  MatX O(1, obs.size()), A;
  VecX last_action = VecX::Zero(lp.action_map.size());
  VecX q_des(world.numJoints());

  EpisodeResult res;
  if (setup.plan) res.num_stages = static_cast<int>(setup.plan->stages.size());
  robot::RobotState state;
  world.readState(state);
  if (tracker) tracker->observe(state);
  const int max_steps = static_cast<int>(std::lround(setup.max_time / 0.02));
  double finish_time = -1.0;
  double vx_sum = 0.0;
  int vx_n = 0;
  for (int step = 0; step < max_steps; ++step) {
    policy::ObservationContext ctx;
    ctx.state = &state;
    ctx.tracker = tracker ? &tracker->output() : nullptr;
    ctx.velocity_command = &setup.command;
    ctx.last_action = &last_action;
    obs.build(ctx, O, 0);
    lp.policy->act(O, A);
    VecX a = A.row(0).transpose();
    lp.action_map.clip(a);
    last_action = a;
    lp.action_map.apply(a, q_des);
    mixDigest(&res.digest, q_des);
    world.setJointTargets(q_des);
    for (int k = 0; k < 4; ++k) world.step();
    world.readState(state);
    res.steps = step + 1;
    res.time = state.time;
    if (tracker) {
      const auto& out = tracker->update(state);
      res.stages_completed = out.stages_completed;
      res.max_stage_time = std::max(res.max_stage_time, out.time_in_stage);
      if (out.finished && finish_time < 0) {
        finish_time = state.time;
        res.finished = true;
      }
    }
    if (std::getenv("REFCTL_TRACE") && step % std::atoi(std::getenv("REFCTL_TRACE")) == 0) {
      std::printf("t %.2f base %.3f %.3f %.3f g %.2f %.2f", state.time, state.p_WB.x(), state.p_WB.y(),
                  state.p_WB.z(), state.gravity_B.x(), state.gravity_B.y());
      if (tracker) {
        const auto& o = tracker->output();
        std::printf(" st %d |", o.stage);
        for (std::size_t f = 0; f < o.error_B.size(); ++f)
          std::printf(" %d%d e(%.2f %.2f %.2f)", int(o.in_contact[f]), int(o.satisfied[f]), o.error_B[f].x(),
                      o.error_B[f].y(), o.error_B[f].z());
      }
      std::printf("\n");
    }
    if (step >= max_steps / 2) {
      vx_sum += state.v_WBcom_W.x();
      ++vx_n;
    }
    const double up = -state.gravity_B.z();
    if (!state.p_WB.allFinite()) {
      res.fell = true;
      res.fall_reason = "invalid state";
    } else if (state.terminating_contact) {
      res.fell = true;
      res.fall_reason = "base contact";
    } else if (up < 0.5) {
      res.fell = true;
      res.fall_reason = "tipped over";
    } else if (state.p_WB.z() - setup.start.z() < 0.25) {
      res.fell = true;
      res.fall_reason = "base too low";
    }
    if (res.fell) break;
    if (finish_time >= 0 && state.time - finish_time >= setup.stop_after_finish) break;
  }
  res.final_base = state.p_WB;
  res.lateral_drift = std::abs(state.p_WB.y() - setup.start.y());
  res.mean_vx_late = vx_n > 0 ? vx_sum / vx_n : 0.0;
  return res;
}

}  // namespace refctl_test
