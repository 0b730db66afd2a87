#include "results_json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "gecco/core/error.hpp"

namespace gecco::eval {

namespace {

std::string hex16(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

bool parseHex16(const std::string& s, std::uint64_t* out) {
  if (s.size() != 16) return false;
  std::uint64_t v = 0;
  for (char c : s) {
    int d;
    if (c >= '0' && c <= '9') d = c - '0';
    else if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
    else if (c >= 'A' && c <= 'F') d = c - 'A' + 10;
    else return false;
    v = (v << 4) | std::uint64_t(d);
  }
  *out = v;
  return true;
}

// Field readers over core's JsonValue: every error names the file, the line and the key.
std::uint32_t u32(const JsonValue& v, const char* key) {
  return static_cast<std::uint32_t>(v.at(key).asUInt(std::numeric_limits<std::uint32_t>::max()));
}
int i32(const JsonValue& v, const char* key) {
  return static_cast<int>(v.at(key).asInt(std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
}

}  // namespace

bool isResultsHeader(const JsonValue& j) {
  return j.hasFormat(kResultsFormatName);
}

std::string trialToJson(const TrialResult& r) {
  JsonOut j = JsonOut::object();
  j.set("terrain", r.terrain).set("policy", r.policy);
  // Only with variants (levels), so that the line of a run without them is byte for byte as before.
  if (!r.variant.empty()) j.set("variant", r.variant);
  if (!r.level.empty()) j.set("level", r.level);
  j.set("seed", r.seed_index)
      .set("trial", r.trial_index)
      .set("key", hex16(r.key))
      .set("success", r.success)
      .set("outcome", outcomeName(r.outcome))
      .set("distance", r.distance)
      .set("time", r.time)
      .set("stages", r.stages_reached)
      .set("tracking_error", r.mean_tracking_error)
      .set("step_length", r.step_length)
      .set("leg_contact", r.leg_contact);
  // Only with perturbations, so that the line of a run without them is byte for byte as before.
  if (!r.perturbation.empty()) {
    // A count (pushes, latency steps) reads back as an integer, so it is written as one.
    auto one = [](double v, bool integer) {
      return integer && std::isfinite(v) ? JsonOut(static_cast<long long>(v)) : JsonOut(v);
    };
    JsonOut p = JsonOut::object();
    for (const auto& v : r.perturbation) {
      if (v.values.size() == 1) {
        p.set(v.name, one(v.values[0], v.integer));
      } else {
        JsonOut a = JsonOut::array();
        for (double x : v.values) a.push(one(x, v.integer));
        p.set(v.name, a);
      }
    }
    j.set("perturbation", p);
  }
  return j.dump();
}

std::string headerToJson(const RunHeader& h) {
  JsonOut j = JsonOut::object();
  j.set("format", kResultsFormatName)
      .set("version", h.format_version)
      .set("suite", h.suite_name)
      .set("suite_digest", h.suite_digest)
      .set("revision", h.revision)
      .set("sim_params", h.sim_params)
      .set("shard", h.shard.str())
      .set("created", h.created)
      .set("terrains", h.terrains)
      .set("policies", h.policies)
      .set("seeds", h.seeds)
      .set("trials", h.trials);
  // Each written only when present, so that a header without them reads and writes as it always did.
  if (!h.contracts.empty()) j.set("contracts", h.contracts);
  if (!h.identities.empty()) j.set("identities", JsonOut::parsed(policy::identitiesToJson(h.identities)));
  if (!h.robot.name.empty()) j.set("robot", JsonOut::parsed(robotIdentityToJson(h.robot)));
  if (!h.variants.empty())
    j.set("variants", h.variants).set("reference_variant", h.reference_variant).set("variant_params", h.variant_params);
  if (!h.perturbations.empty()) j.set("perturbations", h.perturbations);
  if (!h.levels.empty()) j.set("levels", h.levels);
  return j.dump();
}

RunHeader headerFromJson(const JsonValue& j) {
  RunHeader h;
  h.format_version = i32(j, "version");
  if (h.format_version != kResultsFormatVersion)
    j.at("version").fail("results format version " + std::to_string(h.format_version) +
                         "; this binary reads version " + std::to_string(kResultsFormatVersion));
  h.suite_name = j.at("suite").asString();
  h.suite_digest = j.at("suite_digest").asString();
  h.revision = j.at("revision").asString();
  h.sim_params = j.at("sim_params").asString();
  try {
    h.shard = Shard::parse(j.at("shard").asString());
  } catch (const ConfigError&) {
    throw;
  } catch (const Error& e) {
    j.at("shard").fail(e.what());
  }
  h.created = j.at("created").asString();
  h.terrains = j.at("terrains").asStringVector();
  h.policies = j.at("policies").asStringVector();
  h.seeds = u32(j, "seeds");
  h.trials = u32(j, "trials");
  if (const auto c = j.find("contracts")) {
    h.contracts = c->asStringVector();
    if (h.contracts.size() != h.policies.size())
      c->fail("expected one contract per policy (" + std::to_string(h.policies.size()) + "), got " +
              std::to_string(h.contracts.size()));
  }
  if (const auto ids = j.find("identities")) {
    h.identities = policy::identitiesFromJson(*ids);
    if (h.identities.size() != h.policies.size())
      ids->fail("expected one identity per policy (" + std::to_string(h.policies.size()) + "), got " +
                std::to_string(h.identities.size()));
    for (std::size_t i = 0; i < h.identities.size(); ++i)
      if (h.identities[i].role != h.policies[i])
        (*ids)[i].fail("identity " + std::to_string(i) + " is of policy '" + h.identities[i].role +
                       "', the header's policy " + std::to_string(i) + " is '" + h.policies[i] + "'");
  }
  if (const auto r = j.find("robot")) h.robot = robotIdentityFromJson(*r);
  if (const auto v = j.find("variants")) {
    h.variants = v->asStringVector();
    if (h.variants.empty()) v->fail("expected at least one physics variant");
    h.reference_variant = j.at("reference_variant").asString();
    if (std::find(h.variants.begin(), h.variants.end(), h.reference_variant) == h.variants.end())
      j.at("reference_variant").fail("reference variant '" + h.reference_variant + "' is not one of the variants");
    h.variant_params = j.at("variant_params").asStringVector();
    if (h.variant_params.size() != h.variants.size())
      j.at("variant_params").fail("expected one parameter line per variant (" + std::to_string(h.variants.size()) +
                                  "), got " + std::to_string(h.variant_params.size()));
  }
  if (const auto p = j.find("perturbations")) {
    h.perturbations = p->asStringVector();
    if (h.perturbations.empty()) p->fail("expected at least one perturbation axis");
  }
  if (const auto l = j.find("levels")) {
    h.levels = l->asStringVector();
    if (h.levels.empty()) l->fail("expected at least one perturbation level");
    if (h.perturbations.empty()) l->fail("perturbation levels in a header without perturbations");
    if (std::set<std::string>(h.levels.begin(), h.levels.end()).size() != h.levels.size())
      l->fail("a perturbation level is listed twice");
  }
  return h;
}

TrialResult trialFromJson(const JsonValue& j) {
  if (!j.isObject()) j.fail("corrupt trial record: not a JSON object");
  TrialResult t;
  t.terrain = j.at("terrain").asString();
  t.policy = j.at("policy").asString();
  if (const auto v = j.find("variant")) t.variant = v->asString();
  if (const auto l = j.find("level")) t.level = l->asString();
  t.seed_index = u32(j, "seed");
  t.trial_index = u32(j, "trial");
  if (!parseHex16(j.at("key").asString(), &t.key)) j.at("key").fail("expected 16 hex digits");
  t.success = j.at("success").asBool();
  const std::string outcome = j.at("outcome").asString();
  if (!parseOutcome(outcome, &t.outcome)) j.at("outcome").fail("unknown outcome '" + outcome + "'");
  if (t.success != (t.outcome == Outcome::Success))
    j.at("success").fail("disagrees with outcome '" + outcome + "'");
  t.distance = j.at("distance").asNumberOrNaN();
  t.time = j.at("time").asNumberOrNaN();
  t.stages_reached = i32(j, "stages");
  t.mean_tracking_error = j.at("tracking_error").asNumberOrNaN();
  t.step_length = j.at("step_length").asNumberOrNaN();
  // Absent from records written before it existed: unknown, not zero.
  const auto legs = j.find("leg_contact");
  t.leg_contact = legs ? legs->asNumberOrNaN() : std::numeric_limits<double>::quiet_NaN();
  if (const auto p = j.find("perturbation")) {
    if (!p->isObject()) p->fail("expected an object of axis: value");
    for (const std::string& name : p->keys()) {
      const JsonValue v = p->at(name);
      PerturbationValue pv;
      pv.name = name;
      auto isInt = [](const JsonValue& x) { return x.kind() == JsonValue::Kind::Int || x.kind() == JsonValue::Kind::UInt; };
      if (v.isArray()) {
        pv.integer = v.size() > 0;
        for (std::size_t i = 0; i < v.size(); ++i) {
          if (!v[i].isNumber() && !v[i].isNull()) v[i].fail("expected a number");
          pv.values.push_back(v[i].asNumberOrNaN());
          pv.integer = pv.integer && isInt(v[i]);
        }
      } else {
        if (!v.isNumber() && !v.isNull()) v.fail("expected a number or a list of numbers");
        pv.values.push_back(v.asNumberOrNaN());
        pv.integer = isInt(v);
      }
      t.perturbation.push_back(std::move(pv));
    }
  }
  return t;
}

}  // namespace gecco::eval
