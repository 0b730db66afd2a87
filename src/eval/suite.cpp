#include "gecco/eval/suite.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "gecco/core/config.hpp"
#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/core/suggest.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/terrain/terrain.hpp"

namespace gecco::eval {
namespace fs = std::filesystem;

namespace {

/// Suite paths are relative to the suite file first, then to the project root.
fs::path resolveSuitePath(const ConfigNode& at, const std::string& p) {
  const fs::path local = at.resolvePath(p);
  if (pathExists(local)) return local;
  const fs::path in_project = findProjectFile(p);
  if (pathExists(in_project)) return in_project;
  at.fail("file '" + p + "' not found (looked in " + local.parent_path().string() + " and " +
          projectRoot().string() + ")");
}

/// A suite's terrain, by terrain::findTerrainFile's rule (a file beside the suite file first), its
/// miss named at the key that gave it.
std::string resolveTerrainSpec(const ConfigNode& at, const std::string& spec) {
  try {
    return terrain::findTerrainFile(spec, fs::path(at.file()).parent_path()).string();
  } catch (const ConfigError&) {
    throw;
  } catch (const Error& e) {
    at.fail(e.what());
  }
}

// The suite's planner keys whose default is the robot's (plan::robotPlannerDefaults).
const std::vector<std::string>& robotSizedPlannerKeys() {
  static const std::vector<std::string> keys{"step_length_min", "step_length_max", "stance_width", "stance_length",
                                             "base_height"};
  return keys;
}

/// `suite`'s planner with the robot-sized values of `robot`, except those the suite file gives.
plan::EvaluationPlannerParams plannerFor(const Suite& suite, const robot::Robot& robot) {
  plan::EvaluationPlannerParams p = plan::robotPlannerDefaults(robot, suite.planner);
  auto given = [&](const char* key) {
    return std::find(suite.planner_keys.begin(), suite.planner_keys.end(), key) != suite.planner_keys.end();
  };
  if (given("step_length_min")) p.step_length_min = suite.planner.step_length_min;
  if (given("step_length_max")) p.step_length_max = suite.planner.step_length_max;
  if (given("stance_width")) p.stance_width = suite.planner.stance_width;
  if (given("stance_length")) p.stance_length = suite.planner.stance_length;
  if (given("base_height")) p.base_height = suite.planner.base_height;
  return p;
}

std::string fileDigest(const fs::path& p) {
  if (!pathExists(p)) return "missing";
  return fmt::format("{:016x}", hashString(readTextFile(p)));
}

}  // namespace

std::size_t totalTrials(const Suite& s) {
  return s.terrains.size() * s.policies.size() * std::max<std::size_t>(1, s.variants.size()) *
         std::max<std::size_t>(1, s.levels.size()) * std::size_t(std::max(0, s.num_seeds)) *
         std::size_t(std::max(0, s.trials_per_seed));
}

namespace {

// Empty when the run fits kMaxTrialsPerRun. The counts are each bounded (seeds <= 1000, trials <=
// 10^6, terrains and policies by the file's length), so the product fits 64 bits.
std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::string runSizeProblem(const Suite& s) {
  const std::size_t n = totalTrials(s);
  if (n <= kMaxTrialsPerRun) return "";
  const std::string variants = s.variants.empty() ? "" : fmt::format(" x {} physics variants", s.variants.size());
  const std::string levels = s.levels.empty() ? "" : fmt::format(" x {} perturbation levels", s.levels.size());
  return fmt::format("the suite asks for {} terrains x {} policies{}{} x {} seeds x {} trials = {} trials; the limit is "
                     "{} per run (about 1 KB of memory each; see eval/suite.hpp): split it into several suites",
                     s.terrains.size(), s.policies.size(), variants, levels, s.num_seeds, s.trials_per_seed, n,
                     kMaxTrialsPerRun);
}

}  // namespace

Suite loadSuite(const fs::path& file) {
  const ConfigNode cfg = ConfigNode::loadFile(file);
  cfg.allowKeys({"name", "seed", "seeds", "trials", "robot", "terrains", "policies", "success_distance",
                 "time_limit", "stall_time", "start_xy_jitter", "start_yaw_jitter",
                 "out_of_course_margin", "batch_size", "solver_iterations", "planner", "velocity_command",
                 "engine", "physics_variants", "physics_reference", "perturbations", "search"});
  Suite s;
  s.file = file;
  s.name = cfg.getString("name");
  s.seed = static_cast<std::uint64_t>(cfg.getInt("seed", 0, 0));
  s.num_seeds = static_cast<int>(cfg.getInt("seeds", 3, 1, 1000));
  s.trials_per_seed = static_cast<int>(cfg.getInt("trials", 500, 1, 1000000));
  s.robot = cfg.has("robot") ? resolveSuitePath(cfg.at("robot"), cfg.getString("robot"))
                             : findProjectFile("robots/anymal_c/robot.yaml");
  // Before the planner: block, whose keys override the robot's values and are bounded by them.
  s.planner = plan::robotPlannerDefaults(robot::loadRobot(s.robot));
  s.success_distance = cfg.getDouble("success_distance", 5.0, 0.1, 1000.0);
  s.time_limit = cfg.getDouble("time_limit", 60.0, 0.1, 3600.0);
  s.stall_time = cfg.getDouble("stall_time", 8.0, 0.1, 3600.0);
  s.start_xy_jitter = cfg.getDouble("start_xy_jitter", 0.05, 0.0, 1.0);
  s.start_yaw_jitter = cfg.getDouble("start_yaw_jitter", 0.05, 0.0, 3.2);
  s.out_of_course_margin = cfg.getDouble("out_of_course_margin", 1.0, 0.0, 100.0);
  s.batch_size = static_cast<int>(cfg.getInt("batch_size", 16, 1, 4096));
  if (cfg.has("engine")) {
    const std::string e = cfg.getString("engine");
    const auto engine = sim::engineFromName(e);
    if (!engine)
      cfg.at("engine").fail("unknown engine '" + e + "'" + didYouMean(e, sim::engineNames()) + " (known: " +
                            joined(sim::engineNames()) + ")");
    s.engine = *engine;
  }
  s.solver_iterations = static_cast<int>(cfg.getInt("solver_iterations", -1, -1, 1000));
  if (s.solver_iterations > 0 && s.engine != sim::Engine::Bullet)
    cfg.at("solver_iterations")
        .fail(fmt::format("solver_iterations is a Bullet option; engine {} does not have it", sim::engineName(s.engine)));

  if (auto pv = cfg.find("physics_variants")) {
    // One physics per variant: a suite-wide engine or solver setting would be a second place to say it.
    for (const char* k : {"engine", "solver_iterations"})
      if (cfg.has(k))
        cfg.at(k).fail(std::string(k) + " cannot be given with physics_variants: set it in each variant");
    if (!pv->isMap() || pv->size() == 0) pv->fail("expected a map of variant name: {engine: ..., options}");
    for (const std::string& name : pv->keys()) s.variants.push_back(readPhysicsVariant(name, pv->at(name)));
    if (cfg.has("physics_reference")) {
      const std::string ref = cfg.getString("physics_reference");
      std::vector<std::string> names;
      for (const auto& v : s.variants) names.push_back(v.name);
      const auto it = std::find(names.begin(), names.end(), ref);
      if (it == names.end())
        cfg.at("physics_reference")
            .fail("the reference variant '" + ref + "' is not in physics_variants" + didYouMean(ref, names) +
                  " (listed: " + joined(names) + ")");
      s.reference_variant = static_cast<int>(it - names.begin());
    }
  } else if (cfg.has("physics_reference")) {
    cfg.at("physics_reference").fail("physics_reference needs a physics_variants: list");
  }

  if (auto pb = cfg.find("perturbations")) {
    s.perturbations = readPerturbations(*pb);
    s.levels = s.perturbations.levelLabels();
    // Levels multiply the run; a cross product of long lists can pass the trial limit on its own.
    if (s.perturbations.levelCount() > 10000) pb->fail(fmt::format("{} levels (the cross product of every axis with "
                                                                    "levels:); at most 10000", s.perturbations.levelCount()));
  }
  if (auto sb = cfg.find("search")) s.search = readLevelSearch(*sb, s);

  if (auto p = cfg.find("planner")) {
    s.planner_given = true;
    p->allowKeys({"gait", "step_length_min", "step_length_max", "stance_width", "duration",
                  "initial_duration", "edge_margin", "base_height", "radius", "stance_length"});
    auto& pl = s.planner;
    for (const std::string& k : robotSizedPlannerKeys())
      if (p->has(k)) s.planner_keys.push_back(k);
    if (p->has("gait")) {
      try {
        pl.gait = plan::gaitFromName(p->getString("gait"));
      } catch (const Error& e) {
        p->at("gait").fail(e.what());
      }
    }
    pl.step_length_min = p->getDouble("step_length_min", pl.step_length_min, 0.01, 1.0);
    pl.step_length_max = p->getDouble("step_length_max", pl.step_length_max, pl.step_length_min, 1.0);
    pl.stance_width = p->getDouble("stance_width", pl.stance_width, 0.0, 1.0);
    pl.stance_length = p->getDouble("stance_length", pl.stance_length, 0.1, 2.0);
    pl.duration = static_cast<int>(p->getInt("duration", pl.duration, 1, 1000));
    pl.initial_duration = static_cast<int>(p->getInt("initial_duration", pl.initial_duration, 1, 10000));
    pl.edge_margin = p->getDouble("edge_margin", pl.edge_margin, 0.0, 0.5);
    pl.base_height = p->getDouble("base_height", pl.base_height, 0.1, 2.0);
    pl.radius = p->getDouble("radius", pl.radius, 0.001, 1.0);
  }
  if (auto c = cfg.find("velocity_command")) {
    c->allowKeys({"speed", "heading_stiffness", "max_yaw_rate", "lateral_gain", "max_lateral_speed"});
    auto& cm = s.command;
    cm.speed = c->getDouble("speed", cm.speed, -5.0, 5.0);
    cm.heading_stiffness = c->getDouble("heading_stiffness", cm.heading_stiffness, 0.0, 100.0);
    cm.max_yaw_rate = c->getDouble("max_yaw_rate", cm.max_yaw_rate, 0.0, 100.0);
    cm.lateral_gain = c->getDouble("lateral_gain", cm.lateral_gain, 0.0, 100.0);
    cm.max_lateral_speed = c->getDouble("max_lateral_speed", cm.max_lateral_speed, 0.0, 10.0);
  }

  const ConfigNode terrains = cfg.at("terrains");
  if (!terrains.isSequence() || terrains.size() == 0) terrains.fail("expected a non-empty list of terrains");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < terrains.size(); ++i) {
    const ConfigNode t = terrains[i];
    SuiteTerrain st;
    if (t.isMap()) {
      t.allowKeys({"name", "spec"});
      st.name = t.getString("name");
      st.spec = resolveTerrainSpec(t.at("spec"), t.getString("spec"));
    } else {
      st.name = terrain::terrainName(t.asString());
      st.spec = resolveTerrainSpec(t, t.asString());
    }
    if (!seen.insert(st.name).second) t.fail("terrain '" + st.name + "' is listed twice");
    s.terrains.push_back(st);
  }

  const ConfigNode policies = cfg.at("policies");
  if (!policies.isMap() || policies.size() == 0) policies.fail("expected a map of policy name: file");
  for (const std::string& name : policies.keys()) {
    const ConfigNode p = policies.at(name);
    s.policies.push_back({name, resolveSuitePath(p, p.asString()), {}});
  }
  if (const std::string over = runSizeProblem(s); !over.empty()) (cfg.has("trials") ? cfg.at("trials") : cfg).fail(over);
  return s;
}

namespace {

std::vector<std::string> policyNames(const Suite& suite) {
  std::vector<std::string> names;
  for (const auto& p : suite.policies) names.push_back(p.name);
  return names;
}

/// "name=value" of a repeatable flag; both parts must be non-empty.
std::pair<std::string, std::string> splitAssignment(const std::string& flag, const std::string& arg,
                                                    const std::string& what) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size())
    throw Error(flag + " " + arg + ": expected NAME=" + what);
  return {arg.substr(0, eq), arg.substr(eq + 1)};
}

SuitePolicy& namedPolicy(Suite& suite, const std::string& flag, const std::string& arg, const std::string& name) {
  for (auto& p : suite.policies)
    if (p.name == name) return p;
  throw Error(flag + " " + arg + ": the suite " + suite.file.string() + " has no policy named '" + name + "'" +
              didYouMean(name, policyNames(suite)) + " (it has: " + joined(policyNames(suite)) + ")");
}

template <typename T>
T checkedCount(const std::optional<T>& v, T current, T lo, T hi, const char* flag) {
  if (!v) return current;
  if (!(*v >= lo && *v <= hi))
    throw Error(fmt::format("{} {}: must be between {} and {}", flag, *v, lo, hi));
  return *v;
}

}  // namespace

void applyOverrides(Suite& suite, const SuiteOverrides& o) {
  for (const std::string& p : o.policies) {
    if (p.find('=') == std::string::npos) {
      // The old meaning ("keep only this one") silently dropped the suite's other policies.
      throw Error("--policy " + p + ": expected NAME=path.yaml (to run only the suite's '" + p + "', use --only " +
                  p + ")");
    }
    // Not a structured binding: the lambda below captures the name (C++17 cannot capture one).
    const auto assignment = splitAssignment("--policy", p, "path.yaml");
    const std::string& name = assignment.first;
    const std::string& path = assignment.second;
    const fs::path f = findProjectFile(path);
    if (!isRegularFile(f)) throw Error("--policy " + p + ": policy file '" + path + "' not found");
    auto it = std::find_if(suite.policies.begin(), suite.policies.end(),
                           [&](const SuitePolicy& sp) { return sp.name == name; });
    if (it != suite.policies.end()) *it = SuitePolicy{name, f, {}};
    else suite.policies.push_back({name, f, {}});
  }
  for (const std::string& c : o.checkpoints) {
    const auto [name, path] = splitAssignment("--checkpoint", c, "model.onnx");
    SuitePolicy& sp = namedPolicy(suite, "--checkpoint", c, name);
    const fs::path f = fs::absolute(path);
    if (!isRegularFile(f)) throw Error("--checkpoint " + c + ": checkpoint file '" + path + "' not found");
    sp.checkpoint = f;
  }
  if (!o.only.empty()) {
    std::set<std::string> keep;
    for (const std::string& n : o.only) {
      if (n.empty()) throw Error("--only: empty policy name");
      keep.insert(namedPolicy(suite, "--only", n, n).name);
    }
    std::vector<SuitePolicy> out;
    for (const auto& p : suite.policies)
      if (keep.count(p.name)) out.push_back(p);
    suite.policies = out;
  }
  if (!o.terrains.empty()) {
    suite.terrains.clear();
    std::set<std::string> seen;
    for (const std::string& t : o.terrains) {
      SuiteTerrain st;
      st.name = terrain::terrainName(t);
      try {
        st.spec = terrain::findTerrainFile(t).string();
      } catch (const Error& e) {
        throw Error("--terrain " + t + ": " + e.what());
      }
      if (!seen.insert(st.name).second) throw Error("--terrain " + t + ": terrain '" + st.name + "' is given twice");
      suite.terrains.push_back(st);
    }
  }
  if (!o.engine.empty()) {
    if (!suite.variants.empty())
      throw Error("--engine " + o.engine + ": the suite " + suite.file.string() +
                  " lists physics_variants, each with its engine");
    const auto engine = sim::engineFromName(o.engine);
    if (!engine)
      throw Error("--engine " + o.engine + ": unknown engine" + didYouMean(o.engine, sim::engineNames()) +
                  " (known: " + joined(sim::engineNames()) + ")");
    if (suite.solver_iterations > 0 && *engine != sim::Engine::Bullet)
      throw Error(fmt::format("--engine {}: the suite sets solver_iterations, a Bullet option that {} does not have",
                              o.engine, o.engine));
    suite.engine = *engine;
  }
  if (!o.robot.empty()) {
    const fs::path f = findProjectFile(o.robot);
    if (!isRegularFile(f)) throw Error("--robot " + o.robot + ": robot file not found");
    suite.robot = f;
    suite.planner = plannerFor(suite, robot::loadRobot(f));
    if (suite.planner.step_length_max < suite.planner.step_length_min)
      throw Error(fmt::format("--robot {}: with its planner: values under the suite's planner: keys, step_length_max "
                              "{} is below step_length_min {}",
                              o.robot, suite.planner.step_length_max, suite.planner.step_length_min));
  }
  // The same bounds as the suite file's keys (loadSuite).
  suite.trials_per_seed = checkedCount(o.trials_per_seed, suite.trials_per_seed, 1, 1000000, "--trials");
  suite.num_seeds = checkedCount(o.num_seeds, suite.num_seeds, 1, 1000, "--seeds");
  suite.batch_size = checkedCount(o.batch_size, suite.batch_size, 1, 4096, "--batch");
  suite.time_limit = checkedCount(o.time_limit, suite.time_limit, 0.1, 3600.0, "--time-limit");
  if (const std::string over = runSizeProblem(suite); !over.empty())
    throw Error("--trials/--seeds/--terrain/--policy: " + over);
}

std::string Suite::canonicalText() const {
  // Batch size is deliberately absent: results do not depend on it.
  std::string s = fmt::format(
      "name: {}\nseed: {}\nseeds: {}\ntrials: {}\nsuccess_distance: {:.17g}\ntime_limit: {:.17g}\n"
      "stall_time: {:.17g}\nstart_xy_jitter: {:.17g}\nstart_yaw_jitter: {:.17g}\n"
      "out_of_course_margin: {:.17g}\nsolver_iterations: {}\nrobot: {}\n",
      name, seed, num_seeds, trials_per_seed, success_distance, time_limit, stall_time, start_xy_jitter,
      start_yaw_jitter, out_of_course_margin, solver_iterations, fileDigest(robot));
  s += fmt::format(
      "planner: {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} "
      "{:.17g}\n",
      plan::gaitName(planner.gait), planner.step_length_min, planner.step_length_max, planner.stance_width,
      planner.stance_length, planner.base_height, planner.duration, planner.initial_duration,
      planner.edge_margin, planner.search_radius, planner.max_step_height, planner.max_body_distance,
      planner.contact_height, planner.radius);
  s += fmt::format("velocity_command: {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", command.speed,
                   command.heading_stiffness, command.max_yaw_rate, command.lateral_gain,
                   command.max_lateral_speed);
  // Only a second engine is written, so that every Bullet suite keeps the digest its results carry.
  if (engine != sim::Engine::Bullet) s += fmt::format("engine: {}\n", sim::engineName(engine));
  // Only with variants, so that every suite without them keeps its digest. Each variant's full
  // parameter line, so that a changed default (not only a changed override) changes the digest.
  if (!variants.empty()) {
    s += fmt::format("physics_variants: reference {}\n", variants[static_cast<std::size_t>(reference_variant)].name);
    for (const auto& v : variants) s += fmt::format("  - {}: {}\n", v.name, v.options.describe());
  }
  // Only with perturbations, so that every suite without them keeps its digest.
  if (perturbations.any()) {
    s += "perturbations:\n";
    for (const auto& line : perturbations.describe()) s += "  - " + line + "\n";
  }
  s += "terrains:\n";
  for (const auto& t : terrains) s += fmt::format("  - {}: {}\n", t.name, fileDigest(t.spec));
  s += "policies:\n";
  for (const auto& p : policies) {
    s += fmt::format("  - {}: {}", p.name, fileDigest(p.file));
    // Only with an override, so that the digest of every run without one is unchanged.
    if (!p.checkpoint.empty()) s += fmt::format(" checkpoint {}", fileDigest(p.checkpoint));
    if (!p.made_in_code.empty()) s += " made in code by " + p.made_in_code;
    s += "\n";
  }
  return s;
}

std::string Suite::digest() const { return fmt::format("{:016x}", hashString(canonicalText())); }

std::vector<TrialSpec> enumerateTrials(const Suite& suite) {
  std::vector<TrialSpec> out;
  out.reserve(totalTrials(suite));
  // Without variants (levels) one pass with index -1, so that ordinals (and so shards) are as before.
  const int n_variants = std::max<int>(1, static_cast<int>(suite.variants.size()));
  const int n_levels = std::max<int>(1, static_cast<int>(suite.levels.size()));
  for (std::size_t t = 0; t < suite.terrains.size(); ++t) {
    for (std::size_t p = 0; p < suite.policies.size(); ++p) {
      for (int v = 0; v < n_variants; ++v) {
      for (int l = 0; l < n_levels; ++l) {
      for (int s = 0; s < suite.num_seeds; ++s) {
        for (int i = 0; i < suite.trials_per_seed; ++i) {
          TrialSpec spec;
          spec.key = TrialKey{suite.seed, suite.terrains[t].name, static_cast<std::uint32_t>(s),
                              static_cast<std::uint32_t>(i)};
          spec.terrain_index = static_cast<int>(t);
          spec.policy_index = static_cast<int>(p);
          spec.variant_index = suite.variants.empty() ? -1 : v;
          spec.level_index = suite.levels.empty() ? -1 : l;
          spec.ordinal = out.size();
          out.push_back(std::move(spec));
        }
      }
      }
      }
    }
  }
  return out;
}

std::vector<TrialSpec> shardTrials(const std::vector<TrialSpec>& all, const Shard& shard) {
  std::vector<TrialSpec> out;
  for (const auto& t : all)
    if (shard.owns(t.ordinal)) out.push_back(t);
  return out;
}

}  // namespace gecco::eval
