// gecco-bench trace: one trial of a suite re-run alone and recorded at every policy step, to see
// why it failed (where the feet were, which touched, where the plan wanted them, how the body moved).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include <fstream>

#include "command.hpp"
#include "foot_color.hpp"
#include "gecco/core/error.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/eval/episode.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/eval/trace.hpp"
#include "gecco/terrain/preview.hpp"

namespace gecco::app {
namespace {

struct TraceArgs {
  std::string suite, terrain, policy, out, robot, png;
  int seed = 0, trial = 0;
  double time_limit = -1.0;
};

// The trial seen from the side: the terrain's cut along the course line, the base's path, each
// foot's path with its touchdowns and targets, and where a leg other than its foot touched.
void drawTrace(const eval::TrialTrace& tr, const terrain::Terrain& terrain, double leg_threshold,
               const std::string& path) {
  double x_lo = INFINITY, x_hi = -INFINITY;
  for (const auto& st : tr.steps) {
    x_lo = std::min(x_lo, st.p_WB.x());
    x_hi = std::max(x_hi, st.p_WB.x());
    for (const auto& f : st.feet) {
      x_lo = std::min(x_lo, f.p_W.x());
      x_hi = std::max(x_hi, f.p_W.x());
    }
  }
  terrain::ProfileOptions o;
  o.x_min = std::max(x_lo, -terrain.course.start_behind) - 0.4;
  o.x_max = x_hi + 0.6;
  o.pixels_per_metre = std::clamp(1600.0 / (o.x_max - o.x_min), 100.0, 400.0);
  o.title = fmt::format("{} {} {}: {} after {:.2f} s, {:.2f} m", tr.suite, tr.key.str(), tr.policy,
                        eval::outcomeName(tr.result.outcome), tr.result.time, tr.result.distance);
  terrain::ProfileCanvas c(terrain, o);
  const terrain::Rgb base{20, 20, 90}, black{0, 0, 0};
  const std::size_t nf = tr.foot_names.size();
  for (std::size_t i = 0; i < nf; ++i) {
    const terrain::Rgb col = footColor(tr.foot_names[i]);
    c.addNote(tr.foot_names[i] + ": path, touchdowns (dots), targets (rings)", col);
    Vec3 last_target = Vec3::Constant(NAN);
    for (std::size_t k = 1; k < tr.steps.size(); ++k) {
      const auto &a = tr.steps[k - 1].feet[i], &b = tr.steps[k].feet[i];
      c.drawLine(Vec2(a.p_W.x(), a.p_W.z()), Vec2(b.p_W.x(), b.p_W.z()), col, 1);
      if (b.contact && !a.contact) c.drawCircle(Vec2(b.p_W.x(), b.p_W.z()), 0.012, col, true);
      if (b.leg_force > leg_threshold) c.drawCircle(Vec2(b.p_W.x(), b.p_W.z() + 0.05), 0.006, black, true);
      if (b.target_W.allFinite() && !(b.target_W - last_target).isZero(1e-9)) {
        c.drawCircle(Vec2(b.target_W.x(), b.target_W.z()), 0.02, col, false);
        last_target = b.target_W;
      }
    }
  }
  for (std::size_t k = 1; k < tr.steps.size(); ++k)
    c.drawLine(Vec2(tr.steps[k - 1].p_WB.x(), tr.steps[k - 1].p_WB.z()),
               Vec2(tr.steps[k].p_WB.x(), tr.steps[k].p_WB.z()), base, 2);
  c.addNote("base: path; black dots 5 cm over a foot: its leg touches the terrain", base);
  if (!tr.steps.empty()) c.drawCircle(Vec2(tr.steps.back().p_WB.x(), tr.steps.back().p_WB.z()), 0.02, base, true);
  c.writePng(path);
}

int traceCommand(const TraceArgs& a) {
  eval::Suite suite = eval::loadSuite(findProjectFile(a.suite));
  eval::SuiteOverrides o;
  o.terrains = {a.terrain};
  o.policies = {a.policy};
  o.time_limit = a.time_limit;
  o.robot = a.robot;
  eval::applyOverrides(suite, o);
  const eval::TrialSpec spec =
      eval::findTrial(suite, suite.terrains.front().name, suite.policies.front().name, a.seed, a.trial);
  const std::string out = a.out.empty() ? fmt::format("trace_{}_{}_s{}_t{}.csv", suite.terrains.front().name,
                                                      suite.policies.front().name, a.seed, a.trial)
                                        : a.out;
  eval::SuiteEnvironmentFactory factory(suite);
  // Opened after loading, so that bad input leaves no empty file behind.
  std::ofstream f(out);
  if (!f) throw Error("cannot write " + out);
  const eval::TrialTrace tr = eval::traceTrial(factory, spec);
  eval::writeTraceCsv(tr, f);
  f.close();
  if (!f) throw Error("writing " + out + " failed");
  std::printf("%s\n", eval::trialToJson(tr.result).c_str());
  std::printf("trace: %s (%zu steps of %.3f s)\n", out.c_str(), tr.steps.size(), tr.policy_dt);
  std::fflush(stdout);
  if (!a.png.empty()) {
    const terrain::Terrain terrain = terrain::generate(factory.terrainSpec(spec.terrain_index), spec.key);
    drawTrace(tr, terrain, factory.robot().config.foot_contact_threshold, a.png);
    std::printf("side view: %s\n", a.png.c_str());
  }
  return 0;
}

RegisterCommand reg(15, [](CLI::App& root) {
  auto args = std::make_shared<TraceArgs>();
  CLI::App* c = root.add_subcommand(
      "trace", "Re-run one trial of a suite alone and write its state at every policy step (CSV): why did it fail?");
  c->add_option("suite", args->suite, "Suite file (bench/paper.yaml, bench/smoke.yaml)")->required();
  c->add_option("--terrain", args->terrain, "Terrain name (or file), as in `run --terrain`")->required();
  c->add_option("--policy", args->policy, "Policy name of the suite, or name=path.yaml, as in `run --policy`")->required();
  c->add_option("--seed", args->seed, "Seed index (0-based), the record's \"seed\"")->check(CLI::NonNegativeNumber);
  c->add_option("--trial", args->trial, "Trial index (0-based), the record's \"trial\"")->check(CLI::NonNegativeNumber);
  c->add_option("--out", args->out, "CSV file (default: trace_<terrain>_<policy>_s<seed>_t<trial>.csv)");
  c->add_option("--time-limit", args->time_limit, "Seconds (default: the suite's)");
  c->add_option("--robot", args->robot, "robot.yaml replacing the suite's, as in `run --robot`");
  c->add_option("--png", args->png, "Also draw the trial from the side (terrain cut, base and feet paths) as PNG");
  c->callback([args] { exitCode() = traceCommand(*args); });
});

}  // namespace
}  // namespace gecco::app
