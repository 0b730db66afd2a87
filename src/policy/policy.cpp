#include "gecco/policy/policy.hpp"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <mutex>

#include <fmt/format.h>

#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/core/suggest.hpp"
#include "gecco/policy/onnx_policy.hpp"
#include "gecco/policy/reference/reference_policy.hpp"
#include "gecco/robot/model.hpp"

namespace gecco::policy {

const char* commandKindName(CommandKind c) {
  return c == CommandKind::ContactPlan ? "contact_plan" : "velocity";
}

// ---------------------------------------------------------------------------------------------
// Built-in kinds

namespace {

/// A test kind: a constant action, with NaN or infinity on chosen rows (batch slots), so that
/// runners can be tested on invalid actions without a broken network.
class ConstantPolicy final : public Policy {
 public:
  ConstantPolicy(int n, int m, double value, std::vector<int> nan_rows, std::vector<int> inf_rows)
      : n_(n), m_(m), value_(value), nan_rows_(std::move(nan_rows)), inf_rows_(std::move(inf_rows)) {}
  int inputSize() const override { return n_; }
  int outputSize() const override { return m_; }
  int maxBatch() const override { return 1 << 20; }
  void act(const MatX& obs, MatX& actions) override {
    actions.setConstant(obs.rows(), m_, value_);
    for (int r : nan_rows_)
      if (r < obs.rows()) actions.row(r).setConstant(std::numeric_limits<double>::quiet_NaN());
    for (int r : inf_rows_)
      if (r < obs.rows()) actions(r, 0) = std::numeric_limits<double>::infinity();
  }
  std::unique_ptr<Policy> clone() const override { return std::make_unique<ConstantPolicy>(*this); }
  std::string describe() const override {
    std::string s = "test_constant: every action " + std::to_string(value_);
    if (!nan_rows_.empty()) s += ", NaN on " + std::to_string(nan_rows_.size()) + " row(s)";
    if (!inf_rows_.empty()) s += ", inf on " + std::to_string(inf_rows_.size()) + " row(s)";
    return s;
  }

 private:
  int n_, m_;
  double value_;
  std::vector<int> nan_rows_, inf_rows_;
};

std::vector<int> intList(const ConfigNode& p, const char* key) {
  std::vector<int> out;
  if (auto n = p.find(key)) {
    for (double v : n->asDoubleVector()) {
      if (v < 0 || v != std::floor(v)) n->fail("expected non-negative row indices");
      out.push_back(static_cast<int>(v));
    }
  }
  return out;
}

struct Registry {
  std::mutex mutex;
  std::map<std::string, PolicyFactory> kinds;
};

Registry& registry() {
  static Registry* r = [] {
    auto* reg = new Registry();
    reg->kinds["onnx"] = [](const robot::Robot& r, const LoadedPolicy& lp) {
      const PolicySpec& spec = lp.spec;
      const robot::RobotConfig& robot = r.config;
      const int m = spec.joint_order.empty() ? static_cast<int>(robot.joint_order.size())
                                              : static_cast<int>(spec.joint_order.size());
      return std::unique_ptr<Policy>(
          OnnxPolicy::load(spec.checkpoint, spec.layout.size(), m, spec.threads));
    };
    reg->kinds["test_constant"] = [](const robot::Robot& r, const LoadedPolicy& lp) {
      const PolicySpec& spec = lp.spec;
      const robot::RobotConfig& robot = r.config;
      double value = 0.0;
      std::vector<int> nan_rows, inf_rows;
      if (spec.params) {
        spec.params->allowKeys({"value", "nan_rows", "inf_rows"});
        value = spec.params->getDouble("value", 0.0);
        nan_rows = intList(*spec.params, "nan_rows");
        inf_rows = intList(*spec.params, "inf_rows");
      }
      return std::unique_ptr<Policy>(std::make_unique<ConstantPolicy>(
          spec.layout.size(), static_cast<int>(robot.joint_order.size()), value, nan_rows, inf_rows));
    };
    // A policy file for a Python callable (gecco_bench.Policy supplies the network through
    // LoadOptions::make_policy): without one there is nothing to run, and the CLI must say so.
    reg->kinds["python"] = [](const robot::Robot&, const LoadedPolicy& lp) -> std::unique_ptr<Policy> {
      throw Error(lp.spec.file.string() + ": kind 'python' is a policy for a Python callable: run it from Python, "
                  "gecco_bench.Policy(\"" + lp.spec.file.string() + "\", act=...)");
    };
    // Reference controllers: contact_ref, contact_ref_stairs, velocity_ref (src/policy/reference/).
    reference::addReferenceKinds(
        [reg](const std::string& kind, PolicyFactory f) { reg->kinds[kind] = std::move(f); });
    return reg;
  }();
  return *r;
}

}  // namespace

void registerPolicyKind(const std::string& kind, PolicyFactory factory) {
  if (kind.empty()) throw Error("registerPolicyKind: empty kind name");
  if (kind == "onnx") throw Error("registerPolicyKind: 'onnx' is built in and cannot be replaced");
  if (!factory) throw Error("registerPolicyKind: no factory for '" + kind + "'");
  auto& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.kinds[kind] = std::move(factory);
}

bool hasPolicyKind(const std::string& kind) {
  auto& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return r.kinds.count(kind) > 0;
}

std::vector<std::string> policyKinds() {
  auto& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> out;
  for (const auto& kv : r.kinds) out.push_back(kv.first);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Policy files

std::filesystem::path sharedDir() {
  if (const char* s = std::getenv("GECCO_SHARED_DIR"); s && *s) return s;
  return (projectRoot() / ".." / "shared").lexically_normal();
}

std::string expandPathVariables(const std::string& text, const ConfigNode& where) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t a = text.find("${", i);
    if (a == std::string::npos) {
      out += text.substr(i);
      break;
    }
    const std::size_t b = text.find('}', a);
    if (b == std::string::npos) where.fail("unterminated '${' in '" + text + "'");
    out += text.substr(i, a - i);
    const std::string name = text.substr(a + 2, b - a - 2);
    const char* v = std::getenv(name.c_str());
    if (v && *v) out += v;
    else if (name == "GECCO_SHARED_DIR") out += sharedDir().string();
    else if (name == "GECCO_HOME") out += projectRoot().string();
    else where.fail("environment variable '" + name + "' is not set (used in '" + text + "')");
    i = b + 1;
  }
  return out;
}

namespace {

std::filesystem::path resolvedPath(const ConfigNode& n) {
  return n.resolvePath(expandPathVariables(n.asString(), n));
}

// A path key's file must exist: the error then names this file, line and key, not only the path
// (a policy file copied out of policies/ otherwise fails with a bare "layouts/x.yaml: not found").
std::filesystem::path existingPath(const ConfigNode& n, const std::string& what) {
  const std::filesystem::path p = resolvedPath(n);
  if (!isRegularFile(p)) {
    const std::string given = n.asString();
    const bool relative = given.find("${") == std::string::npos && std::filesystem::path(given).is_relative();
    n.fail(p.string() + ": " + what + " not found" +
           (relative ? " (a relative path is relative to the folder of " + n.file() + ")" : std::string()));
  }
  return p;
}

}  // namespace

PolicySpec loadPolicySpec(const std::filesystem::path& file, const LoadOptions& options) {
  const ConfigNode root = ConfigNode::loadFile(file);
  root.allowKeys({"name", "description", "kind", "checkpoint", "layout", "action", "joint_order",
                  "command", "actuator", "joint_dynamics", "delay", "params", "threads"});
  PolicySpec spec;
  spec.file = file;
  spec.name = root.getString("name", file.stem().string());
  const ConfigNode kind = root.at("kind");
  spec.kind = kind.asString();
  if (!hasPolicyKind(spec.kind)) {
    std::string list;
    for (const auto& k : policyKinds()) list += (list.empty() ? "" : ", ") + k;
    kind.fail("unknown policy kind '" + spec.kind + "'" + didYouMean(spec.kind, policyKinds()) + " (known: " + list +
              ")");
  }
  if (options.checkpoint) {
    // A kind that runs no network would ignore the file, while the run's identities would name it
    // as what ran: a record saying the checkpoint was evaluated when it never was.
    if (spec.kind != "onnx" && !root.has("checkpoint"))
      throw Error(file.string() + ": a policy of kind '" + spec.kind + "' runs no checkpoint, so the checkpoint " +
                  options.checkpoint->string() +
                  " given for it would be ignored (a checkpoint replaces the one of an onnx policy file)");
    spec.checkpoint = *options.checkpoint;
  } else if (auto c = root.find("checkpoint")) {
    spec.checkpoint = existingPath(*c, "checkpoint");
  } else if (spec.kind == "onnx") {
    root.at("checkpoint");  // throws "required key is missing"
  }
  const ConfigNode layout = root.at("layout");
  spec.layout = loadObservationLayout(existingPath(layout, "observation layout"));

  if (auto a = root.find("action")) {
    a->allowKeys({"scale", "offset", "clip"});
    spec.action_node = *a;
    if (auto s = a->find("scale")) {
      spec.action.scale = s->isScalar() ? std::vector<double>{s->asDouble()} : s->asDoubleVector();
      if (spec.action.scale.empty()) s->fail("expected a number or a list");
      spec.action.scale_given = true;
    } else {
      spec.action.scale = {1.0};
    }
    if (auto o = a->find("offset")) {
      spec.action.offset_given = true;
      if (o->isScalar() && o->asString() == "default_pose") {
        spec.action.offset_is_default_pose = true;
      } else if (o->isScalar()) {
        o->fail("expected 'default_pose' or a list of joint offsets (checkpoint order)");
      } else {
        spec.action.offset_is_default_pose = false;
        spec.action.offset = o->asDoubleVector();
      }
    }
    if (auto c = a->find("clip")) {
      const auto v = c->asDoubleVector(2);
      if (!(v[0] <= v[1])) c->fail("clip must be [low, high] with low <= high");
      spec.action.clip = std::make_pair(v[0], v[1]);
    }
  } else {
    spec.action.scale = {1.0};
  }
  if (auto j = root.find("joint_order")) {
    spec.joint_order = j->asStringVector();
    if (spec.joint_order.empty()) j->fail("expected a list of joint names");
    spec.joint_order_node = *j;
  }
  spec.command = root.getEnum("command", {"velocity", "contact_plan"}) == "contact_plan"
                     ? CommandKind::ContactPlan
                     : CommandKind::Velocity;
  if (auto act = root.find("actuator")) {
    act->allowKeys({"type", "kp", "kd", "effort_limit", "saturation_effort", "velocity_limit",
                    "network", "input_scale_pos", "input_scale_vel", "output_scale"});
    if (act->has("type")) act->getEnum("type", robot::actuatorTypes());
    spec.actuator_node = *act;
  }
  if (auto jd = root.find("joint_dynamics")) {
    jd->allowKeys({"armature", "friction", "damping"});
    spec.joint_dynamics_node = *jd;
  }
  if (auto d = root.find("delay")) {
    if (!d->isMap()) d->fail("expected a map with actuation and/or observation (physics steps)");
    d->allowKeys({"actuation", "observation"});
    spec.delays.actuation = static_cast<int>(d->getInt("actuation", 0, 0, 1 << 20));
    spec.delays.observation = static_cast<int>(d->getInt("observation", 0, 0, 1 << 20));
    spec.delay_node = *d;
  }
  if (auto p = root.find("params")) spec.params = *p;
  spec.threads = static_cast<int>(root.getInt("threads", 1, 1, 256));
  return spec;
}

namespace {

// robot::parseActuatorConfig reads the same keys, but resolves `network` without ${NAME} expansion
// and checks it at once, so a ${GECCO_SHARED_DIR} path would fail there.
robot::ActuatorConfig effectiveActuator(const robot::ActuatorConfig& base, const std::vector<std::string>& joint_order,
                                        const std::optional<ConfigNode>& node) {
  robot::ActuatorConfig a = base;
  if (!node) return a;
  const ConfigNode& n = *node;
  if (n.has("type")) a.type = n.getEnum("type", robot::actuatorTypes());
  a.kp = n.getDouble("kp", a.kp, 0.0);
  a.kd = n.getDouble("kd", a.kd, 0.0);
  if (auto e = n.find("effort_limit")) robot::parseEffortLimit(*e, joint_order, &a);
  a.saturation_effort = n.getDouble("saturation_effort", a.saturation_effort, 0.0);
  a.velocity_limit = n.getDouble("velocity_limit", a.velocity_limit, 1e-9);
  if (auto net = n.find("network")) {
    a.network = resolvedPath(*net);
    if (!pathExists(a.network))
      net->fail("actuator network not found: " + a.network.string());
  }
  a.input_scale_pos = n.getDouble("input_scale_pos", a.input_scale_pos);
  a.input_scale_vel = n.getDouble("input_scale_vel", a.input_scale_vel);
  a.output_scale = n.getDouble("output_scale", a.output_scale);
  if (a.type == "lstm" && a.network.empty()) n.fail("type 'lstm' needs a 'network' file");
  return a;
}

// --- the checkpoint's metadata against the policy file ------------------------------------------

std::string listText(const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s + "]";
}

std::string listText(const std::vector<double>& v) {
  if (v.size() == 1) return fmt::format("{}", v[0]);
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += fmt::format("{}{}", i ? ", " : "", v[i]);
  return s + "]";
}

/// One message naming both sides. `node` is where the policy file says it (absent when the spec was
/// built in code: the file and key are named instead).
[[noreturn]] void disagree(const std::optional<ConfigNode>& node, const PolicySpec& spec, const std::string& key,
                           const std::string& file_value, const CheckpointMetadata& m, const std::string& meta_key,
                           const std::string& meta_value, const std::string& detail = "") {
  const std::string problem = fmt::format(
      "the policy file says {}, but the checkpoint's ONNX metadata ({}, key '{}') says {}{}; make them agree or "
      "leave '{}' out of the policy file",
      file_value, m.file.string(), meta_key, meta_value, detail, key);
  if (node) node->fail(problem);
  throw Error(fmt::format("{}: {}: {}", spec.file.string(), key, problem));
}

/// A metadata list of one value per joint (or one for all, where `broadcast`), sized for `n` joints.
std::vector<MetadataNumber> perJoint(const CheckpointMetadata& m, const char* key,
                                     const std::vector<MetadataNumber>& v, std::size_t n, bool broadcast) {
  if (v.empty()) return v;
  if (broadcast && v.size() == 1) return std::vector<MetadataNumber>(n, v[0]);
  if (v.size() != n)
    throw Error(fmt::format("{}: ONNX metadata '{}': {} values for the {} joints of the checkpoint{} (value '{}')",
                            m.file.string(), key, v.size(), n, broadcast ? " (expected 1 or one per joint)" : "",
                            *m.raw(key)));
  return v;
}

/// joint_order, before the joint map is built.
void mergeJointOrder(PolicySpec& spec, const CheckpointMetadata& m, std::vector<std::string>& from,
                     LoadedPolicy::MetadataSupplied& supplied) {
  if (m.joint_names.empty()) return;
  if (spec.joint_order.empty()) {
    spec.joint_order = m.joint_names;
    from.push_back("joint_order from joint_names");
    supplied.joint_order = true;
    return;
  }
  if (spec.joint_order == m.joint_names) {
    from.push_back("joint_order agrees with joint_names");
    return;
  }
  std::string detail;
  for (std::size_t i = 0; i < std::max(spec.joint_order.size(), m.joint_names.size()); ++i) {
    const std::string a = i < spec.joint_order.size() ? spec.joint_order[i] : "(none)";
    const std::string b = i < m.joint_names.size() ? m.joint_names[i] : "(none)";
    if (a != b) {
      detail = fmt::format(" (first difference: checkpoint joint {} is {} in the policy file, {} in the metadata)", i, a, b);
      break;
    }
  }
  disagree(spec.joint_order_node, spec, "joint_order", listText(spec.joint_order), m, "joint_names",
           *m.raw("joint_names"), detail);
}

/// action.scale and the default pose, once the checkpoint's joints are known.
void mergeActionAndPose(PolicySpec& spec, const CheckpointMetadata& m, const robot::RobotConfig& robot,
                        const std::vector<int>& ckpt_to_robot, std::vector<std::string>& from,
                        LoadedPolicy::MetadataSupplied& supplied) {
  const std::size_t n = ckpt_to_robot.size();
  const auto scale = perJoint(m, "action_scale", m.action_scale, n, true);
  if (!scale.empty()) {
    if (!spec.action.scale_given) {
      spec.action.scale.clear();
      if (m.action_scale.size() == 1) spec.action.scale.push_back(m.action_scale[0].value);
      else
        for (const auto& x : scale) spec.action.scale.push_back(x.value);
      from.push_back("action.scale from action_scale");
      supplied.action_scale = true;
    } else if (spec.action.scale.size() == 1 || spec.action.scale.size() == n) {
      for (std::size_t i = 0; i < n; ++i) {
        const double f = spec.action.scale.size() == 1 ? spec.action.scale[0] : spec.action.scale[i];
        if (!scale[i].agrees(f)) {
          const std::string detail = n > 1 && (spec.action.scale.size() > 1 || m.action_scale.size() > 1)
                                         ? fmt::format(" (joint {}: {} against {})", spec.joint_order.empty()
                                                                                          ? robot.joint_order[ckpt_to_robot[i]]
                                                                                          : spec.joint_order[i],
                                                       f, scale[i].text)
                                         : "";
          disagree(spec.action_node ? spec.action_node->find("scale") : std::nullopt, spec, "action.scale",
                   listText(spec.action.scale), m, "action_scale", *m.raw("action_scale"), detail);
        }
      }
      from.push_back("action.scale agrees with action_scale");
    }
  }
  const auto pose = perJoint(m, "default_joint_pos", m.default_joint_pos, n, false);
  if (!pose.empty() && robot.default_joint_pos.size() == static_cast<Eigen::Index>(robot.joint_order.size())) {
    std::vector<double> robot_pose;
    for (std::size_t i = 0; i < n; ++i) robot_pose.push_back(robot.default_joint_pos[ckpt_to_robot[i]]);
    for (std::size_t i = 0; i < n; ++i) {
      if (pose[i].agrees(robot_pose[i])) continue;
      // Not the policy file's to settle: joint_pos_rel, the default_pose offset and the spawn pose
      // all use robot.yaml's default pose.
      throw Error(fmt::format(
          "{}: default_joint_pos: the robot's default pose is {} (checkpoint joint order), but the checkpoint's "
          "ONNX metadata ({}, key 'default_joint_pos') says {} (first difference: {} {} against {}); joint_pos_rel, "
          "the action offset and the spawn pose use the robot's, so the checkpoint would see another pose than it "
          "was trained with: make them agree (a robot file with the checkpoint's default pose, --robot)",
          robot.file.string(), listText(robot_pose), m.file.string(), *m.raw("default_joint_pos"),
          robot.joint_order[ckpt_to_robot[i]], robot_pose[i], pose[i].text));
    }
    from.push_back(spec.action.offset_is_default_pose
                       ? "default_joint_pos agrees with the robot's default pose (the action offset)"
                       : "default_joint_pos agrees with the robot's default pose");
  }
}

/// The drive gains, on top of the effective actuator.
void mergeActuator(robot::ActuatorConfig& a, const PolicySpec& spec, const CheckpointMetadata& m, std::size_t n,
                   std::vector<std::string>& from, LoadedPolicy::MetadataSupplied& supplied) {
  if (m.joint_stiffness.empty() && m.joint_damping.empty()) return;
  const std::optional<ConfigNode>& node = spec.actuator_node;
  const bool file_type = node && node->has("type");
  if (file_type && a.type == "lstm") {
    from.push_back("joint_stiffness, joint_damping not used: the policy file's actuator is an lstm network");
    return;
  }
  auto gain = [&](const char* meta_key, const std::vector<MetadataNumber>& values, const char* key, double& target) {
    const auto v = perJoint(m, meta_key, values, n, true);
    if (v.empty()) return;
    if (node && node->has(key)) {
      for (std::size_t i = 0; i < v.size(); ++i)
        if (!v[i].agrees(target))
          disagree(node->find(key), spec, std::string("actuator.") + key, fmt::format("{}", target), m, meta_key,
                   *m.raw(meta_key), v.size() > 1 ? fmt::format(" (checkpoint joint {}: {})", i, v[i].text) : "");
      from.push_back(fmt::format("actuator {} agrees with {}", key, meta_key));
      return;
    }
    for (std::size_t i = 1; i < v.size(); ++i)
      if (v[i].value != v[0].value)
        throw Error(fmt::format("{}: ONNX metadata '{}': per-joint gains differ ({} for checkpoint joint 0, {} for "
                                "joint {}), but the actuator models take one {} for every joint (value '{}')",
                                m.file.string(), meta_key, v[0].text, v[i].text, i, key, *m.raw(meta_key)));
    target = v[0].value;
    from.push_back(fmt::format("actuator {} {} from {}", key, v[0].text, meta_key));
    supplied.actuator = true;
  };
  gain("joint_stiffness", m.joint_stiffness, "kp", a.kp);
  gain("joint_damping", m.joint_damping, "kd", a.kd);
  if (!file_type && !m.joint_stiffness.empty()) {
    // mjlab's drives are MuJoCo position actuators, which its implicit integrator solves in the step.
    a.type = "implicit_pd";
    from.push_back("actuator type implicit_pd (the metadata's drive gains are a simulator-solved PD)");
    supplied.actuator = true;
  }
}

}  // namespace

LoadedPolicy loadPolicy(PolicySpec spec, const robot::Robot& loaded_robot, const LoadOptions& options) {
  const robot::RobotConfig& robot = loaded_robot.config;
  LoadedPolicy lp;
  lp.run = options.run;
  const int nj = static_cast<int>(robot.joint_order.size());
  const std::string where = spec.file.string();
  // A missing checkpoint is reported by the kind's factory, with the other checks in their order.
  if (spec.kind == "onnx" && isRegularFile(spec.checkpoint))
    lp.metadata = readCheckpointMetadata(spec.checkpoint);
  mergeJointOrder(spec, lp.metadata, lp.from_metadata, lp.metadata_supplied);
  if (!spec.joint_order.empty()) {
    // A policy file written for another robot (a Go2 file on ANYmal C) names joints this robot does
    // not have: say so with both files, at the first such joint, rather than as a bad joint name.
    for (std::size_t i = 0; i < spec.joint_order.size(); ++i) {
      if (std::find(robot.joint_order.begin(), robot.joint_order.end(), spec.joint_order[i]) != robot.joint_order.end())
        continue;
      const auto line = robot.key_lines.find("joint_order[0]");
      const std::string robot_where =
          robot.file.string() + (line != robot.key_lines.end() ? ":" + std::to_string(line->second) : "");
      const std::string problem = "joint '" + spec.joint_order[i] + "' is not a joint of robot '" + robot.name +
                                  "' (" + robot_where + ": joint_order starts " + robot.joint_order.front() +
                                  "): is this policy file for another robot?";
      if (spec.joint_order_node && spec.joint_order_node->isSequence() && i < spec.joint_order_node->size())
        (*spec.joint_order_node)[i].fail(problem);
      throw Error(where + ": joint_order[" + std::to_string(i) + "]: " + problem);
    }
    lp.checkpoint_to_robot = mapByName(spec.joint_order, robot.joint_order,
                                       where + ": joint_order (robot '" + robot.name + "')");
  } else {
    lp.checkpoint_to_robot.resize(nj);
    for (int i = 0; i < nj; ++i) lp.checkpoint_to_robot[i] = i;
  }
  if (robot.default_joint_pos.size() != nj)
    throw Error("robot '" + robot.name + "': default pose has " +
                std::to_string(robot.default_joint_pos.size()) + " values for " +
                std::to_string(nj) + " joints");

  mergeActionAndPose(spec, lp.metadata, robot, lp.checkpoint_to_robot, lp.from_metadata, lp.metadata_supplied);

  // Action map, in checkpoint order.
  VecX scale(nj), offset(nj);
  if (spec.action.scale.size() == 1) {
    scale.setConstant(spec.action.scale[0]);
  } else if (static_cast<int>(spec.action.scale.size()) == nj) {
    scale = Eigen::Map<const VecX>(spec.action.scale.data(), nj);
  } else {
    throw Error(where + ": action.scale has " + std::to_string(spec.action.scale.size()) +
                " values, expected 1 or " + std::to_string(nj) + " (one per joint)");
  }
  if (spec.action.offset_is_default_pose) {
    for (int i = 0; i < nj; ++i) offset[i] = robot.default_joint_pos[lp.checkpoint_to_robot[i]];
  } else if (static_cast<int>(spec.action.offset.size()) == nj) {
    offset = Eigen::Map<const VecX>(spec.action.offset.data(), nj);
  } else {
    throw Error(where + ": action.offset has " + std::to_string(spec.action.offset.size()) +
                " values, expected " + std::to_string(nj) + " (one per joint)");
  }
  const auto clip = spec.action.clip.value_or(std::make_pair(-std::numeric_limits<double>::infinity(),
                                                             std::numeric_limits<double>::infinity()));
  lp.action_map = ActionMap(scale, offset, lp.checkpoint_to_robot, clip.first, clip.second);
  lp.observation = ObservationBuilder(spec.layout, robot, lp.checkpoint_to_robot);
  lp.actuator = effectiveActuator(robot.actuator, robot.joint_order, spec.actuator_node);
  mergeActuator(lp.actuator, spec, lp.metadata, lp.checkpoint_to_robot.size(), lp.from_metadata, lp.metadata_supplied);
  lp.joint_dynamics = spec.joint_dynamics_node
                          ? robot::parseJointDynamics(*spec.joint_dynamics_node, robot.joint_order, robot.joint_dynamics)
                          : robot.joint_dynamics;

  PolicyFactory factory = options.make_policy;
  if (!factory) {
    auto& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    const auto it = r.kinds.find(spec.kind);
    if (it == r.kinds.end()) throw Error(where + ": unknown policy kind '" + spec.kind + "'");
    factory = it->second;
  }
  lp.spec = std::move(spec);
  lp.policy = factory(loaded_robot, lp);
  const PolicySpec& spec_ = lp.spec;
  if (!lp.policy) throw Error(where + ": policy kind '" + spec_.kind + "' returned no policy");
  if (lp.policy->inputSize() != lp.observation.size())
    throw Error(where + ": the policy takes " + std::to_string(lp.policy->inputSize()) +
                " observation values but the layout " + spec_.layout.file.string() + " has " +
                std::to_string(lp.observation.size()));
  if (lp.policy->outputSize() != nj)
    throw Error(where + ": the policy returns " + std::to_string(lp.policy->outputSize()) +
                " actions but the robot has " + std::to_string(nj) + " joints");
  return lp;
}

LoadedPolicy loadPolicy(PolicySpec spec, const robot::RobotConfig& config, const LoadOptions& options) {
  robot::Robot r;
  r.config = config;
  // Only the reference controllers need the model; a config made in code for an ONNX policy may
  // name no URDF (such a controller then refuses the load itself).
  if (!config.urdf.empty()) {
    robot::UrdfOptions uo;
    uo.package_paths = config.package_paths;
    uo.load_meshes = false;
    r.model = robot::loadUrdf(config.urdf, uo);
    for (const std::string& j : config.joint_order) r.policy_to_body.push_back(r.model.bodyOfJoint(j));
  }
  return loadPolicy(std::move(spec), r, options);
}

void checkDelays(const PolicySpec& spec, int decimation) {
  if (!spec.delay_node) return;
  const int max = Delays::kMaxPolicySteps * decimation;
  auto check = [&](const char* key, int v) {
    if (v > max)
      spec.delay_node->at(key).fail(fmt::format("{} physics steps is longer than {} policy steps ({} physics steps "
                                                "of {} per policy step)",
                                                v, Delays::kMaxPolicySteps, max, decimation));
  };
  check("actuation", spec.delays.actuation);
  check("observation", spec.delays.observation);
}

LoadedPolicy loadPolicy(const std::filesystem::path& file, const robot::RobotConfig& robot,
                        const LoadOptions& options) {
  return loadPolicy(loadPolicySpec(file, options), robot, options);
}

LoadedPolicy loadPolicy(const std::filesystem::path& file, const robot::Robot& robot, const LoadOptions& options) {
  return loadPolicy(loadPolicySpec(file, options), robot, options);
}

}  // namespace gecco::policy
