#include "gecco/eval/perturbation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "gecco/core/error.hpp"
#include "gecco/core/suggest.hpp"

namespace gecco::eval {
namespace {

// Shortest text that reads back as the same double: labels and canonical lines stay short and a
// value never prints two ways.
std::string num(double v) { return fmt::format("{}", v); }

std::string list(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ", ") + num(x);
  return "[" + s + "]";
}

/// What an axis accepts and which way it gets harder.
struct Rule {
  const char* name;        ///< for messages ("friction_ground", "payload.mass")
  double lo, hi;           ///< allowed values
  bool lo_open = false;    ///< lo itself not allowed (motor strength > 0)
  bool integer = false;
  bool harder_up = true;   ///< harder as the value increases (payload, push, noise, latency)
  bool levels = true;      ///< may take levels
  const char* what = "";   ///< the quantity, for messages ("a coefficient of friction")
};

double readValue(const ConfigNode& n, const Rule& r) {
  double v;
  if (r.integer) {
    v = static_cast<double>(n.asInt());
  } else {
    v = n.asDouble();
    if (!std::isfinite(v)) n.fail(fmt::format("{} must be finite", r.name));
  }
  if (v < r.lo || (r.lo_open && v == r.lo))
    n.fail(fmt::format("{} must be {} {}{}, found {}", r.name, r.lo_open ? ">" : ">=", num(r.lo),
                       *r.what ? std::string(" (") + r.what + ")" : std::string(), n.asString()));
  if (v > r.hi) n.fail(fmt::format("{} must be <= {}, found {}", r.name, num(r.hi), n.asString()));
  return v;
}

/// A number, `{range: [lo, hi]}` or `{levels: [...]}` (levels strictly ordered easiest first).
AxisValue readAxis(const ConfigNode& n, const Rule& r) {
  AxisValue a;
  if (n.isScalar()) {
    a.value = readValue(n, r);
    return a;
  }
  if (!n.isMap())
    n.fail(fmt::format("{}: expected a number, {{range: [lo, hi]}}{}", r.name, r.levels ? " or {levels: [...]}" : ""));
  if (r.levels) n.allowKeys({"range", "levels"});
  else n.allowKeys({"range"});
  if (n.size() != 1) n.fail(fmt::format("{}: give one of range: or levels:, not both", r.name));
  if (const auto range = n.find("range")) {
    if (!range->isSequence() || range->size() != 2) range->fail("expected [lo, hi]");
    a.kind = AxisValue::Kind::Range;
    a.lo = readValue((*range)[0], r);
    a.hi = readValue((*range)[1], r);
    if (a.lo > a.hi) range->fail(fmt::format("range [{}, {}] has lo > hi", num(a.lo), num(a.hi)));
    return a;
  }
  const ConfigNode lv = n.at("levels");
  if (!lv.isSequence() || lv.size() == 0) lv.fail("expected a non-empty list of levels, easiest first");
  a.kind = AxisValue::Kind::Levels;
  for (std::size_t i = 0; i < lv.size(); ++i) {
    const double v = readValue(lv[i], r);
    if (i > 0) {
      const double prev = a.levels.back();
      if (r.harder_up ? !(v > prev) : !(v < prev))
        lv[i].fail(fmt::format("levels must be strictly ordered easiest first: {} gets harder as it {}, so each "
                               "level must be {} than the one before ({} after {})",
                               r.name, r.harder_up ? "increases" : "decreases", r.harder_up ? "higher" : "lower",
                               num(v), num(prev)));
    }
    a.levels.push_back(v);
  }
  return a;
}

const Rule kFriction{"friction_ground", 0.0, 10.0, false, false, false, true, "a coefficient of friction"};
const Rule kMass{"payload.mass", 0.0, 1000.0, false, false, true, true, "kg; a payload adds mass"};
const Rule kOffset{"payload.offset", -2.0, 2.0, false, false, true, false, "m"};
const Rule kSpeed{"push.speed", 0.0, 20.0, false, false, true, true, "m/s"};
const Rule kScale{"observation_noise.scale", 0.0, 100.0, false, false, true, true, "a factor on the noise"};
const Rule kMotor{"motor_strength", 0.0, 10.0, true, false, false, true, "a factor on the torque"};
const Rule kActLatency{"actuation_latency", 0, 1000, false, true, true, true, "physics steps"};
const Rule kObsLatency{"observation_latency", 0, 1000, false, true, true, true, "physics steps"};

std::string harder(const Rule& r) { return r.harder_up ? "(harder: higher)" : "(harder: lower)"; }

policy::NoiseSpec readNoise(const ConfigNode& n, const std::string& term) {
  if (!n.isMap()) n.fail("expected {uniform: [lo, hi]} or {gaussian: [mean, std]} for term '" + term + "'");
  n.allowKeys({"uniform", "gaussian"});
  if (n.size() != 1) n.fail("give one of uniform: or gaussian:");
  policy::NoiseSpec s;
  if (const auto u = n.find("uniform")) {
    const auto v = u->asDoubleVector(2);
    if (!(std::isfinite(v[0]) && std::isfinite(v[1]))) u->fail("expected finite numbers");
    if (v[0] > v[1]) u->fail(fmt::format("range [{}, {}] has lo > hi", num(v[0]), num(v[1])));
    s.kind = policy::NoiseSpec::Kind::Uniform;
    s.a = v[0];
    s.b = v[1];
  } else {
    const ConfigNode g = n.at("gaussian");
    const auto v = g.asDoubleVector(2);
    if (!(std::isfinite(v[0]) && std::isfinite(v[1]))) g.fail("expected finite numbers");
    if (v[1] < 0.0) g[1].fail(fmt::format("the standard deviation must be >= 0, found {}", num(v[1])));
    s.kind = policy::NoiseSpec::Kind::Gaussian;
    s.a = v[0];
    s.b = v[1];
  }
  return s;
}

const std::vector<std::string>& defaultNoiseTerms() {
  static const std::vector<std::string> t = {"base_lin_vel", "base_ang_vel", "projected_gravity",
                                             "joint_pos_rel", "joint_vel",   "height_scan"};
  return t;
}

struct LevelAxis {
  std::string name;
  const AxisValue* axis;
};

std::vector<LevelAxis> levelAxes(const Perturbations& p) {
  std::vector<LevelAxis> out;
  auto add = [&](const char* name, const AxisValue* a) {
    if (a && a->kind == AxisValue::Kind::Levels) out.push_back({name, a});
  };
  add("friction_ground", p.friction_ground ? &*p.friction_ground : nullptr);
  add("payload", p.payload ? &p.payload->mass : nullptr);
  add("push", p.push ? &p.push->speed : nullptr);
  add("observation_noise", p.observation_noise ? &p.observation_noise->scale : nullptr);
  add("motor_strength", p.motor_strength ? &*p.motor_strength : nullptr);
  add("actuation_latency", p.actuation_latency ? &*p.actuation_latency : nullptr);
  add("observation_latency", p.observation_latency ? &*p.observation_latency : nullptr);
  return out;
}

}  // namespace

std::string AxisValue::describe() const {
  switch (kind) {
    case Kind::Range: return "range [" + num(lo) + ", " + num(hi) + "]";
    case Kind::Levels: return "levels " + list(levels);
    default: return num(value);
  }
}

std::optional<policy::NoiseSpec> defaultObservationNoise(const std::string& term) {
  // IsaacLab, isaaclab_tasks/manager_based/locomotion/velocity/velocity_env_cfg.py, ObservationsCfg.PolicyCfg:
  // Unoise(n_min=-s, n_max=s); legged_gym's LeggedRobotCfg.noise.noise_scales give the same s.
  static const std::vector<std::pair<std::string, double>> kScales = {
      {"base_lin_vel", 0.1}, {"base_ang_vel", 0.2}, {"projected_gravity", 0.05},
      {"joint_pos_rel", 0.01}, {"joint_vel", 1.5},  {"height_scan", 0.1}};
  for (const auto& [name, s] : kScales)
    if (name == term) return policy::NoiseSpec{policy::NoiseSpec::Kind::Uniform, -s, s};
  return std::nullopt;
}

const std::vector<std::string>& perturbationAxisNames() {
  static const std::vector<std::string> n = {"friction_ground", "payload",        "push",
                                             "observation_noise", "motor_strength", "actuation_latency",
                                             "observation_latency"};
  return n;
}

Perturbations readPerturbations(const ConfigNode& node) {
  if (!node.isMap() || node.size() == 0)
    node.fail("expected a map of perturbation axes (" + [] {
      std::string s;
      for (const auto& n : perturbationAxisNames()) s += (s.empty() ? "" : ", ") + n;
      return s;
    }() + ")");
  node.allowKeys(perturbationAxisNames());
  Perturbations p;
  if (const auto n = node.find("friction_ground")) p.friction_ground = readAxis(*n, kFriction);
  if (const auto n = node.find("payload")) {
    if (!n->isMap()) n->fail("expected {mass: ..., offset: [x, y, z]}");
    n->allowKeys({"mass", "offset"});
    Perturbations::Payload pl;
    pl.mass = readAxis(n->at("mass"), kMass);
    if (const auto o = n->find("offset")) {
      if (!o->isSequence() || o->size() != 3) o->fail("expected [x, y, z] (m, base frame), each a number or {range: [lo, hi]}");
      for (std::size_t i = 0; i < 3; ++i) pl.offset[i] = readAxis((*o)[i], kOffset);
    }
    p.payload = pl;
  }
  if (const auto n = node.find("push")) {
    if (!n->isMap()) n->fail("expected {speed: ..., interval: [lo, hi] or times: [...], vertical: false}");
    n->allowKeys({"speed", "interval", "times", "vertical"});
    Perturbations::Push pu;
    pu.speed = readAxis(n->at("speed"), kSpeed);
    pu.vertical = n->getBool("vertical", false);
    if (n->has("interval") && n->has("times")) n->at("times").fail("give interval: or times:, not both");
    if (const auto iv = n->find("interval")) {
      const auto v = iv->asDoubleVector(2);
      if (!(v[0] >= 0.1 && v[1] <= 3600.0)) iv->fail("the interval must be within [0.1, 3600] s");
      if (v[0] > v[1]) iv->fail(fmt::format("range [{}, {}] has lo > hi", num(v[0]), num(v[1])));
      pu.interval_lo = v[0];
      pu.interval_hi = v[1];
    }
    if (const auto ts = n->find("times")) {
      pu.times = ts->asDoubleVector();
      if (pu.times.empty()) ts->fail("expected a non-empty list of times (s)");
      for (std::size_t i = 0; i < pu.times.size(); ++i) {
        if (!(pu.times[i] >= 0.0 && pu.times[i] <= 3600.0)) (*ts)[i].fail("a push time must be within [0, 3600] s");
        if (i > 0 && !(pu.times[i] > pu.times[i - 1])) (*ts)[i].fail("push times must be strictly increasing");
      }
    }
    p.push = pu;
  }
  if (const auto n = node.find("observation_noise")) {
    Perturbations::Noise no;
    if (n->isScalar()) {
      if (n->asString() != "default")
        n->fail("expected default (IsaacLab's velocity-task noise) or a map of term: {uniform|gaussian: [...]}");
      no.use_default = true;
    } else {
      if (!n->isMap() || n->size() == 0) n->fail("expected default or a map of term: {uniform|gaussian: [...]}");
      std::vector<std::string> allowed = policy::knownObservationTerms();
      allowed.push_back("default");
      allowed.push_back("scale");
      for (const std::string& k : n->keys()) {
        const ConfigNode v = n->at(k);
        if (k == "default") {
          no.use_default = v.asBool();
        } else if (k == "scale") {
          no.scale = readAxis(v, kScale);
        } else {
          const auto& terms = policy::knownObservationTerms();
          if (std::find(terms.begin(), terms.end(), k) == terms.end())
            n->allowKeys(allowed);  // names the key with the closest term
          TermNoiseSpec t;
          t.term = k;
          t.noise = readNoise(v, k);
          t.file = v.file();
          t.line = v.line();
          t.key = v.keyPath();
          no.terms.push_back(t);
        }
      }
    }
    if (no.use_default)
      for (const auto& term : defaultNoiseTerms()) {
        const bool given = std::any_of(no.terms.begin(), no.terms.end(), [&](const auto& t) { return t.term == term; });
        if (!given) no.terms.push_back({term, *defaultObservationNoise(term), true, "", "", 0});
      }
    p.observation_noise = no;
  }
  if (const auto n = node.find("motor_strength")) p.motor_strength = readAxis(*n, kMotor);
  if (const auto n = node.find("actuation_latency")) p.actuation_latency = readAxis(*n, kActLatency);
  if (const auto n = node.find("observation_latency")) p.observation_latency = readAxis(*n, kObsLatency);
  return p;
}

std::vector<std::string> Perturbations::describe() const {
  std::vector<std::string> out;
  if (friction_ground) out.push_back("friction_ground: " + friction_ground->describe() + " " + harder(kFriction));
  if (payload) {
    std::string off;
    for (const auto& c : payload->offset) off += (off.empty() ? "" : ", ") + c.describe();
    out.push_back("payload: mass " + payload->mass.describe() + " kg at [" + off + "] m in the base frame " +
                  harder(kMass));
  }
  if (push) {
    const std::string when =
        push->times.empty() ? fmt::format("every range [{}, {}] s", num(push->interval_lo), num(push->interval_hi))
                            : "at " + list(push->times) + " s";
    out.push_back("push: speed " + push->speed.describe() + " m/s, " + when + ", " +
                  (push->vertical ? "any direction" : "horizontal direction") + " " + harder(kSpeed));
  }
  if (observation_noise) {
    std::string terms;
    for (const auto& t : observation_noise->terms)
      terms += (terms.empty() ? "" : ", ") + t.term + " " + t.noise.describe() + (t.from_default ? " (default)" : "");
    out.push_back("observation_noise: " + terms + "; scale " + observation_noise->scale.describe() + " " +
                  harder(kScale));
  }
  if (motor_strength) out.push_back("motor_strength: " + motor_strength->describe() + " " + harder(kMotor));
  if (actuation_latency)
    out.push_back("actuation_latency: " + actuation_latency->describe() + " physics steps added " + harder(kActLatency));
  if (observation_latency)
    out.push_back("observation_latency: " + observation_latency->describe() + " physics steps added " +
                  harder(kObsLatency));
  return out;
}

namespace {

const Rule& ruleOfAxis(const std::string& axis) {
  static const std::vector<std::pair<std::string, const Rule*>> rules = {
      {"friction_ground", &kFriction},    {"payload", &kMass},          {"push", &kSpeed},
      {"observation_noise", &kScale},     {"motor_strength", &kMotor},  {"actuation_latency", &kActLatency},
      {"observation_latency", &kObsLatency}};
  for (const auto& [name, rule] : rules)
    if (name == axis) return *rule;
  std::string known;
  for (const auto& n : perturbationAxisNames()) known += (known.empty() ? "" : ", ") + n;
  throw Error("unknown perturbation axis '" + axis + "'" + didYouMean(axis, perturbationAxisNames()) + " (known: " +
              known + ")");
}

}  // namespace

bool axisHarderUp(const std::string& axis) { return ruleOfAxis(axis).harder_up; }

std::vector<std::string> levelAxisNames(const Perturbations& p) {
  std::vector<std::string> out;
  for (const auto& a : levelAxes(p)) out.push_back(a.name);
  return out;
}

void setAxisLevels(Perturbations& p, const std::string& axis, const std::vector<double>& levels) {
  const Rule& r = ruleOfAxis(axis);
  if (levels.empty()) throw Error("no levels given for " + axis);
  AxisValue a;
  a.kind = AxisValue::Kind::Levels;
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const double v = levels[i];
    if (!std::isfinite(v)) throw Error(fmt::format("{} must be finite", r.name));
    if (r.integer && v != std::floor(v))
      throw Error(fmt::format("{} is a whole number of {}, found {}", r.name, r.what, num(v)));
    if (v < r.lo || (r.lo_open && v == r.lo) || v > r.hi)
      throw Error(fmt::format("{} must be {} {} and <= {}{}, found {}", r.name, r.lo_open ? ">" : ">=", num(r.lo),
                              num(r.hi), *r.what ? std::string(" (") + r.what + ")" : std::string(), num(v)));
    if (i > 0 && (r.harder_up ? !(v > levels[i - 1]) : !(v < levels[i - 1])))
      throw Error(fmt::format("levels must be strictly ordered easiest first: {} gets harder as it {}, so each level "
                              "must be {} than the one before ({} after {})",
                              r.name, r.harder_up ? "increases" : "decreases", r.harder_up ? "higher" : "lower",
                              num(v), num(levels[i - 1])));
    a.levels.push_back(v);
  }
  if (axis == "friction_ground") {
    p.friction_ground = a;
  } else if (axis == "payload") {
    if (!p.payload) p.payload = Perturbations::Payload{};
    p.payload->mass = a;
  } else if (axis == "push") {
    if (!p.push) p.push = Perturbations::Push{};
    p.push->speed = a;
  } else if (axis == "observation_noise") {
    if (!p.observation_noise) {
      Perturbations::Noise no;
      no.use_default = true;
      for (const auto& term : defaultNoiseTerms()) no.terms.push_back({term, *defaultObservationNoise(term), true, "", "", 0});
      p.observation_noise = no;
    }
    p.observation_noise->scale = a;
  } else if (axis == "motor_strength") {
    p.motor_strength = a;
  } else if (axis == "actuation_latency") {
    p.actuation_latency = a;
  } else {
    p.observation_latency = a;
  }
}

std::size_t Perturbations::levelCount() const {
  std::size_t n = 1;
  for (const auto& a : levelAxes(*this)) n *= a.axis->levels.size();
  return n;
}

std::vector<std::string> Perturbations::levelLabels() const {
  const auto axes = levelAxes(*this);
  if (axes.empty()) return {};
  std::vector<std::string> out;
  const std::size_t n = levelCount();
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::string> parts(axes.size());
    std::size_t rest = i;
    for (std::size_t j = axes.size(); j-- > 0;) {
      const auto& lv = axes[j].axis->levels;
      parts[j] = axes[j].name + "=" + num(lv[rest % lv.size()]);
      rest /= lv.size();
    }
    std::string label;
    for (const auto& s : parts) label += (label.empty() ? "" : ",") + s;
    out.push_back(label);
  }
  return out;
}

TrialPerturbation drawPerturbation(const Perturbations& p, const TrialKey& key, int level_index, double time_limit) {
  // The level's index on each axis with levels (the first axis slowest, as levelLabels()).
  const auto axes = levelAxes(p);
  std::vector<std::pair<const AxisValue*, double>> at_level;
  if (level_index >= 0) {
    std::size_t rest = static_cast<std::size_t>(level_index);
    for (std::size_t j = axes.size(); j-- > 0;) {
      const auto& lv = axes[j].axis->levels;
      at_level.emplace_back(axes[j].axis, lv[rest % lv.size()]);
      rest /= lv.size();
    }
  }
  auto value = [&](const AxisValue& a, Rng& rng, bool integer) -> double {
    switch (a.kind) {
      case AxisValue::Kind::Range:
        return integer ? static_cast<double>(rng.uniformInt(static_cast<std::int64_t>(a.lo), static_cast<std::int64_t>(a.hi)))
                       : rng.uniform(a.lo, a.hi);
      case AxisValue::Kind::Levels:
        for (const auto& [axis, v] : at_level)
          if (axis == &a) return v;
        return a.levels.front();  // a trial spec without a level (built by hand): the easiest
      default: return a.value;
    }
  };
  TrialPerturbation t;
  if (p.friction_ground) {
    Rng rng = Rng::forKey(key, "perturb/friction_ground");
    t.friction_ground = value(*p.friction_ground, rng, false);
  }
  if (p.payload) {
    Rng rng = Rng::forKey(key, "perturb/payload");
    t.payload_mass = value(p.payload->mass, rng, false);
    for (int i = 0; i < 3; ++i) t.payload_offset_B[i] = value(p.payload->offset[i], rng, false);
  }
  if (p.push) {
    Rng rng = Rng::forKey(key, "perturb/push");
    const double speed = value(p.push->speed, rng, false);
    t.push_speed = speed;
    // Per push: its time (an interval draw, unless the times are given), then its direction, so a
    // longer time limit only adds pushes after the same first ones.
    auto direction = [&]() -> Vec3 {
      if (!p.push->vertical) {
        const double phi = rng.uniform(0.0, 2.0 * M_PI);
        return Vec3(std::cos(phi), std::sin(phi), 0.0);
      }
      const double z = rng.uniform(-1.0, 1.0), phi = rng.uniform(0.0, 2.0 * M_PI), r = std::sqrt(1.0 - z * z);
      return Vec3(r * std::cos(phi), r * std::sin(phi), z);
    };
    if (!p.push->times.empty()) {
      for (double time : p.push->times) {
        if (time >= time_limit) break;
        t.pushes.push_back({time, speed * direction()});
      }
    } else {
      double time = 0.0;
      for (;;) {
        time += rng.uniform(p.push->interval_lo, p.push->interval_hi);
        if (time >= time_limit) break;
        t.pushes.push_back({time, speed * direction()});
      }
    }
  }
  if (p.observation_noise) {
    Rng rng = Rng::forKey(key, "perturb/observation_noise");
    t.noise_scale = value(p.observation_noise->scale, rng, false);
  }
  if (p.motor_strength) {
    Rng rng = Rng::forKey(key, "perturb/motor_strength");
    t.motor_strength = value(*p.motor_strength, rng, false);
  }
  if (p.actuation_latency) {
    Rng rng = Rng::forKey(key, "perturb/actuation_latency");
    t.actuation_latency = static_cast<int>(value(*p.actuation_latency, rng, true));
    t.has_actuation_latency = true;
  }
  if (p.observation_latency) {
    Rng rng = Rng::forKey(key, "perturb/observation_latency");
    t.observation_latency = static_cast<int>(value(*p.observation_latency, rng, true));
    t.has_observation_latency = true;
  }
  return t;
}

std::vector<PerturbationValue> perturbationRecord(const TrialPerturbation& t, int pushes_applied, double first_push_time) {
  std::vector<PerturbationValue> r;
  if (t.friction_ground) r.push_back({"friction_ground", {*t.friction_ground}, false});
  if (t.payload_mass) {
    r.push_back({"payload_mass", {*t.payload_mass}, false});
    r.push_back({"payload_offset", {t.payload_offset_B.x(), t.payload_offset_B.y(), t.payload_offset_B.z()}, false});
  }
  if (t.push_speed) {
    r.push_back({"push_speed", {*t.push_speed}, false});
    r.push_back({"pushes", {double(pushes_applied)}, true});
    if (pushes_applied > 0) r.push_back({"first_push", {first_push_time}, false});
  }
  if (t.noise_scale) r.push_back({"observation_noise", {*t.noise_scale}, false});
  if (t.motor_strength) r.push_back({"motor_strength", {*t.motor_strength}, false});
  if (t.has_actuation_latency) r.push_back({"actuation_latency", {double(t.actuation_latency)}, true});
  if (t.has_observation_latency) r.push_back({"observation_latency", {double(t.observation_latency)}, true});
  return r;
}

std::vector<policy::NoiseSpec> layoutNoise(const Perturbations& p, const policy::ObservationLayout& layout,
                                           double scale) {
  std::vector<policy::NoiseSpec> out(layout.terms.size());
  if (!p.observation_noise) return out;
  for (std::size_t i = 0; i < layout.terms.size(); ++i)
    for (const auto& t : p.observation_noise->terms)
      if (t.term == layout.terms[i].name) {
        // k times the noise: U(k lo, k hi), N(k mean, k std).
        out[i] = t.noise;
        out[i].a *= scale;
        out[i].b *= scale;
      }
  return out;
}

std::string noiseStreamName(const policy::ObservationLayout& layout, std::size_t term) {
  const std::string& name = layout.terms.at(term).name;
  for (std::size_t i = 0; i < term; ++i)
    if (layout.terms[i].name == name) return "perturb/noise/" + name + "#" + std::to_string(term);
  return "perturb/noise/" + name;
}

std::string cellTerrain(const std::string& terrain, const std::string& level) {
  return level.empty() ? terrain : terrain + " @ " + level;
}

}  // namespace gecco::eval
