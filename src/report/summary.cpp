#include "gecco/report/summary.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>

#include "gecco/core/error.hpp"
#include "gecco/core/json.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/eval/perturbation.hpp"

namespace fs = std::filesystem;

namespace gecco::report {

namespace {

constexpr const char* kFormatName = "gecco-bench-summary";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::ordered_json number(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

std::string hex16(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::int64_t count(const JsonValue& v) { return v.asInt(0, std::numeric_limits<std::int64_t>::max()); }

}  // namespace

const CellSummary* Summary::find(const std::string& terrain, const std::string& policy) const {
  for (const auto& c : cells)
    if (c.terrain == terrain && c.policy == policy) return &c;
  return nullptr;
}

const CellSensitivity* Summary::findSensitivity(const std::string& terrain, const std::string& policy) const {
  for (const auto& c : sensitivity)
    if (c.terrain == terrain && c.policy == policy) return &c;
  return nullptr;
}

const VariantOutcome* CellSensitivity::mostLost() const {
  const VariantOutcome* best = nullptr;
  for (const auto& v : variants) {
    if (v.paired == 0) continue;
    // Compared as rates (lost / paired) by cross-multiplication: exact in integers.
    if (!best || v.lost * best->paired > best->lost * v.paired) best = &v;
  }
  return best;
}

namespace {

/// Per cell and variant: the outcome, paired with the reference variant by trial key.
std::vector<CellSensitivity> sensitivityOf(const eval::RunHeader& header, const std::vector<eval::TrialResult>& trials) {
  // (terrain, policy) -> variant -> key -> success
  std::map<std::pair<std::string, std::string>, std::map<std::string, std::map<std::uint64_t, bool>>> by_cell;
  for (const auto& t : trials) by_cell[{t.terrain, t.policy}][t.variant][t.key] = t.success;
  std::vector<CellSensitivity> out;
  for (const auto& terrain : header.terrains)
    for (const auto& policy : header.policies) {
      const auto it = by_cell.find({terrain, policy});
      if (it == by_cell.end()) continue;
      CellSensitivity c;
      c.terrain = terrain;
      c.policy = policy;
      static const std::map<std::uint64_t, bool> kNone;
      const auto ref_it = it->second.find(header.reference_variant);
      const auto& ref = ref_it == it->second.end() ? kNone : ref_it->second;
      for (const auto& name : header.variants) {
        VariantOutcome v;
        v.variant = name;
        const auto vit = it->second.find(name);
        if (vit != it->second.end())
          for (const auto& [key, ok] : vit->second) {
            ++v.n;
            v.successes += ok;
            const auto r = ref.find(key);
            if (r == ref.end()) continue;
            ++v.paired;
            v.lost += r->second && !ok;
            v.gained += !r->second && ok;
          }
        v.rate = v.n > 0 ? double(v.successes) / double(v.n) : kNaN;
        v.p = mcnemarExactP(v.lost, v.gained);
        v.flip_rate = v.paired > 0 ? double(v.lost + v.gained) / double(v.paired) : kNaN;
        c.variants.push_back(v);
      }
      out.push_back(std::move(c));
    }
  return out;
}

/// The cell's stage metric from trials [i, j); a trial whose plan length is unknown (a terrain or
/// key the plans do not have) leaves the metric NaN rather than a mean over part of the cell.
void stageMetric(const eval::PlanLengths& plans, const std::vector<eval::TrialResult>& trials, std::size_t i,
                 std::size_t j, CellSummary& c) {
  double reached = 0.0, length = 0.0, share = 0.0;
  for (std::size_t k = i; k < j; ++k) {
    const int n = plans.of(trials[k].terrain, trials[k].key);
    if (n <= 0) return;
    reached += trials[k].stages_reached;
    length += n;
    share += double(trials[k].stages_reached) / double(n);
  }
  const double m = double(j - i);
  c.mean_stages = reached / m;
  c.mean_plan_stages = length / m;
  c.stage_share = share / m;
}

}  // namespace

const policy::PolicyIdentity* Summary::identity(const std::string& policy) const {
  for (const auto& id : identities)
    if (id.role == policy) return &id;
  return nullptr;
}

Summary summarize(const eval::RunHeader& header, const std::vector<eval::TrialResult>& trials_in,
                  const eval::PlanLengths* plans) {
  if (!header.levels.empty()) {
    // A level is part of the cell: its trials are a terrain of their own, "<terrain> @ <level>",
    // so every table, chart and the gate treat a perturbed cell like any other.
    eval::RunHeader cells = header;
    cells.terrains.clear();
    for (const auto& t : header.terrains)
      for (const auto& l : header.levels) cells.terrains.push_back(eval::cellTerrain(t, l));
    cells.levels.clear();
    std::vector<eval::TrialResult> trials = trials_in;
    for (auto& t : trials) {
      t.terrain = eval::cellTerrain(t.terrain, t.level);
      t.level.clear();
    }
    // A level changes the physics, not the plan: every level's cell has its terrain's plans.
    std::optional<eval::PlanLengths> level_plans;
    if (plans) {
      level_plans.emplace();
      level_plans->plan_policies = plans->plan_policies;
      for (const auto& [tk, n] : plans->stages)
        for (const auto& l : header.levels) level_plans->stages[{eval::cellTerrain(tk.first, l), tk.second}] = n;
    }
    return summarize(cells, trials, level_plans ? &*level_plans : nullptr);
  }
  Summary s;
  s.identities = header.identities;
  s.robot = header.robot.name.empty()
                ? eval::robotFromSimParams(header.sim_params, "the run's header predates robot identities")
                : header.robot;
  s.suite_name = header.suite_name;
  s.suite_digest = header.suite_digest;
  s.revision = header.revision;
  s.sim_params = header.sim_params;
  s.perturbations = header.perturbations;
  s.terrains = header.terrains;
  s.policies = header.policies;
  s.seeds = header.seeds;
  s.trials_per_seed = header.trials;
  s.expected_trials = static_cast<std::int64_t>(header.expectedTrials());
  s.total_trials = static_cast<std::int64_t>(trials_in.size());

  std::vector<eval::TrialResult> trials;
  if (header.variants.empty()) {
    trials = trials_in;
  } else {
    // The cells (and so every table, the chart and the gate) are the reference physics'; the other
    // variants enter through the sensitivity table.
    s.variants = header.variants;
    s.reference_variant = header.reference_variant;
    s.variant_params = header.variant_params;
    s.sensitivity = sensitivityOf(header, trials_in);
    for (const auto& t : trials_in)
      if (t.variant == header.reference_variant) trials.push_back(t);
  }
  eval::sortCanonical(trials, header.terrains, header.policies);
  for (std::size_t i = 0; i < trials.size();) {
    std::size_t j = i;
    while (j < trials.size() && trials[j].terrain == trials[i].terrain && trials[j].policy == trials[i].policy) ++j;
    CellSummary c;
    c.terrain = trials[i].terrain;
    c.policy = trials[i].policy;
    double dist = 0.0, time = 0.0, legs = 0.0;
    std::int64_t with_legs = 0;
    for (std::size_t k = i; k < j; ++k) {
      const auto& t = trials[k];
      if (c.seeds.empty() || c.seeds.back().seed != t.seed_index) c.seeds.push_back({t.seed_index, 0, 0, 0.0});
      ++c.seeds.back().n;
      ++c.n;
      if (t.success) {
        ++c.seeds.back().successes;
        ++c.successes;
      } else {
        ++c.failures[eval::outcomeName(t.outcome)];
      }
      dist += t.distance;
      time += t.time;
      if (std::isfinite(t.leg_contact)) {
        legs += t.leg_contact;
        ++with_legs;
      }
      c.trials[t.key] = t.success;
    }
    std::vector<double> rates;
    for (auto& sr : c.seeds) {
      sr.rate = double(sr.successes) / double(sr.n);
      rates.push_back(sr.rate);
    }
    c.mean_rate = mean(rates);
    c.std_rate = stddev(rates, s.std_ddof);
    c.pooled_rate = double(c.successes) / double(c.n);
    c.wilson95 = wilsonInterval(c.successes, c.n);
    c.mean_distance = dist / double(c.n);
    c.mean_time = time / double(c.n);
    c.mean_leg_contact = with_legs > 0 ? legs / double(with_legs) : kNaN;
    if (plans && plans->followsPlan(c.policy)) stageMetric(*plans, trials, i, j, c);
    s.cells.push_back(std::move(c));
    i = j;
  }
  return s;
}

std::string summaryToJson(const Summary& s) {
  using oj = nlohmann::ordered_json;
  oj j;
  j["format"] = kFormatName;
  j["version"] = kSummaryFormatVersion;
  j["suite"] = s.suite_name;
  j["suite_digest"] = s.suite_digest;
  j["revision"] = s.revision;
  j["sim_params"] = s.sim_params;
  j["terrains"] = s.terrains;
  j["policies"] = s.policies;
  j["seeds"] = s.seeds;
  j["trials_per_seed"] = s.trials_per_seed;
  j["counts"] = {{"trials", s.total_trials}, {"expected_trials", s.expected_trials}, {"cells", s.cells.size()}};
  j["std_ddof"] = s.std_ddof;
  // Only when known, so that a summary of an old run reads and writes as it did.
  if (!s.identities.empty()) j["identities"] = oj::parse(policy::identitiesToJson(s.identities));
  if (!s.identities_note.empty()) j["identities_note"] = s.identities_note;
  if (!s.robot.name.empty()) j["robot"] = oj::parse(eval::robotIdentityToJson(s.robot));
  // Only with perturbations, so that every other summary is byte for byte as before.
  if (!s.perturbations.empty()) j["perturbations"] = s.perturbations;
  j["notes"] = "rates are fractions; mean_rate and std_rate are over the per-seed rates (sample std, ddof=1); "
               "wilson95 is the 95% Wilson interval of pooled_rate; success_bits[i] is the success ('1'), "
               "failure ('0') or absence ('-') of the trial trial_keys[terrain][i]";

  // Collect every terrain's keys from the cells' trial maps, ordered as the trials were: the cells
  // only keep key -> success, so the order comes from a pass over keys sorted by the trial they
  // belong to. Keys are unique per (suite seed, terrain, seed, trial), so sorting the union of the
  // cells' keys by value is a fixed, reproducible order.
  std::map<std::string, std::vector<std::uint64_t>> keys;
  for (const auto& c : s.cells) {
    auto& v = keys[c.terrain];
    for (const auto& kv : c.trials) v.push_back(kv.first);
  }
  for (auto& [t, v] : keys) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }

  oj cells = oj::array();
  for (const auto& c : s.cells) {
    oj cj;
    cj["terrain"] = c.terrain;
    cj["policy"] = c.policy;
    cj["n"] = c.n;
    cj["successes"] = c.successes;
    cj["mean_rate"] = number(c.mean_rate);
    cj["std_rate"] = number(c.std_rate);
    cj["pooled_rate"] = number(c.pooled_rate);
    cj["wilson95"] = {number(c.wilson95.lo), number(c.wilson95.hi)};
    cj["mean_distance"] = number(c.mean_distance);
    cj["mean_time"] = number(c.mean_time);
    cj["mean_leg_contact"] = number(c.mean_leg_contact);
    // Plan-following cells only, so that other cells (and summaries of older runs) read as before.
    if (std::isfinite(c.mean_stages))
      cj["stages"] = {{"mean_reached", number(c.mean_stages)},
                      {"mean_plan", number(c.mean_plan_stages)},
                      {"share", number(c.stage_share)}};
    oj seeds = oj::array();
    for (const auto& sr : c.seeds)
      seeds.push_back({{"seed", sr.seed}, {"n", sr.n}, {"successes", sr.successes}, {"rate", number(sr.rate)}});
    cj["seeds"] = seeds;
    oj fails = oj::object();
    for (const auto& [name, count] : c.failures) fails[name] = count;
    cj["failures"] = fails;
    std::string bits;
    for (std::uint64_t k : keys[c.terrain]) {
      auto it = c.trials.find(k);
      bits += it == c.trials.end() ? '-' : (it->second ? '1' : '0');
    }
    cj["success_bits"] = bits;
    cells.push_back(cj);
  }
  j["cells"] = cells;
  oj tk = oj::object();
  for (const auto& terrain : s.terrains) {
    auto it = keys.find(terrain);
    if (it == keys.end()) continue;
    std::string joined;
    for (std::uint64_t k : it->second) joined += (joined.empty() ? "" : " ") + hex16(k);
    tk[terrain] = joined;
  }
  j["trial_keys"] = tk;
  // Only with variants, so that every other summary is byte for byte as before.
  if (!s.variants.empty()) {
    oj pv;
    pv["reference"] = s.reference_variant;
    pv["variants"] = s.variants;
    pv["params"] = s.variant_params;
    pv["notes"] = "cells above are the reference variant's; per cell and variant: lost = paired trials the reference "
                  "passed and the variant failed, gained = the reverse, p = exact two-sided McNemar, flip_rate = "
                  "(lost + gained) / paired";
    oj sc = oj::array();
    for (const auto& c : s.sensitivity) {
      oj cj;
      cj["terrain"] = c.terrain;
      cj["policy"] = c.policy;
      oj vs = oj::array();
      for (const auto& v : c.variants)
        vs.push_back({{"variant", v.variant}, {"n", v.n}, {"successes", v.successes}, {"rate", number(v.rate)},
                      {"paired", v.paired}, {"lost", v.lost}, {"gained", v.gained}, {"p", number(v.p)},
                      {"flip_rate", number(v.flip_rate)}});
      cj["variants"] = vs;
      sc.push_back(cj);
    }
    pv["cells"] = sc;
    j["physics_variants"] = pv;
  }
  // Only for a level search, so that every other summary is byte for byte as before.
  if (s.level_search) j["level_search"] = oj::parse(levelSearchJson(*s.level_search));
  return j.dump(2) + "\n";
}

Summary readSummaryJson(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path.string() + ": no such summary file");
  return parseSummaryJson(readTextFile(path), path.string());
}

Summary parseSummaryJson(const std::string& text, const std::string& file) {
  const JsonValue root = JsonValue::parse(text, file);
  if (!root.hasFormat(kFormatName))
    throw Error(file + ": not a gecco-bench summary (no \"format\": \"" + kFormatName + "\")");
  const JsonValue version = root.at("version");
  if (count(version) != kSummaryFormatVersion)
    version.fail("summary format version " + std::to_string(count(version)) + "; this binary reads version " +
                 std::to_string(kSummaryFormatVersion));
  Summary s;
  s.suite_name = root.at("suite").asString();
  s.suite_digest = root.at("suite_digest").asString();
  s.revision = root.at("revision").asString();
  s.sim_params = root.at("sim_params").asString();
  s.terrains = root.at("terrains").asStringVector();
  s.policies = root.at("policies").asStringVector();
  s.seeds = static_cast<std::uint32_t>(root.at("seeds").asUInt(std::numeric_limits<std::uint32_t>::max()));
  s.trials_per_seed =
      static_cast<std::uint32_t>(root.at("trials_per_seed").asUInt(std::numeric_limits<std::uint32_t>::max()));
  s.total_trials = count(root.at("counts").at("trials"));
  s.expected_trials = count(root.at("counts").at("expected_trials"));
  s.std_ddof = static_cast<int>(count(root.at("std_ddof")));
  if (const auto ids = root.find("identities")) {
    s.identities = policy::identitiesFromJson(*ids);
    for (std::size_t i = 0; i < s.identities.size(); ++i)
      if (std::find(s.policies.begin(), s.policies.end(), s.identities[i].role) == s.policies.end())
        (*ids)[i].fail("identity of policy '" + s.identities[i].role + "', which 'policies' does not list");
  }
  if (const auto note = root.find("identities_note")) s.identities_note = note->asString();
  if (const auto r = root.find("robot")) s.robot = eval::robotIdentityFromJson(*r);
  if (const auto p = root.find("perturbations")) s.perturbations = p->asStringVector();

  std::map<std::string, std::vector<std::uint64_t>> keys;
  const JsonValue tk = root.at("trial_keys");
  for (const auto& terrain : tk.keys()) {
    const JsonValue e = tk.at(terrain);
    std::istringstream ss(e.asString());
    std::string word;
    auto& v = keys[terrain];
    while (ss >> word) {
      // Digits only: stoull alone would take "0x..", "+.." and "-.." (wrapping to a different key).
      const bool hex = word.size() == 16 && std::all_of(word.begin(), word.end(), [](unsigned char ch) {
                         return std::isxdigit(ch) != 0;
                       });
      if (!hex) e.fail("'" + word + "' is not a 16-digit hex trial key");
      v.push_back(std::stoull(word, nullptr, 16));
    }
  }

  const JsonValue cells = root.at("cells");
  if (!cells.isArray()) cells.fail("expected a list");
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const JsonValue cj = cells[i];
    CellSummary c;
    c.terrain = cj.at("terrain").asString();
    c.policy = cj.at("policy").asString();
    c.n = count(cj.at("n"));
    c.successes = count(cj.at("successes"));
    c.mean_rate = cj.at("mean_rate").asNumberOrNaN();
    c.std_rate = cj.at("std_rate").asNumberOrNaN();
    c.pooled_rate = cj.at("pooled_rate").asNumberOrNaN();
    const JsonValue w = cj.at("wilson95");
    if (!w.isArray() || w.size() != 2) w.fail("expected [lo, hi]");
    c.wilson95 = Interval{w[0].asNumberOrNaN(), w[1].asNumberOrNaN()};
    c.mean_distance = cj.at("mean_distance").asNumberOrNaN();
    c.mean_time = cj.at("mean_time").asNumberOrNaN();
    // Summaries written before the field existed do not have it.
    const auto legs = cj.find("mean_leg_contact");
    c.mean_leg_contact = legs ? legs->asNumberOrNaN() : kNaN;
    if (const auto st = cj.find("stages")) {
      c.mean_stages = st->at("mean_reached").asNumberOrNaN();
      c.mean_plan_stages = st->at("mean_plan").asNumberOrNaN();
      c.stage_share = st->at("share").asNumberOrNaN();
    }
    const JsonValue seeds = cj.at("seeds");
    if (!seeds.isArray()) seeds.fail("expected a list");
    for (std::size_t k = 0; k < seeds.size(); ++k) {
      const JsonValue sj = seeds[k];
      c.seeds.push_back({static_cast<std::uint32_t>(sj.at("seed").asUInt(std::numeric_limits<std::uint32_t>::max())),
                         count(sj.at("n")), count(sj.at("successes")), sj.at("rate").asNumberOrNaN()});
    }
    const JsonValue fails = cj.at("failures");
    for (const auto& name : fails.keys()) c.failures[name] = count(fails.at(name));
    const JsonValue bits_at = cj.at("success_bits");
    const std::string bits = bits_at.asString();
    const auto& tkeys = keys[c.terrain];
    if (bits.size() != tkeys.size())
      bits_at.fail(std::to_string(bits.size()) + " bits for the " + std::to_string(tkeys.size()) +
                   " keys of trial_keys." + c.terrain);
    std::int64_t present = 0, ok = 0;
    for (std::size_t k = 0; k < bits.size(); ++k) {
      if (bits[k] == '-') continue;
      if (bits[k] != '0' && bits[k] != '1') bits_at.fail("expected only '0', '1' and '-'");
      c.trials[tkeys[k]] = bits[k] == '1';
      ++present;
      ok += bits[k] == '1';
    }
    if (present != c.n || ok != c.successes)
      bits_at.fail("holds " + std::to_string(ok) + " of " + std::to_string(present) + " trials, but n = " +
                   std::to_string(c.n) + " and successes = " + std::to_string(c.successes));
    s.cells.push_back(std::move(c));
  }
  if (const auto pv = root.find("physics_variants")) {
    s.reference_variant = pv->at("reference").asString();
    s.variants = pv->at("variants").asStringVector();
    s.variant_params = pv->at("params").asStringVector();
    if (std::find(s.variants.begin(), s.variants.end(), s.reference_variant) == s.variants.end())
      pv->at("reference").fail("reference variant '" + s.reference_variant + "' is not one of the variants");
    const JsonValue sc = pv->at("cells");
    if (!sc.isArray()) sc.fail("expected a list");
    for (std::size_t i = 0; i < sc.size(); ++i) {
      const JsonValue cj = sc[i];
      CellSensitivity c;
      c.terrain = cj.at("terrain").asString();
      c.policy = cj.at("policy").asString();
      const JsonValue vs = cj.at("variants");
      if (!vs.isArray()) vs.fail("expected a list");
      for (std::size_t k = 0; k < vs.size(); ++k) {
        const JsonValue vj = vs[k];
        VariantOutcome v;
        v.variant = vj.at("variant").asString();
        v.n = count(vj.at("n"));
        v.successes = count(vj.at("successes"));
        v.rate = vj.at("rate").asNumberOrNaN();
        v.paired = count(vj.at("paired"));
        v.lost = count(vj.at("lost"));
        v.gained = count(vj.at("gained"));
        v.p = vj.at("p").asNumberOrNaN();
        v.flip_rate = vj.at("flip_rate").asNumberOrNaN();
        if (v.lost + v.gained > v.paired || v.paired > v.n || v.successes > v.n)
          vj.fail("inconsistent counts: lost + gained <= paired <= n and successes <= n must hold");
        c.variants.push_back(v);
      }
      s.sensitivity.push_back(std::move(c));
    }
  }
  return s;
}

Summary loadSummary(const fs::path& p) {
  std::error_code ec;
  if (!fs::exists(p, ec)) throw Error(p.string() + ": no such file or run folder");
  if (!fs::is_directory(p, ec) && p.extension() == ".json") return readSummaryJson(p);
  return summarize(eval::readResults(p));
}

}  // namespace gecco::report
