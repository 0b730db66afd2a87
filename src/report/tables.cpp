#include "gecco/report/tables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "gecco/report/report.hpp"

namespace gecco::report {

namespace {

std::string joined(const std::vector<std::string>& parts, const std::string& sep) {
  std::string o;
  for (const auto& p : parts) o += (o.empty() ? "" : sep) + p;
  return o;
}

std::string countsOf(std::int64_t successes, std::int64_t n) { return fmt::format("{}/{}", successes, n); }

std::string intervalText(const Interval& i) { return fmt::format("[{}, {}]", percentText(i.lo), percentText(i.hi)); }

CountsLine countsLine(const Summary& s) {
  CountsLine c;
  c.trials = fmt::format("{} trials", s.total_trials);
  if (s.seeds > 0 && s.trials_per_seed > 0) {
    c.shape = {fmt::format("{} terrains", s.terrains.size()), fmt::format("{} policies", s.policies.size())};
    // A variant run's total counts every variant's trials, so the shape must name them to multiply out.
    if (s.variants.size() > 1) c.shape.push_back(fmt::format("{} physics variants", s.variants.size()));
    c.shape.push_back(fmt::format("{} seeds", s.seeds));
    c.shape.push_back(fmt::format("{} trials", s.trials_per_seed));
  }
  if (s.level_search) {
    c.note = fmt::format("a level search: {} of the full grid's {} trials", s.total_trials, s.expected_trials);
  } else if (s.expected_trials > 0 && s.total_trials < s.expected_trials) {
    c.note = fmt::format("incomplete: {} of {} trials", s.total_trials, s.expected_trials);
    c.incomplete = true;
  }
  return c;
}

CellRow cellRow(const CellSummary& c) {
  CellRow r;
  r.terrain = c.terrain;
  r.policy = c.policy;
  r.n = std::to_string(c.n);
  r.mean = percentText(c.mean_rate);
  r.stddev = std::isfinite(c.std_rate) ? percentText(c.std_rate) : "";
  r.mean_std = r.stddev.empty() ? r.mean : r.mean + " ± " + r.stddev;
  r.pooled = {percentText(c.pooled_rate), "", countsOf(c.successes, c.n)};
  r.wilson = intervalText(c.wilson95);
  std::vector<std::string> seeds;
  for (const auto& sr : c.seeds) seeds.push_back(percentText(sr.rate));
  r.per_seed = joined(seeds, " / ");
  r.distance = fmt::format("{:.2f}", c.mean_distance);
  r.time = fmt::format("{:.2f}", c.mean_time);
  r.leg_contact = percentText(c.mean_leg_contact);
  std::vector<std::string> fails;
  for (const auto& [name, n] : c.failures) fails.push_back(fmt::format("{} {}", name, n));
  r.failures = fails.empty() ? "-" : joined(fails, ", ");
  return r;
}

IdentityTable identityTable(const Summary& s) {
  IdentityTable t;
  const std::string why = s.identities_note.empty() ? std::string("the run's header predates policy identities.")
                                                    : s.identities_note;
  if (s.identities.empty()) {
    t.note = "Not recorded: " + why;
    return t;
  }
  bool later = false;
  for (const auto& id : s.identities) {
    later |= id.recorded != policy::IdentitySource::Run;
    IdentityRow r;
    r.role = id.role;
    r.kind = id.kind;
    r.policy_file = id.policy_file;
    r.policy_sha256 = id.policy_sha256;
    r.has_checkpoint = id.has_checkpoint;
    if (id.has_checkpoint) {
      r.checkpoint = id.checkpoint;
      r.bytes = std::to_string(id.checkpoint_bytes);
      r.checkpoint_sha256 = id.checkpoint_sha256;
      const std::string producer = id.producer + (id.producer_version.empty() ? "" : " " + id.producer_version);
      r.producer = producer.empty() ? "-" : producer;
      std::vector<std::string> keys;
      for (const auto& kv : id.metadata) keys.push_back(kv.first);
      r.metadata = keys.empty() ? "none" : joined(keys, ", ");
    }
    t.rows.push_back(std::move(r));
  }
  if (later) t.note = "Computed at report time, not by the run: " + why;
  return t;
}

SensitivityTable sensitivityTable(const Summary& s) {
  SensitivityTable t;
  t.reference = s.reference_variant;
  t.variants = s.variant_params;
  for (const auto& c : s.sensitivity) {
    double worst = 0.0;
    for (const auto& v : c.variants) {
      VariantRow r;
      r.terrain = c.terrain;
      r.policy = c.policy;
      r.variant = v.variant;
      r.reference = v.variant == s.reference_variant;
      r.success = {percentText(v.rate), "", countsOf(v.successes, v.n)};
      r.paired = std::to_string(v.paired);
      r.lost = r.reference ? "-" : std::to_string(v.lost);
      r.gained = r.reference ? "-" : std::to_string(v.gained);
      r.p = r.reference ? "-" : pValueText(v.p);
      r.flip_rate = r.reference ? "-" : percentText(v.flip_rate);
      if (!r.reference && std::isfinite(v.flip_rate)) worst = std::max(worst, v.flip_rate);
      t.rows.push_back(std::move(r));
    }
    // A flip rate of exactly 5 % is stable: 3 / 60 may round a hair above the constant 0.05.
    (worst <= kPhysicsStableFlipRate + 1e-12 ? t.stable : t.unstable)
        .push_back(fmt::format("{}/{} ({} %)", c.terrain, c.policy, percentText(worst)));
  }
  return t;
}

RateText levelRate(const SearchLevel& l) {
  if (l.n == 0) return {};
  return {percentText(l.rate), intervalText(l.wilson95), countsOf(l.successes, l.n)};
}

}  // namespace

std::string percentText(double v, int decimals) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", 100.0 * v, decimals) : std::string("-");
}

std::string settingPercentText(double v) {
  if (!std::isfinite(v)) return "-";
  std::string t = fmt::format("{:.2f}", 100.0 * v);
  while (t.back() == '0') t.pop_back();
  if (t.back() == '.') t.pop_back();
  return t;
}

std::string pValueText(double p) { return p < 1e-4 ? fmt::format("{:.1e}", p) : fmt::format("{:.4f}", p); }

std::string RateText::text(const std::string& unit) const {
  if (percent.empty()) return "-";
  std::string t = percent == "-" ? percent : percent + unit;
  if (!interval.empty()) t += " " + interval;
  if (!counts.empty()) t += " (" + counts + ")";
  return t;
}

std::string CountsLine::text(const std::string& times, const std::string& open, const std::string& close) const {
  std::string line = trials;
  if (!shape.empty()) line += " (" + joined(shape, times) + ")";
  if (!note.empty()) line += " — " + (incomplete ? open + note + close : note);
  return line;
}

RobotText robotText(const eval::RobotIdentity& id) {
  RobotText r;
  r.name = id.name;
  r.line = id.line();
  if (id.known()) {
    r.mass = fmt::format("{:.3f} kg", id.mass_kg);
    r.robot_yaml = id.robot_yaml;
    r.robot_yaml_sha256 = id.robot_yaml_sha256;
    r.urdf = id.urdf;
    r.urdf_sha256 = id.urdf_sha256;
  } else {
    r.note = id.note;
  }
  return r;
}

const CellRow* ReportTables::find(const std::string& terrain, const std::string& policy) const {
  for (const auto& c : cells)
    if (c.terrain == terrain && c.policy == policy) return &c;
  return nullptr;
}

ReportTables reportTables(const Summary& s) {
  ReportTables t;
  t.simulator = s.sim_params.empty() ? "-" : s.sim_params;
  t.counts = countsLine(s);
  t.robot = robotText(s.robot);
  t.terrains = s.terrains;
  t.policies = s.policies;
  for (const auto& c : s.cells) {
    t.cells.push_back(cellRow(c));
    if (std::isfinite(c.mean_stages))
      t.stages.push_back({c.terrain, c.policy, std::to_string(c.n), fmt::format("{:.1f}", c.mean_stages),
                          fmt::format("{:.1f}", c.mean_plan_stages), percentText(c.stage_share)});
  }
  t.identities = identityTable(s);
  if (!s.variants.empty()) t.sensitivity = sensitivityTable(s);
  if (s.level_search) t.level_search = levelSearchTable(*s.level_search);
  return t;
}

LevelSearchTable levelSearchTable(const LevelSearchSummary& s) {
  LevelSearchTable t;
  t.axis = s.axis;
  t.threshold = settingPercentText(s.threshold);
  t.harder = s.harder_up ? "increases" : "decreases";
  if (!s.pairs.empty())
    for (const auto& l : s.pairs.front().levels) t.level_values.push_back(levelValueText(l.value));
  for (const auto& p : s.pairs) {
    LevelSearchRow r;
    r.policy = p.policy;
    r.terrain = p.terrain;
    if (!p.done) {
      r.passing = "(search not finished)";
      r.next = "-";
    } else {
      r.passing_is_level = p.passing >= 0;
      r.passing = r.passing_is_level ? levelValueText(p.levels[std::size_t(p.passing)].value) : "none";
      if (r.passing_is_level) r.passing_rate = levelRate(p.levels[std::size_t(p.passing)]);
      const std::size_t next = std::size_t(p.passing + 1);
      r.next_is_level = next < p.levels.size();
      r.next = r.next_is_level ? levelValueText(p.levels[next].value) : "(hardest passed)";
      if (r.next_is_level) r.next_rate = levelRate(p.levels[next]);
      r.passing_index = p.passing;
    }
    std::vector<std::string> run;
    for (const auto& l : p.levels) {
      r.levels.push_back(l.n == 0 ? "·" : percentText(l.rate) + (l.complete ? "" : " (partial)"));
      if (l.n > 0) run.push_back(levelValueText(l.value) + ": " + r.levels.back());
    }
    r.levels_run = joined(run, "; ");
    for (const auto& [easier, harder] : p.breaks) {
      const SearchLevel& a = p.levels[std::size_t(easier)];
      const SearchLevel& b = p.levels[std::size_t(harder)];
      t.breaks.push_back({p.policy, p.terrain, percentText(b.rate), levelValueText(b.value), percentText(a.rate),
                          levelValueText(a.value), b.wilson95.lo <= a.wilson95.hi});
    }
    t.rows.push_back(std::move(r));
  }
  t.trials = std::to_string(s.trials);
  t.full_grid = std::to_string(s.full_grid);
  if (s.full_grid > 0) t.share = percentText(double(s.trials) / double(s.full_grid), 0);
  return t;
}

}  // namespace gecco::report
