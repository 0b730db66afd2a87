#include "gecco/eval/episode.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "gecco/core/error.hpp"
#include "gecco/eval/flat_walk.hpp"
#include "gecco/eval/perturbation.hpp"
#include "gecco/eval/termination.hpp"
#include "gecco/plan/tracker.hpp"

namespace gecco::eval {

plan::StartPose trialStart(const Suite& suite, const terrain::Course& course, const TrialKey& key) {
  Rng rng = Rng::forKey(key, "start");
  const double jx = rng.uniform(-suite.start_xy_jitter, suite.start_xy_jitter);
  const double jy = rng.uniform(-suite.start_xy_jitter, suite.start_xy_jitter);
  const double jyaw = rng.uniform(-suite.start_yaw_jitter, suite.start_yaw_jitter);
  const double h = course.heading;
  plan::StartPose s;
  s.p_W = course.start + Vec3(std::cos(h) * jx - std::sin(h) * jy, std::sin(h) * jx + std::cos(h) * jy, 0.0);
  s.yaw = h + jyaw;
  return s;
}

plan::ContactPlan trialPlan(const Suite& suite, const TrialKey& key, const terrain::Terrain& terrain,
                            const std::vector<std::string>& foot_names) {
  return plan::planForTrial(key, terrain.course, terrain.surface, suite.planner, trialStart(suite, terrain.course, key),
                            foot_names);
}

namespace {

/// One trial: a World on the trial's terrain, the policy's command source, and the bookkeeping
/// terminations and metrics need.
class Episode final : public Environment {
 public:
  Episode(const TrialSpec& trial, SuiteEnvironmentFactory& f, std::vector<TraceStep>* trace = nullptr)
      : factory_(f),
        trace_(trace),
        trial_(trial),
        suite_(f.suite()),
        lp_(f.policy(trial.policy_index)),
        settings_(f.settings()),
        terrain_(terrain::generate(f.terrainSpec(trial.terrain_index), trial.key)),
        pert_(drawPerturbation(f.suite().perturbations, trial.key, trial.level_index, f.suite().time_limit)),
        builder_(lp_.observation),
        scanner_(terrain_.surface),
        delay_line_(lp_.spec.delays.observation + pert_.observation_latency, f.settings().decimation) {
    const robot::Robot& robot = f.robot();
    const robot::RobotConfig& rc = robot.config;
    uses_plan_ = lp_.spec.command == policy::CommandKind::ContactPlan;
    contact_threshold_ = rc.foot_contact_threshold;

    const terrain::Course& course = terrain_.course;
    const plan::StartPose start = trialStart(suite_, course, trial.key);
    const Vec3 ground = start.p_W;
    const double yaw = start.yaw;

    // The terrain at construction: a MuJoCo model is compiled once per trial, with it (added later,
    // the robot alone was compiled first, then robot and terrain again at the reset).
    world_ = std::make_unique<sim::World>(f.policyRobot(trial.policy_index), f.trialWorldOptions(trial, pert_),
                                          f.actuatorPrototype(trial.policy_index).clone(), &terrain_.geometry);
    world_->setActuationDelay(lp_.spec.delays.actuation + pert_.actuation_latency);
    if (pert_.noise_scale) {
      // One stream per term, so that a term's noise does not depend on which other terms are noisy.
      const policy::ObservationLayout& layout = lp_.observation.layout();
      std::vector<Rng> streams;
      for (std::size_t i = 0; i < layout.terms.size(); ++i) streams.push_back(Rng::forKey(trial.key, noiseStreamName(layout, i)));
      builder_.setNoise(layoutNoise(suite_.perturbations, layout, *pert_.noise_scale), std::move(streams));
    }
    world_->reset(ground + Vec3(0.0, 0.0, rc.spawn_height), quatFromYaw(yaw), rc.default_joint_pos);
    world_->readState(state_);
    delay_line_.reset(state_);

    last_action_ = VecX::Zero(lp_.action_map.size());
    q_des_ = rc.default_joint_pos;
    std::vector<std::string> foot_names;
    for (const auto& foot : rc.feet) foot_names.push_back(foot.name);
    if (uses_plan_) {
      step_length_ = plan::drawStepLength(trial.key, suite_.planner);
      tracker_ = std::make_unique<plan::ContactTracker>(
          trialPlan(suite_, trial.key, terrain_, foot_names),
          settings_.policyDt(), foot_names);
      tracker_out_ = &tracker_->observe(state_);
    } else {
      command_ = std::make_unique<plan::CourseCommand>(course, suite_.command);
      vcmd_ = (*command_)(state_.p_WB, state_.q_WB);
    }
    term_.success_distance = suite_.success_distance;
    term_.time_limit = suite_.time_limit;
    term_.stall_time = suite_.stall_time;
    term_.uses_contact_plan = uses_plan_;
    term_.course_half_width = course.half_width;
    term_.out_of_course_margin = suite_.out_of_course_margin;
    behind_limit_ = -(course.start_behind + suite_.out_of_course_margin);

    ctx_.state = &delay_line_.observed(state_);
    ctx_.tracker = tracker_out_;
    ctx_.velocity_command = uses_plan_ ? nullptr : &vcmd_;
    ctx_.last_action = &last_action_;
    ctx_.height_scanner = &scanner_;
    ctx_.robot = &rc;
    record();
  }

  ~Episode() override {
    factory_.addTotals(static_cast<long long>(std::llround(world_->time() / settings_.world.dt)),
                       world_->physicsSeconds(), world_->actuatorSeconds());
  }

  int observationSize() const override { return builder_.size(); }
  int actionSize() const override { return lp_.action_map.size(); }
  const policy::ObservationContext* context() const override { return &ctx_; }
  bool done() const override { return done_; }

  void observe(Eigen::Ref<VecX> obs) override {
    builder_.build(ctx_, Eigen::Map<Eigen::RowVectorXd>(obs.data(), obs.size()));
  }

  void act(const Eigen::Ref<const VecX>& action) override {
    if (done_) return;
    TerminationInput in;
    in.action_finite = action.allFinite();
    if (in.action_finite) {
      last_action_ = action;
      lp_.action_map.clip(last_action_);
      lp_.action_map.apply(action, q_des_);
      world_->setJointTargets(q_des_);
      applyDuePushes();
      const int dec = settings_.decimation;
      for (int k = 0; k < dec; ++k) {
        world_->step();
        delay_line_.afterPhysicsStep(*world_);
      }
      world_->readState(state_);
      ctx_.state = &delay_line_.observed(state_);
    }
    const terrain::Course& course = terrain_.course;
    progress_ = plan::courseProgress(course, state_.p_WB);
    if (uses_plan_) {
      tracker_out_ = &tracker_->update(state_);
      ctx_.tracker = tracker_out_;
      double e = 0.0;
      for (const Vec3& err : tracker_out_->error_B) e += err.norm();
      error_sum_ += tracker_out_->error_B.empty() ? 0.0 : e / static_cast<double>(tracker_out_->error_B.size());
    } else {
      vcmd_ = (*command_)(state_.p_WB, state_.q_WB);
      error_sum_ += std::hypot(state_.v_WBcom_B.x() - vcmd_.vx, state_.v_WBcom_B.y() - vcmd_.vy);
    }
    ++steps_;
    for (const auto& f : state_.feet)
      if (f.leg_force > contact_threshold_) {
        ++leg_steps_;
        break;
      }

    in.state = &state_;
    in.progress = progress_;
    in.lateral = plan::courseOffset(course, state_.p_WB);
    in.behind_limit = behind_limit_;
    if (state_.p_WB.allFinite()) in.terrain_height_under_base = terrain_.surface.heightAt(state_.p_WB.x(), state_.p_WB.y());
    if (uses_plan_) {
      in.time_in_stage = tracker_out_->time_in_stage;
      in.plan_finished = tracker_out_->finished;
    }
    if (auto outcome = checkTermination(term_, in)) finish(*outcome);
    record();
  }

  TrialResult result() const override { return result_; }

 private:
  void finish(Outcome o) {
    done_ = true;
    result_.terrain = trial_.key.terrain;
    result_.policy = suite_.policies[static_cast<std::size_t>(trial_.policy_index)].name;
    if (trial_.variant_index >= 0) result_.variant = suite_.variants[static_cast<std::size_t>(trial_.variant_index)].name;
    result_.seed_index = trial_.key.seed_index;
    result_.trial_index = trial_.key.trial_index;
    result_.key = trial_.key.hash();
    result_.outcome = o;
    result_.success = o == Outcome::Success;
    result_.distance = std::isfinite(progress_) ? progress_ : 0.0;
    result_.time = state_.time;
    result_.stages_reached = uses_plan_ && tracker_out_ ? tracker_out_->stage : 0;
    result_.mean_tracking_error = steps_ > 0 ? error_sum_ / steps_ : 0.0;
    if (!std::isfinite(result_.mean_tracking_error)) result_.mean_tracking_error = 0.0;
    result_.step_length = step_length_;
    result_.leg_contact = steps_ > 0 ? double(leg_steps_) / double(steps_) : 0.0;
    if (trial_.level_index >= 0) result_.level = suite_.levels[static_cast<std::size_t>(trial_.level_index)];
    if (suite_.perturbations.any()) result_.perturbation = perturbationRecord(pert_, pushes_applied_, first_push_time_);
  }

  /// Pushes act at policy step boundaries: each at the first boundary at or after its drawn time
  /// (the policy step is the finest time the trial's other events have).
  void applyDuePushes() {
    while (next_push_ < pert_.pushes.size() && pert_.pushes[next_push_].time <= state_.time + 1e-9) {
      world_->applyBaseVelocityChange(pert_.pushes[next_push_].dv_W);
      if (pushes_applied_ == 0) first_push_time_ = state_.time;
      ++pushes_applied_;
      ++next_push_;
    }
  }

  void record() {
    if (!trace_) return;
    TraceStep t;
    t.time = state_.time;
    t.stage = uses_plan_ ? tracker_out_->stage : -1;
    t.progress = plan::courseProgress(terrain_.course, state_.p_WB);
    t.lateral = plan::courseOffset(terrain_.course, state_.p_WB);
    t.p_WB = state_.p_WB;
    t.rpy = rpyOf(state_.q_WB);
    t.q_WB = state_.q_WB;
    t.v_B = state_.v_WBcom_B;
    t.w_B = state_.w_WB_B;
    t.terrain_height = std::numeric_limits<double>::quiet_NaN();  // over a pit, or a state gone invalid
    if (state_.p_WB.allFinite())
      if (auto h = terrain_.surface.heightAt(state_.p_WB.x(), state_.p_WB.y())) t.terrain_height = *h;
    if (!uses_plan_) t.command = Vec3(vcmd_.vx, vcmd_.vy, vcmd_.wz);
    for (std::size_t i = 0; i < state_.feet.size(); ++i) {
      FootTrace f;
      f.p_W = state_.feet[i].p_W;
      f.contact = state_.feet[i].contact;
      f.normal_force = state_.feet[i].normal_force;
      f.leg_force = state_.feet[i].leg_force;
      if (uses_plan_ && i < tracker_out_->target_W.size()) {
        f.target_W = tracker_out_->target_W[i];
        f.satisfied = tracker_out_->satisfied[i];
      }
      t.feet.push_back(f);
    }
    t.q = state_.q;
    t.q_des = q_des_;
    t.body_contact = state_.terminating_contact;
    trace_->push_back(std::move(t));
  }

  SuiteEnvironmentFactory& factory_;
  std::vector<TraceStep>* trace_ = nullptr;
  TrialSpec trial_;
  const Suite& suite_;
  const policy::LoadedPolicy& lp_;
  const EpisodeSettings& settings_;
  terrain::Terrain terrain_;
  TrialPerturbation pert_;  // before the delay line, which it lengthens
  std::size_t next_push_ = 0;
  int pushes_applied_ = 0;
  double first_push_time_ = 0.0;
  policy::ObservationBuilder builder_;
  policy::SurfaceMapScanner scanner_;
  std::unique_ptr<sim::World> world_;
  robot::RobotState state_;
  ObservationDelayLine delay_line_;  // what the policy sees (policy file `delay.observation`)
  VecX last_action_, q_des_;
  bool uses_plan_ = false;
  std::unique_ptr<plan::ContactTracker> tracker_;
  const plan::TrackerOutput* tracker_out_ = nullptr;
  std::unique_ptr<plan::CourseCommand> command_;
  plan::VelocityCommand vcmd_;
  policy::ObservationContext ctx_;
  TerminationConfig term_;
  double behind_limit_ = -2.0;
  double progress_ = 0.0;
  double step_length_ = 0.0;
  double error_sum_ = 0.0;
  long steps_ = 0;
  long leg_steps_ = 0;
  double contact_threshold_ = 1.0;
  bool done_ = false;
  TrialResult result_;
};

/// The policy module's Policy as the runner's BatchPolicy.
class PolicyAdapter final : public BatchPolicy {
 public:
  PolicyAdapter(std::unique_ptr<policy::Policy> p, int batch) : p_(std::move(p)) { p_->setNumEnvs(batch); }
  void act(const MatX& obs, MatX& actions) override { p_->act(obs, actions); }
  void reset(const std::vector<int>& rows) override { p_->reset(rows); }

 private:
  std::unique_ptr<policy::Policy> p_;
};

}  // namespace

SuiteEnvironmentFactory::SuiteEnvironmentFactory(const Suite& suite)
    : SuiteEnvironmentFactory(suite, EpisodeSettings{}) {}

SuiteEnvironmentFactory::SuiteEnvironmentFactory(const Suite& suite, const EpisodeSettings& settings)
    : suite_(suite), robot_(robot::loadRobot(suite.robot)), settings_(settings) {
  settings_.world.engine = suite_.engine;
  if (suite_.solver_iterations > 0) settings_.world.bullet.solver_iterations = suite_.solver_iterations;
  // Each variant on the given settings (a benchmark's profiling stays); settings_.world becomes the
  // reference variant's, the physics the results header's sim_params line states.
  for (const auto& v : suite_.variants) {
    variant_worlds_.push_back(settings_.world);
    applyPhysicsVariant(v, variant_worlds_.back());
  }
  if (!variant_worlds_.empty()) settings_.world = variant_worlds_[static_cast<std::size_t>(suite_.reference_variant)];
  for (const auto& t : suite_.terrains) terrains_.push_back(terrain::loadTerrainSpec(t.spec));
  for (const auto& p : suite_.policies) {
    try {
      policy::LoadOptions opt;
      if (!p.checkpoint.empty()) opt.checkpoint = p.checkpoint;
      opt.make_policy = p.make_policy;
      opt.run = policy::RunSettings{settings_.policyDt(), settings_.world.gravity};
      policies_.push_back(std::make_unique<policy::LoadedPolicy>(policy::loadPolicy(p.file, robot_, opt)));
    } catch (const Error& e) {
      throw Error("policy '" + p.name + "' of suite " + suite_.file.string() + ": " + e.what());
    }
    try {
      policy::checkDelays(policies_.back()->spec, settings_.decimation);
    } catch (const Error& e) {
      throw Error("policy '" + p.name + "' of suite " + suite_.file.string() + ": " + e.what());
    }
    robot::Robot r = robot_;
    r.config.actuator = policies_.back()->actuator;
    r.config.joint_dynamics = policies_.back()->joint_dynamics;
    try {
      actuators_.push_back(sim::makeActuator(r.config.actuator, static_cast<int>(r.config.joint_order.size())));
    } catch (const Error& e) {
      throw Error("policy '" + p.name + "' of suite " + suite_.file.string() + ": " + e.what());
    }
    policy_robots_.push_back(std::move(r));
  }
  checkPerturbations();
}

namespace {
double largest(const AxisValue& a) {
  if (a.kind == AxisValue::Kind::Range) return a.hi;
  if (a.kind == AxisValue::Kind::Levels) return *std::max_element(a.levels.begin(), a.levels.end());
  return a.value;
}
}  // namespace

void SuiteEnvironmentFactory::checkPerturbations() const {
  const Perturbations& pb = suite_.perturbations;
  const int max_steps = policy::Delays::kMaxPolicySteps * settings_.decimation;
  for (std::size_t i = 0; i < policies_.size(); ++i) {
    const policy::Delays& d = policies_[i]->spec.delays;
    // The same limit as a policy file's own delay (policy::checkDelays), on the sum a trial may draw.
    auto check = [&](const std::optional<AxisValue>& axis, int own, const char* key, const char* what) {
      if (!axis) return;
      const int total = own + static_cast<int>(largest(*axis));
      if (total > max_steps)
        throw Error(fmt::format("suite {}: perturbations.{}: policy '{}' has {} physics steps of {} delay of its own; "
                                "with up to {} added, {} is longer than {} policy steps ({} physics steps of {} per "
                                "policy step)",
                                suite_.file.string(), key, suite_.policies[i].name, own, what,
                                static_cast<int>(largest(*axis)), total, policy::Delays::kMaxPolicySteps, max_steps,
                                settings_.decimation));
    };
    check(pb.actuation_latency, d.actuation, "actuation_latency", "actuation");
    check(pb.observation_latency, d.observation, "observation_latency", "observation");
  }
  if (!pb.observation_noise) return;
  // A term written by hand that no policy observes would add nothing, silently.
  for (const auto& t : pb.observation_noise->terms) {
    if (t.from_default) continue;
    bool observed = false;
    std::string layouts;
    for (std::size_t i = 0; i < policies_.size(); ++i) {
      const auto& layout = policies_[i]->observation.layout();
      layouts += (layouts.empty() ? "" : ", ") + suite_.policies[i].name + ": " + layout.name;
      for (const auto& term : layout.terms) observed = observed || term.name == t.term;
    }
    if (!observed)
      throw ConfigError(t.file, t.line, t.key,
                        "no policy of the suite observes '" + t.term + "' (their layouts: " + layouts + ")");
  }
}

SuiteEnvironmentFactory::~SuiteEnvironmentFactory() = default;

SuiteEnvironmentFactory::Totals SuiteEnvironmentFactory::totals() const {
  std::lock_guard<std::mutex> lock(totals_mutex_);
  return totals_;
}

void SuiteEnvironmentFactory::addTotals(long long steps, double physics_seconds, double actuator_seconds) {
  std::lock_guard<std::mutex> lock(totals_mutex_);
  totals_.physics_steps += steps;
  totals_.physics_seconds += physics_seconds;
  totals_.actuator_seconds += actuator_seconds;
  ++totals_.episodes;
}

std::unique_ptr<Environment> SuiteEnvironmentFactory::makeEnvironment(const TrialSpec& trial) {
  return std::make_unique<Episode>(trial, *this);
}

TrialTrace traceTrial(SuiteEnvironmentFactory& factory, const TrialSpec& trial) {
  const Suite& suite = factory.suite();
  const auto& rc = factory.policyRobot(trial.policy_index).config;
  TrialTrace tr;
  tr.suite = suite.name;
  tr.key = trial.key;
  tr.policy = suite.policies[static_cast<std::size_t>(trial.policy_index)].name;
  tr.policy_dt = factory.settings().policyDt();
  for (const auto& f : rc.feet) tr.foot_names.push_back(f.name);
  tr.joint_names = rc.joint_order;
  // The runner's loop for a batch of one: results do not depend on the batch (runner.hpp).
  Episode env(trial, factory, &tr.steps);
  std::unique_ptr<BatchPolicy> policy = factory.makePolicy(trial.policy_index);
  policy->reset({0});
  VecX row(env.observationSize());
  MatX obs(1, env.observationSize()), actions;
  while (!env.done()) {
    env.observe(row);
    obs.row(0) = row.transpose();
    policy->act(obs, actions);
    env.act(actions.row(0).transpose());
  }
  tr.result = env.result();
  return tr;
}

std::unique_ptr<BatchPolicy> SuiteEnvironmentFactory::makePolicy(int policy_index) {
  return std::make_unique<PolicyAdapter>(policies_[static_cast<std::size_t>(policy_index)]->policy->clone(),
                                         suite_.batch_size);
}

const sim::WorldOptions& SuiteEnvironmentFactory::worldOptions(int variant_index) const {
  return variant_index < 0 ? settings_.world : variant_worlds_.at(static_cast<std::size_t>(variant_index));
}

sim::WorldOptions SuiteEnvironmentFactory::trialWorldOptions(const TrialSpec& trial,
                                                             const TrialPerturbation& drawn) const {
  sim::WorldOptions o = worldOptions(trial.variant_index);
  if (drawn.friction_ground) o.friction_ground = *drawn.friction_ground;
  if (drawn.payload_mass) {
    o.payload.mass = *drawn.payload_mass;
    o.payload.p_B = drawn.payload_offset_B;
  }
  if (drawn.motor_strength) o.motor_strength = *drawn.motor_strength;
  return o;
}

std::vector<std::string> SuiteEnvironmentFactory::variantParameters() const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < variant_worlds_.size(); ++i)
    out.push_back(fmt::format("{}: {} | {}", suite_.variants[i].name, sim::engineVersion(variant_worlds_[i].engine),
                              variant_worlds_[i].describe()));
  return out;
}

std::string SuiteEnvironmentFactory::simParameters() const {
  // The robot file is in the suite digest already; its contact definition changes what a policy
  // observes and when a target counts as reached, so the results say it in words too.
  std::string s = settings_.world.describe() +
                  fmt::format(" decimation={} robot={} ({}) foot_contact={}", settings_.decimation, robot_.config.name,
                              robot_.config.file.filename().string(),
                              robot_.config.foot_contact == robot::FootContact::Link ? "link" : "sphere");
  for (std::size_t i = 0; i < policies_.size(); ++i) {
    const auto& a = policies_[i]->actuator;
    // The LSTM network has no gains: printing the config's unused kp/kd defaults said it ran a PD law.
    const std::string effort = a.describeEffort(robot_.config.joint_order);
    if (a.type == "lstm")
      s += fmt::format(" | {}: actuator={} effort={}", suite_.policies[i].name, a.type, effort);
    else
      s += fmt::format(" | {}: actuator={} kp={} kd={} effort={}", suite_.policies[i].name, a.type, a.kp, a.kd, effort);
    // Only what differs from the plain robot, so that the line of a run without them is unchanged.
    const auto& jd = policies_[i]->joint_dynamics;
    if (jd.any()) s += " joint_dynamics=" + jd.describe(robot_.config.joint_order);
    const auto& d = policies_[i]->spec.delays;
    if (d.actuation > 0 || d.observation > 0)
      s += fmt::format(" delay=actuation {} observation {} physics steps", d.actuation, d.observation);
  }
  return s;
}

}  // namespace gecco::eval
