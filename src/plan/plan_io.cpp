#include "gecco/plan/plan_io.hpp"

#include <fmt/core.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "gecco/core/error.hpp"

namespace gecco::plan {

namespace {

constexpr const char* kFormatTag = "gecco-contact-plan";

Vec3 readVec3(const ConfigNode& n) {
  const auto v = n.asDoubleVector(3);
  for (double x : v)
    if (!std::isfinite(x)) n.fail("coordinates must be finite");
  return Vec3(v[0], v[1], v[2]);
}

ContactMode readMode(const ConfigNode& foot) {
  const std::string m = foot.getEnum("mode", {"ground", "manipulation"}, std::string("ground"));
  return m == "manipulation" ? ContactMode::Manipulation : ContactMode::Ground;
}

FootTarget readFoot(const ConfigNode& n) {
  n.allowKeys({"center", "radius", "duration", "mode"});
  FootTarget t;
  t.center_W = readVec3(n.at("center"));
  if (auto r = n.find("radius")) {
    const double radius = r->asDouble();
    if (!(radius > 0.0) || !std::isfinite(radius))
      r->fail(fmt::format("radius must be a positive finite distance in m, found {}", radius));
    t.radius = radius;
  }
  if (auto d = n.find("duration")) {
    const long long dur = d->asInt();
    if (dur < 1) d->fail(fmt::format("duration must be at least 1 policy step, found {}", dur));
    if (dur > std::numeric_limits<int>::max()) d->fail("duration is too large");
    t.duration = static_cast<int>(dur);
  }
  t.mode = readMode(n);
  return t;
}

}  // namespace

const char* modeName(ContactMode mode) {
  return mode == ContactMode::Manipulation ? "manipulation" : "ground";
}

PlanFormat planFormatFor(const std::filesystem::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".json") return PlanFormat::Json;
  if (ext == ".yaml" || ext == ".yml") return PlanFormat::Yaml;
  throw Error(fmt::format("plan file '{}': unknown extension '{}' (expected .json, .yaml or .yml)",
                          file.string(), ext));
}

ContactPlan planFromConfig(const ConfigNode& root) {
  if (!root.isMap()) root.fail("a plan file must be a map with 'foot_names' and 'stages'");
  root.allowKeys({"format", "version", "foot_names", "stages"});
  if (auto f = root.find("format"))
    if (f->asString() != kFormatTag)
      f->fail(fmt::format("expected '{}', found '{}'", kFormatTag, f->asString()));
  root.getInt("version", 1, 1, 1);

  ContactPlan plan;
  const ConfigNode names = root.at("foot_names");
  plan.foot_names = names.asStringVector();
  if (plan.foot_names.empty()) names.fail("a plan needs at least one foot");
  {
    std::set<std::string> seen;
    for (const auto& n : plan.foot_names)
      if (!seen.insert(n).second) names.fail("foot '" + n + "' is listed twice");
  }

  const ConfigNode stages = root.at("stages");
  if (!stages.isSequence()) stages.fail("expected a list of stages");
  if (stages.size() > kMaxPlanStages)
    stages.fail(fmt::format("{} stages; the limit is {} (more than any trial can walk: see plan_io.hpp)",
                            stages.size(), kMaxPlanStages));
  for (std::size_t s = 0; s < stages.size(); ++s) {
    const ConfigNode st = stages[s];
    if (!st.isMap()) st.fail("a stage must be a map with 'feet'");
    st.allowKeys({"independent", "base", "feet"});
    Stage stage;
    stage.independent = st.getBool("independent", false);
    if (auto b = st.find("base")) {
      b->allowKeys({"position", "yaw"});
      BaseTarget base;
      base.p_W = readVec3(b->at("position"));
      base.yaw = b->getDouble("yaw", 0.0);
      if (!std::isfinite(base.yaw)) b->at("yaw").fail("yaw must be finite");
      stage.base = base;
    }
    const ConfigNode feet = st.at("feet");
    if (!feet.isMap()) feet.fail("expected a map from foot name to target");
    feet.allowKeys(plan.foot_names);  // a foot the plan does not declare is an unknown key
    for (const auto& name : plan.foot_names) {
      auto foot = feet.find(name);
      if (!foot) feet.fail("foot '" + name + "' is missing (every stage needs a target for every foot)");
      stage.feet.push_back(readFoot(*foot));
    }
    plan.stages.push_back(std::move(stage));
  }
  validate(plan);
  return plan;
}

namespace {

std::string sizeProblem(std::uintmax_t bytes) {
  return fmt::format("a plan file of {} bytes; the limit is {} bytes ({} MiB: see plan_io.hpp)", bytes,
                     kMaxPlanFileBytes, kMaxPlanFileBytes >> 20);
}

}  // namespace

ContactPlan parsePlan(const std::string& text, const std::string& name) {
  if (text.size() > kMaxPlanFileBytes) throw ConfigError(name, 0, "", sizeProblem(text.size()));
  return planFromConfig(ConfigNode::loadString(text, name));
}

ContactPlan loadPlan(const std::filesystem::path& file) {
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(file, ec);
  if (!ec && bytes > kMaxPlanFileBytes) throw ConfigError(file.string(), 0, "", sizeProblem(bytes));
  return planFromConfig(ConfigNode::loadFile(file));
}

std::string planToJson(const ContactPlan& plan) {
  validate(plan);
  // ordered_json keeps the keys in the documented order; nlohmann prints doubles in their
  // shortest round-trip form.
  using J = nlohmann::ordered_json;
  J root;
  root["format"] = kFormatTag;
  root["version"] = 1;
  root["foot_names"] = plan.foot_names;
  J stages = J::array();
  for (const auto& st : plan.stages) {
    J s;
    s["independent"] = st.independent;
    if (st.base) {
      s["base"]["position"] = {st.base->p_W.x(), st.base->p_W.y(), st.base->p_W.z()};
      s["base"]["yaw"] = st.base->yaw;
    }
    J feet = J::object();
    for (std::size_t i = 0; i < plan.foot_names.size(); ++i) {
      const FootTarget& t = st.feet[i];
      J f;
      f["center"] = {t.center_W.x(), t.center_W.y(), t.center_W.z()};
      f["radius"] = t.radius;
      f["duration"] = t.duration;
      f["mode"] = modeName(t.mode);
      feet[plan.foot_names[i]] = std::move(f);
    }
    s["feet"] = std::move(feet);
    stages.push_back(std::move(s));
  }
  root["stages"] = std::move(stages);
  return root.dump(1) + "\n";
}

namespace {
// fmt's "{}" prints a double in its shortest round-trip form (1 -> "1", 0.1 -> "0.1").
std::string num(double v) { return fmt::format("{}", v); }
std::string vec(const Vec3& v) { return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]"; }
// Foot names are written quoted so that a name YAML would read as something else stays a string.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}
}  // namespace

std::string planToYaml(const ContactPlan& plan) {
  validate(plan);
  std::string out;
  out += std::string("format: ") + kFormatTag + "\nversion: 1\nfoot_names: [";
  for (std::size_t i = 0; i < plan.foot_names.size(); ++i)
    out += (i ? ", " : "") + quoted(plan.foot_names[i]);
  out += "]\nstages:\n";
  for (const auto& st : plan.stages) {
    out += std::string("  - independent: ") + (st.independent ? "true" : "false") + "\n";
    if (st.base) out += "    base: {position: " + vec(st.base->p_W) + ", yaw: " + num(st.base->yaw) + "}\n";
    out += "    feet:\n";
    for (std::size_t i = 0; i < plan.foot_names.size(); ++i) {
      const FootTarget& t = st.feet[i];
      out += "      " + quoted(plan.foot_names[i]) + ": {center: " + vec(t.center_W) +
             ", radius: " + num(t.radius) + ", duration: " + std::to_string(t.duration) +
             ", mode: " + modeName(t.mode) + "}\n";
    }
  }
  if (plan.stages.empty()) out = out.substr(0, out.size() - 1) + " []\n";
  return out;
}

void savePlan(const ContactPlan& plan, const std::filesystem::path& file) {
  const PlanFormat fmt_ = planFormatFor(file);
  const std::string text = fmt_ == PlanFormat::Json ? planToJson(plan) : planToYaml(plan);
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  std::ofstream os(file, std::ios::binary);
  if (!os) throw Error("cannot write plan file '" + file.string() + "'");
  os << text;
  if (!os) throw Error("failed writing plan file '" + file.string() + "'");
}

void validate(const ContactPlan& plan) {
  if (plan.foot_names.empty()) throw Error("contact plan: no feet");
  for (std::size_t s = 0; s < plan.stages.size(); ++s) {
    const Stage& st = plan.stages[s];
    if (st.feet.size() != plan.foot_names.size())
      throw Error(fmt::format("contact plan: stage {} has {} foot targets for {} feet", s, st.feet.size(),
                              plan.foot_names.size()));
    for (std::size_t i = 0; i < st.feet.size(); ++i) {
      const FootTarget& t = st.feet[i];
      const auto where = [&] { return fmt::format("contact plan: stage {} foot {}", s, plan.foot_names[i]); };
      if (!t.center_W.allFinite()) throw Error(where() + ": centre is not finite");
      if (!(t.radius > 0.0) || !std::isfinite(t.radius))
        throw Error(fmt::format("{}: radius must be > 0, found {}", where(), t.radius));
      if (t.duration < 1) throw Error(fmt::format("{}: duration must be >= 1, found {}", where(), t.duration));
    }
    if (st.base && (!st.base->p_W.allFinite() || !std::isfinite(st.base->yaw)))
      throw Error(fmt::format("contact plan: stage {}: base pose is not finite", s));
  }
}

}  // namespace gecco::plan
