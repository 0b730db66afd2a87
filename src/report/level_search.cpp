#include "gecco/report/level_search.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

#include "gecco/core/error.hpp"
#include "gecco/eval/perturbation.hpp"
#include "gecco/report/summary.hpp"

namespace gecco::report {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::ordered_json number(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }

}  // namespace

std::string levelValueText(double v) { return fmt::format("{}", v); }

LevelSearchSummary summarizeLevelSearch(const eval::RunHeader& header, const Summary& summary,
                                        const eval::LevelSearchSpec& spec, const std::vector<double>& levels) {
  LevelSearchSummary out;
  out.axis = spec.axis;
  out.threshold = spec.threshold;
  out.harder_up = eval::axisHarderUp(spec.axis);
  if (header.levels.size() != levels.size())
    throw Error(fmt::format("the run has {} levels, its search.json {} of {}", header.levels.size(), levels.size(),
                            spec.axis));
  for (std::size_t i = 0; i < levels.size(); ++i)
    if (header.levels[i] != spec.axis + "=" + levelValueText(levels[i]))
      throw Error("the run's level '" + header.levels[i] + "' is not " + spec.axis + "=" + levelValueText(levels[i]) +
                  " of its search.json");
  const std::int64_t per_level = std::int64_t(header.seeds) * std::int64_t(header.trials);
  out.full_grid = static_cast<std::int64_t>(header.expectedTrials());
  out.trials = summary.total_trials;
  for (const auto& terrain : header.terrains)
    for (const auto& policy : header.policies) {
      PairSearch p;
      p.terrain = terrain;
      p.policy = policy;
      std::vector<std::optional<eval::LevelCount>> complete;
      for (std::size_t i = 0; i < levels.size(); ++i) {
        SearchLevel l;
        l.label = header.levels[i];
        l.value = levels[i];
        l.rate = kNaN;
        if (const CellSummary* c = summary.find(eval::cellTerrain(terrain, l.label), policy)) {
          l.n = c->n;
          l.successes = c->successes;
          l.rate = c->pooled_rate;
          l.wilson95 = c->wilson95;
        }
        l.complete = per_level > 0 && l.n >= per_level;
        complete.push_back(l.complete ? std::optional<eval::LevelCount>(eval::LevelCount{l.n, l.successes})
                                      : std::nullopt);
        p.levels.push_back(l);
      }
      const eval::Bisection b = eval::bisectLevels(int(levels.size()), spec.threshold,
                                                   [&](int i) { return complete[std::size_t(i)]; });
      p.done = b.done();
      p.passing = b.done() ? b.passing : -1;
      p.visited = b.visited;
      for (int i : b.visited) p.levels[std::size_t(i)].visited = true;
      p.breaks = eval::monotonicityBreaks(complete);
      out.pairs.push_back(std::move(p));
    }
  return out;
}

std::string levelSearchJson(const LevelSearchSummary& s) {
  using oj = nlohmann::ordered_json;
  oj j;
  j["axis"] = s.axis;
  j["threshold"] = s.threshold;
  j["harder"] = s.harder_up ? "higher" : "lower";
  j["trials"] = s.trials;
  j["full_grid_trials"] = s.full_grid;
  j["notes"] = "per policy and terrain: the hardest level whose pooled success rate >= threshold, by bisection "
               "(assumes success falls monotonically with difficulty); levels: those run, easiest first; "
               "passing: null when none passes or the search is not finished";
  oj pairs = oj::array();
  for (const auto& p : s.pairs) {
    oj pj;
    pj["terrain"] = p.terrain;
    pj["policy"] = p.policy;
    pj["done"] = p.done;
    oj lv = oj::array();
    for (const auto& l : p.levels) {
      if (l.n == 0) continue;
      lv.push_back({{"level", l.label}, {"value", l.value}, {"n", l.n}, {"successes", l.successes},
                    {"rate", number(l.rate)}, {"wilson95", {number(l.wilson95.lo), number(l.wilson95.hi)}},
                    {"complete", l.complete}, {"visited", l.visited}});
    }
    pj["levels"] = lv;
    oj visited = oj::array();
    for (int i : p.visited) visited.push_back(p.levels[std::size_t(i)].label);
    pj["visited"] = visited;
    if (p.done && p.passing >= 0) {
      pj["passing"] = p.levels[std::size_t(p.passing)].label;
      pj["passing_value"] = p.levels[std::size_t(p.passing)].value;
    } else {
      pj["passing"] = nullptr;
      pj["passing_value"] = nullptr;
    }
    oj br = oj::array();
    for (const auto& [a, b] : p.breaks) br.push_back({p.levels[std::size_t(a)].label, p.levels[std::size_t(b)].label});
    pj["not_monotone"] = br;
    pairs.push_back(pj);
  }
  j["pairs"] = pairs;
  return j.dump();
}

}  // namespace gecco::report
