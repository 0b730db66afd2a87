#include "gecco/eval/level_search.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"
#include "gecco/core/json.hpp"
#include "gecco/core/suggest.hpp"
#include "gecco/eval/suite.hpp"
#include "run_folder.hpp"

namespace gecco::eval {
namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "gecco-bench-level-search";

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

const AxisValue* axisValue(const Perturbations& p, const std::string& axis) {
  if (axis == "friction_ground") return p.friction_ground ? &*p.friction_ground : nullptr;
  if (axis == "payload") return p.payload ? &p.payload->mass : nullptr;
  if (axis == "push") return p.push ? &p.push->speed : nullptr;
  if (axis == "observation_noise") return p.observation_noise ? &p.observation_noise->scale : nullptr;
  if (axis == "motor_strength") return p.motor_strength ? &*p.motor_strength : nullptr;
  if (axis == "actuation_latency") return p.actuation_latency ? &*p.actuation_latency : nullptr;
  if (axis == "observation_latency") return p.observation_latency ? &*p.observation_latency : nullptr;
  return nullptr;
}

// Empty when `axis` is the suite's only axis with levels, else what is wrong.
std::string onlyLevelAxisProblem(const Suite& suite, const std::string& axis) {
  const auto axes = levelAxisNames(suite.perturbations);
  if (std::find(axes.begin(), axes.end(), axis) == axes.end())
    return axis + " has no levels in the suite: give perturbations: " + axis + ": {levels: [...]} (easiest first)";
  if (axes.size() > 1)
    return "a search varies one axis, but the suite gives levels to " + joined(axes) +
           ": give the others a fixed value or a range";
  return "";
}

}  // namespace

bool levelPasses(const LevelCount& c, double threshold) {
  if (c.n <= 0) return false;
  const double n = static_cast<double>(c.n);
  return static_cast<double>(c.successes) >= threshold * n - 1e-9 * n;
}

Bisection bisectLevels(int n_levels, double threshold, const std::function<std::optional<LevelCount>(int)>& known) {
  Bisection b;
  int lo = -1, hi = n_levels;
  while (hi - lo > 1) {
    const int mid = lo + (hi - lo) / 2;
    const std::optional<LevelCount> c = known(mid);
    if (!c) {
      b.pending = mid;
      return b;
    }
    b.visited.push_back(mid);
    (levelPasses(*c, threshold) ? lo : hi) = mid;
  }
  b.passing = lo;
  return b;
}

std::vector<std::pair<int, int>> monotonicityBreaks(const std::vector<std::optional<LevelCount>>& counts) {
  std::vector<std::pair<int, int>> out;
  auto rate = [&](int i) { return double(counts[i]->successes) / double(counts[i]->n); };
  int lowest = -1;  // the complete easier level of lowest rate so far
  for (int i = 0; i < int(counts.size()); ++i) {
    if (!counts[i] || counts[i]->n <= 0) continue;
    if (lowest >= 0 && rate(i) > rate(lowest)) out.emplace_back(lowest, i);
    if (lowest < 0 || rate(i) < rate(lowest)) lowest = i;
  }
  return out;
}

LevelSearchSpec readLevelSearch(const ConfigNode& node, const Suite& suite) {
  if (!node.isMap()) node.fail("expected {axis: NAME, threshold: 0.8}");
  node.allowKeys({"axis", "threshold"});
  LevelSearchSpec spec;
  spec.axis = node.getString("axis");
  const auto& names = perturbationAxisNames();
  if (std::find(names.begin(), names.end(), spec.axis) == names.end())
    node.at("axis").fail("unknown perturbation axis '" + spec.axis + "'" + didYouMean(spec.axis, names) +
                         " (known: " + joined(names) + ")");
  if (const std::string problem = onlyLevelAxisProblem(suite, spec.axis); !problem.empty()) node.at("axis").fail(problem);
  if (const auto t = node.find("threshold")) {
    spec.threshold = t->asDouble();
    if (!(spec.threshold > 0.0 && spec.threshold <= 1.0))
      t->fail(fmt::format("the threshold is a success rate in (0, 1], found {}", t->asString()));
  }
  return spec;
}

LevelSearchSpec applySearchFlags(Suite& suite, const std::string& axis, const std::vector<double>& levels,
                                 std::optional<double> threshold) {
  LevelSearchSpec spec = suite.search ? *suite.search : LevelSearchSpec{};
  if (!axis.empty()) {
    const auto& names = perturbationAxisNames();
    if (std::find(names.begin(), names.end(), axis) == names.end())
      throw Error("--axis: unknown perturbation axis '" + axis + "'" + didYouMean(axis, names) + " (known: " +
                  joined(names) + ")");
    spec.axis = axis;
  }
  if (spec.axis.empty())
    throw Error("robustness: give --axis NAME --levels L1,L2,... (or a search: block in the suite " +
                suite.file.string() + ")");
  if (!levels.empty()) {
    try {
      setAxisLevels(suite.perturbations, spec.axis, levels);
    } catch (const Error& e) {
      throw Error(std::string("--levels: ") + e.what());
    }
    suite.levels = suite.perturbations.levelLabels();
  }
  if (const std::string problem = onlyLevelAxisProblem(suite, spec.axis); !problem.empty())
    throw Error((levels.empty() ? "--axis: " : "--levels: ") + problem);
  if (threshold) {
    if (!(*threshold > 0.0 && *threshold <= 1.0))
      throw Error(fmt::format("--threshold: the threshold is a success rate in (0, 1], found {}", *threshold));
    spec.threshold = *threshold;
  }
  suite.search = spec;
  return spec;
}

std::vector<double> axisLevels(const Suite& suite, const std::string& axis) {
  const AxisValue* a = axisValue(suite.perturbations, axis);
  return a && a->kind == AxisValue::Kind::Levels ? a->levels : std::vector<double>{};
}

void writeLevelSearchFile(const fs::path& dir, const LevelSearchSpec& spec, const std::vector<double>& levels) {
  JsonOut j = JsonOut::object();
  j.set("format", kFormat).set("version", 1).set("axis", spec.axis).set("threshold", spec.threshold).set("levels", levels);
  writeFileAtomically(dir / kLevelSearchFile, j.dump(2) + "\n",
                      "the search's axis, levels and threshold, for --resume and report");
}

std::optional<LevelSearchFile> readLevelSearchFile(const fs::path& dir) {
  const fs::path file = dir / kLevelSearchFile;
  if (!pathExists(file)) return std::nullopt;
  const JsonValue j = JsonValue::loadFile(file);
  if (!j.hasFormat(kFormat))
    throw Error(file.string() + ": not a gecco-bench search.json (no \"format\": \"" + kFormat + "\")");
  LevelSearchFile out;
  out.spec.axis = j.at("axis").asString();
  const auto& names = perturbationAxisNames();
  if (std::find(names.begin(), names.end(), out.spec.axis) == names.end())
    j.at("axis").fail("unknown perturbation axis '" + out.spec.axis + "'");
  out.spec.threshold = j.at("threshold").asNumberOrNaN();
  if (!(out.spec.threshold > 0.0 && out.spec.threshold <= 1.0)) j.at("threshold").fail("expected a rate in (0, 1]");
  const JsonValue lv = j.at("levels");
  if (!lv.isArray() || lv.size() == 0) lv.fail("expected a non-empty array of levels");
  for (std::size_t i = 0; i < lv.size(); ++i) out.levels.push_back(lv[i].asNumberOrNaN());
  return out;
}

}  // namespace gecco::eval
