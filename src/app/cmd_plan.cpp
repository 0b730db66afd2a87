// gecco-bench plan show | check: the fixed evaluation planner (or a user's plan file) on a terrain.
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "command.hpp"
#include "gecco/core/error.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/eval/episode.hpp"
#include "gecco/eval/plan_reach.hpp"
#include "gecco/core/log.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/plan/evaluation_planner.hpp"
#include "gecco/plan/plan_io.hpp"
#include "gecco/render/side_view.hpp"
#include "gecco/terrain/preview.hpp"
#include "gecco/terrain/terrain.hpp"

namespace gecco::app {
namespace {

struct ShowArgs {
  std::string terrain;
  std::string suite = "bench/paper.yaml";
  std::optional<std::uint64_t> suite_seed;  // the suite's seed when not given
  std::uint32_t seed_index = 0;
  std::uint32_t trial = 0;
  std::string png, json, yaml, plan_file, gait;  // gait: the suite's when empty
  double ppm = 150.0;
  bool labels = true;
};

// The plan of one trial of a suite, made as the trial's episode makes it (eval::trialPlan): the
// suite's planner, seed, start jitter and robot feet. Any terrain can be drawn with the suite's
// planner; a terrain of the suite is that suite's trial.
void notePlannerDefaults(const eval::Suite& suite);

void show(const ShowArgs& a) {
  eval::Suite suite = eval::loadSuite(findProjectFile(a.suite));
  if (a.gait.empty() && a.plan_file.empty()) notePlannerDefaults(suite);
  eval::SuiteOverrides ov;
  ov.terrains = {a.terrain};
  eval::applyOverrides(suite, ov);
  if (a.suite_seed) suite.seed = *a.suite_seed;
  if (!a.gait.empty()) suite.planner.gait = plan::gaitFromName(a.gait);
  const terrain::TerrainSpec spec = terrain::loadTerrainSpec(suite.terrains.front().spec);
  const TrialKey key{suite.seed, suite.terrains.front().name, a.seed_index, a.trial};
  const terrain::Terrain tr = terrain::generate(spec, key);
  plan::ContactPlan p;
  std::string what;
  if (!a.plan_file.empty()) {
    p = plan::loadPlan(a.plan_file);
    what = a.plan_file;
  } else {
    std::vector<std::string> feet;
    for (const auto& f : robot::loadRobotConfig(suite.robot).feet) feet.push_back(f.name);
    p = eval::trialPlan(suite, key, tr, feet);
    what = fmt::format("suite {} evaluation plan, {}, step {:.4f} m", suite.name, plan::gaitName(suite.planner.gait),
                       plan::drawStepLength(key, suite.planner));
  }
  double reach = 0.0;
  if (!p.stages.empty() && p.stages.back().base) reach = plan::courseProgress(tr.course, p.stages.back().base->p_W);
  std::printf("%s (%s): %s: %zu stages, %zu feet, last base target %.3f m along the course\n", tr.name.c_str(),
              key.str().c_str(), what.c_str(), p.stages.size(), p.numFeet(), reach);
  if (!a.json.empty()) plan::savePlan(p, a.json);
  if (!a.yaml.empty()) plan::savePlan(p, a.yaml);
  if (a.png.empty()) return;

  terrain::PreviewOptions o;
  o.pixels_per_metre = a.ppm;
  o.title = tr.name + " " + key.str() + ": " + what;
  terrain::PreviewCanvas canvas(tr, o);
  // Base targets as a white path, footholds as dots in the foot's colour with the stage that
  // commands them (a foot that stays put is drawn once).
  for (std::size_t s = 1; s < p.stages.size(); ++s)
    if (p.stages[s].base && p.stages[s - 1].base)
      canvas.drawLine(Vec2(p.stages[s - 1].base->p_W.x(), p.stages[s - 1].base->p_W.y()),
                      Vec2(p.stages[s].base->p_W.x(), p.stages[s].base->p_W.y()), terrain::Rgb{255, 255, 255}, 1);
  for (std::size_t s = 0; s < p.stages.size(); ++s)
    for (std::size_t i = 0; i < p.numFeet(); ++i) {
      const auto& t = p.stages[s].feet[i];
      if (s > 0 && t.center_W == p.stages[s - 1].feet[i].center_W) continue;
      const Vec2 c(t.center_W.x(), t.center_W.y());
      // The render module's colours: a foot looks the same here, in a trial's side view and its video.
      const auto col = render::footColor(p.foot_names[i]);
      canvas.drawCircle(c, 0.022, col, true);
      if (t.mode == plan::ContactMode::Manipulation) canvas.drawCircle(c, t.radius, col, false);
      if (a.labels) canvas.drawText(c + Vec2(0.02, (i % 2 ? -0.05 : 0.03)), std::to_string(s), col, 0.3);
    }
  // Legend.
  Vec2 at(tr.course.start.x() - 0.9, tr.course.start.y() - 0.75);
  for (const auto& n : p.foot_names) {
    canvas.drawCircle(at, 0.03, render::footColor(n), true);
    canvas.drawText(at + Vec2(0.05, -0.02), n, render::footColor(n), 0.35);
    at.y() -= 0.12;
  }
  canvas.writePng(a.png);
  std::printf("-> %s\n", a.png.c_str());
}

// A suite without `planner:` gets the default evaluation planner (docs/terrains_and_plans.md: the
// single-step gait, not the trot every shipped suite sets): said once, so it is a choice, not a surprise.
void notePlannerDefaults(const eval::Suite& suite) {
  if (suite.planner_given) return;
  log::info("suite {} has no planner: block: its plans are the default evaluation planner's ({} gait, step {:.2f}-{:.2f} m; "
            "docs/terrains_and_plans.md)",
            suite.name, plan::gaitName(suite.planner.gait), suite.planner.step_length_min, suite.planner.step_length_max);
}

// The suite with the command line's terrain, seed and trial overrides.
eval::Suite suiteWithOverrides(const std::string& file, const std::vector<std::string>& terrains, int seeds,
                               int trials) {
  eval::Suite suite = eval::loadSuite(findProjectFile(file));
  notePlannerDefaults(suite);
  eval::SuiteOverrides o;
  o.terrains = terrains;
  if (seeds > 0) o.num_seeds = seeds;
  if (trials > 0) o.trials_per_seed = trials;
  eval::applyOverrides(suite, o);
  return suite;
}

// Opened once everything is computed, so that bad input leaves no empty file behind; closed and
// checked at the end. An empty path: no file.
std::ofstream openCsv(const std::string& path, const char* header) {
  std::ofstream csv;
  if (path.empty()) return csv;
  csv.open(path);
  if (!csv) throw Error("cannot write " + path);
  csv << header;
  return csv;
}

void closeCsv(std::ofstream& csv, const std::string& path) {
  if (!csv.is_open()) return;
  csv.close();
  if (!csv) throw Error("writing " + path + " failed");
}

struct ReachArgs {
  std::string suite, csv;
  std::vector<std::string> terrains;
  int seeds = -1, trials = -1, threads = 2;
  double stance_length = -1.0;
};

// Every trial's evaluation plan of a suite, checked stage by stage for a base pose that reaches all
// four target regions with the robot clear of the terrain (eval::PlanReachChecker).
int reach(const ReachArgs& a) {
  eval::Suite suite = suiteWithOverrides(a.suite, a.terrains, a.seeds, a.trials);
  if (a.stance_length > 0) suite.planner.stance_length = a.stance_length;
  const robot::Robot robot = robot::loadRobot(suite.robot);
  std::printf("plan reach: suite %s, planner stance %.4f x %.3f m, step %.2f-%.2f m, %d x %d trials per terrain\n",
              suite.name.c_str(), suite.planner.stance_length, suite.planner.stance_width,
              suite.planner.step_length_min, suite.planner.step_length_max, suite.num_seeds, suite.trials_per_seed);
  const auto all = eval::checkSuitePlans(suite, robot, a.threads);
  std::ofstream csv = openCsv(a.csv, "terrain,seed,trial,stage,progress,reachable,pitch,height,fore_aft,legs_out_of_reach\n");
  auto median = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  for (std::size_t ti = 0; ti < suite.terrains.size(); ++ti) {
    int trials = 0, trials_bad = 0;
    long stages = 0, bad = 0;
    std::vector<double> first, first_progress;
    std::map<std::string, int> legs;
    for (const auto& r : all) {
      if (r.terrain_index != static_cast<int>(ti)) continue;
      ++trials;
      stages += static_cast<long>(r.reach.stages.size());
      bad += r.reach.unreachable();
      if (const int f = r.reach.firstUnreachable(); f >= 0) {
        ++trials_bad;
        first.push_back(f);
        first_progress.push_back(r.progress[static_cast<std::size_t>(f)]);
      }
      for (std::size_t k = 0; k < r.reach.stages.size(); ++k) {
        const auto& sr = r.reach.stages[k];
        std::string out;
        for (int leg : sr.legs_out_of_reach) {
          const std::string& name = robot.config.feet[static_cast<std::size_t>(leg)].name;
          ++legs[name];
          out += (out.empty() ? "" : " ") + name;
        }
        if (csv.is_open())
          csv << suite.terrains[ti].name << ',' << r.seed << ',' << r.trial << ',' << k << ',' << r.progress[k] << ','
              << sr.reachable << ',' << sr.pitch << ',' << sr.height << ',' << sr.fore_aft << ',' << out << '\n';
      }
    }
    std::printf("  %-22s %4d trials, %6ld stages: %5ld unreachable (%5.1f %%), in %d trials (%5.1f %%)",
                suite.terrains[ti].name.c_str(), trials, stages, bad, stages ? 100.0 * bad / stages : 0.0, trials_bad,
                trials ? 100.0 * trials_bad / trials : 0.0);
    if (trials_bad > 0) {
      std::printf("; the first at stage %.0f, %.2f m along the course (medians)", median(first), median(first_progress));
      std::string l;
      for (const auto& [name, c] : legs) l += " " + name + " " + std::to_string(c);
      if (!l.empty()) std::printf("; out of reach on their own:%s", l.c_str());
    }
    std::printf("\n");
  }
  closeCsv(csv, a.csv);
  return 0;
}

struct SupportArgs {
  std::string suite, csv;
  std::vector<std::string> terrains;
  int seeds = -1, trials = -1, threads = 2;
  double effort = -1.0, friction = 0.8, max_pitch = 0.9, max_leg = 0.0;
};

// Every trot stage of a suite's plans: can the diagonal that stands while the other steps hold
// the robot still within the actuators' torque (eval::PlanReachChecker::checkSupport)?
int support(const SupportArgs& a) {
  const eval::Suite suite = suiteWithOverrides(a.suite, a.terrains, a.seeds, a.trials);
  const robot::Robot robot = robot::loadRobot(suite.robot);
  eval::SupportLimits lim;
  lim.effort_limit = a.effort > 0 ? a.effort : robot.config.actuator.effort_limit;
  lim.friction = a.friction;
  lim.max_pitch = a.max_pitch;
  lim.max_leg = a.max_leg;
  std::printf("plan support: suite %s, %s gait, effort limit %.1f N m, friction %.2f, pitch within %.2f rad, "
              "standing legs %s, %d x %d trials per terrain\n",
              suite.name.c_str(), plan::gaitName(suite.planner.gait), lim.effort_limit, lim.friction, lim.max_pitch,
              lim.max_leg > 0 ? ("at most " + std::to_string(lim.max_leg).substr(0, 5) + " m hip to foot").c_str()
                              : "within their reach",
              suite.num_seeds, suite.trials_per_seed);
  const auto all = eval::checkSuiteSupport(suite, robot, a.threads, lim);
  std::ofstream csv = openCsv(a.csv,
                             "terrain,seed,trial,stage,progress,applicable,balanced,feasible,torque_ratio,worst_joint,"
                             "hind_share,pitch,height,fore_aft,lateral,stepping_reach,torque_ratio_reaching\n");
  auto quantile = [](std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
  };
  for (std::size_t ti = 0; ti < suite.terrains.size(); ++ti) {
    int trials = 0, trials_ok = 0;
    long applicable = 0, unbalanced = 0, infeasible = 0;
    std::vector<double> ratios, first_bad;
    std::map<std::string, int> worst;
    for (const auto& r : all) {
      if (r.terrain_index != static_cast<int>(ti)) continue;
      ++trials;
      int first = -1;
      for (std::size_t k = 0; k < r.stages.size(); ++k) {
        const auto& s = r.stages[k];
        if (csv.is_open()) {
          csv << suite.terrains[ti].name << ',' << r.seed << ',' << r.trial << ',' << k << ',' << r.progress[k] << ','
              << s.applicable << ',' << s.balanced << ',' << s.feasible() << ',' << s.torque_ratio << ','
              << (s.worst_joint >= 0 ? robot.config.joint_order[static_cast<std::size_t>(s.worst_joint)] : "") << ','
              << s.hind_share << ',' << s.pitch << ',' << s.height << ',' << s.fore_aft << ',' << s.lateral << ','
              << s.stepping_reach << ',' << s.torque_ratio_reaching << '\n';
        }
        if (!s.applicable) continue;
        ++applicable;
        if (!s.balanced) ++unbalanced;
        else ratios.push_back(s.torque_ratio);
        if (!s.feasible()) {
          ++infeasible;
          if (first < 0) first = static_cast<int>(k);
        }
        if (s.balanced && s.worst_joint >= 0) ++worst[robot.config.joint_order[static_cast<std::size_t>(s.worst_joint)]];
      }
      if (first < 0) ++trials_ok;
      else first_bad.push_back(r.progress[static_cast<std::size_t>(first)]);
    }
    std::printf("  %-22s %4d trials, %6ld trot stages: %5ld not holdable (%5.1f %%; %ld with no balanced pose), "
                "every stage holdable in %d trials (%5.1f %%); best torque / limit median %.2f, 90 %% %.2f, max %.2f",
                suite.terrains[ti].name.c_str(), trials, applicable, infeasible,
                applicable ? 100.0 * infeasible / applicable : 0.0, unbalanced, trials_ok,
                trials ? 100.0 * trials_ok / trials : 0.0, quantile(ratios, 0.5), quantile(ratios, 0.9),
                quantile(ratios, 1.0));
    if (!first_bad.empty()) std::printf("; the first not holdable %.2f m along the course (median)", quantile(first_bad, 0.5));
    std::string w;
    for (const auto& [name, c] : worst) w += " " + name + " " + std::to_string(c);
    if (!w.empty()) std::printf("; joint that sets the ratio:%s", w.c_str());
    std::printf("\n");
  }
  closeCsv(csv, a.csv);
  return 0;
}

RegisterCommand reg(40, [](CLI::App& root) {
  auto* pl = root.add_subcommand("plan", "Contact plans: the fixed evaluation planner, plan files");
  pl->require_subcommand(1);

  auto a = std::make_shared<ShowArgs>();
  auto* s = pl->add_subcommand("show", "A trial's evaluation plan (or --plan file) drawn on the terrain preview");
  s->add_option("terrain", a->terrain, "Terrain name (see 'terrain list') or a terrain .yaml file")->required();
  s->add_option("--suite", a->suite, "Suite whose planner, seed and robot make the plan")->capture_default_str();
  s->add_option("--seed", a->seed_index, "Seed index (0-based), the record's \"seed\", as in `trace`")
      ->capture_default_str();
  s->add_option("--trial", a->trial, "Trial index (0-based), the record's \"trial\", as in `trace`")
      ->capture_default_str();
  s->add_option_function<std::uint64_t>("--suite-seed", [a](const std::uint64_t& v) { a->suite_seed = v; },
                                        "Suite seed of the trial key (default: the suite's)");
  s->add_option("--png", a->png, "Write the footholds on the terrain preview (PNG)");
  s->add_option("--json", a->json, "Save the plan as JSON");
  s->add_option("--yaml", a->yaml, "Save the plan as YAML");
  s->add_option("--plan", a->plan_file, "Draw this plan file (.json/.yaml) instead of planning");
  s->add_option("--gait", a->gait, "Evaluation gait replacing the suite's: single_step, trot, pace, bound, pronk");
  s->add_option("--ppm", a->ppm, "Pixels per metre")->capture_default_str()->check(CLI::PositiveNumber);
  s->add_flag_callback("--no-labels", [a] { a->labels = false; }, "Do not print stage numbers");
  s->callback([a] { show(*a); });

  auto r = std::make_shared<ReachArgs>();
  auto* rc = pl->add_subcommand(
      "reach", "Can the robot stand on a suite's plans? Per stage: is there a base pose reaching all four target "
               "regions with the base clear of the terrain (a necessary condition for any policy)");
  rc->add_option("suite", r->suite, "Suite file (bench/paper.yaml, bench/smoke.yaml)")->required();
  rc->add_option("--terrain", r->terrains, "Terrain names or files (default: the suite's)");
  rc->add_option("--seeds", r->seeds, "Seeds (default: the suite's)")->check(CLI::PositiveNumber);
  rc->add_option("--trials", r->trials, "Trials per seed (default: the suite's)")->check(CLI::PositiveNumber);
  rc->add_option("--stance-length", r->stance_length, "Planner fore-aft stance, m (default: the suite's)")
      ->check(CLI::Range(0.1, 2.0));
  rc->add_option("-j,--threads", r->threads, "Worker threads")->capture_default_str()->check(CLI::PositiveNumber);
  rc->add_option("--csv", r->csv, "Write one row per stage (reachable, the pose found, legs out of reach)");
  rc->callback([r] { exitCode() = reach(*r); });

  auto sp = std::make_shared<SupportArgs>();
  auto* su = pl->add_subcommand(
      "support", "Can a trot's standing diagonal hold the robot? Per trot stage: the base pose whose two standing "
                 "feet hold the robot still with the smallest largest joint torque (quasi-static)");
  su->add_option("suite", sp->suite, "Suite file (bench/paper.yaml, bench/stairs_sweep.yaml)")->required();
  su->add_option("--terrain", sp->terrains, "Terrain names or files (default: the suite's)");
  su->add_option("--seeds", sp->seeds, "Seeds (default: the suite's)")->check(CLI::PositiveNumber);
  su->add_option("--trials", sp->trials, "Trials per seed (default: the suite's)")->check(CLI::PositiveNumber);
  su->add_option("--effort", sp->effort, "Joint torque limit, N m (default: robot.yaml's actuator effort_limit)")
      ->check(CLI::PositiveNumber);
  su->add_option("--friction", sp->friction, "Foot friction coefficient")->capture_default_str()->check(CLI::Range(0.01, 5.0));
  su->add_option("--max-pitch", sp->max_pitch, "Base pitch searched within +-this, rad")
      ->capture_default_str()->check(CLI::Range(0.0, 1.2));
  su->add_option("--max-leg", sp->max_leg, "Standing legs' hip (HFE) to foot distance at most this, m (default: their reach)")
      ->check(CLI::Range(0.1, 1.0));
  su->add_option("-j,--threads", sp->threads, "Worker threads")->capture_default_str()->check(CLI::PositiveNumber);
  su->add_option("--csv", sp->csv, "Write one row per stage (the best pose, its torque ratio and weight share)");
  su->callback([sp] { exitCode() = support(*sp); });

  auto file = std::make_shared<std::string>();
  auto* c = pl->add_subcommand("check", "Validate a plan file (.json/.yaml) and summarise it");
  c->add_option("file", *file, "Plan file")->required();
  c->callback([file] {
    const plan::ContactPlan p = plan::loadPlan(*file);
    int manip = 0, indep = 0;
    for (const auto& st : p.stages) {
      indep += st.independent;
      for (const auto& f : st.feet) manip += f.mode == plan::ContactMode::Manipulation;
    }
    std::printf("%s: valid: %zu stages, %zu feet, %d independent stages, %d manipulation targets\n", file->c_str(),
                p.stages.size(), p.numFeet(), indep, manip);
  });
});

}  // namespace
}  // namespace gecco::app
