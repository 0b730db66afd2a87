#include "gecco/policy/observation.hpp"

#include <algorithm>
#include <fmt/format.h>

#include <cmath>

#include "gecco/core/config.hpp"
#include "gecco/core/error.hpp"

namespace gecco::policy {

namespace {

enum Term : int {
  kBaseLinVel,
  kBaseAngVel,
  kProjectedGravity,
  kVelocityCommands,
  kJointPosRel,
  kJointVel,
  kLastAction,
  kHeightScan,
  kFootContact,
  kFootPosBase,
  kContactCommandErrorBase,
  kContactSatisfied,
  kNumTerms
};

const std::vector<std::string>& termNames() {
  static const std::vector<std::string> names = {
      "base_lin_vel", "base_ang_vel",  "projected_gravity", "velocity_commands",
      "joint_pos_rel", "joint_vel",    "last_action",       "height_scan",
      "foot_contact",  "foot_pos_base", "contact_command_error_base", "contact_satisfied"};
  return names;
}

int termIndex(const std::string& name) {
  const auto& n = termNames();
  const auto it = std::find(n.begin(), n.end(), name);
  return it == n.end() ? -1 : static_cast<int>(it - n.begin());
}

int gridCount(double extent, double resolution) {
  return static_cast<int>(std::floor(extent / resolution + 1e-6)) + 1;
}

VecX readBroadcast(const ConfigNode& n, int size, double def) {
  if (n.isScalar()) return VecX::Constant(size, n.asDouble());
  const auto v = n.asDoubleVector();
  if (static_cast<int>(v.size()) != size)
    n.fail("expected one number or " + std::to_string(size) + " numbers (the term's size), found " +
           std::to_string(v.size()));
  return Eigen::Map<const VecX>(v.data(), size);
}

[[noreturn]] void failAt(const TermSpec& t, const std::string& problem) {
  throw ConfigError(t.file, t.line, t.key, problem);
}

}  // namespace

const std::vector<std::string>& knownObservationTerms() { return termNames(); }

int ObservationLayout::size() const {
  int s = 0;
  for (const auto& t : terms) s += t.size;
  return s;
}

int ObservationLayout::offsetOf(std::size_t i) const {
  int s = 0;
  for (std::size_t k = 0; k < i && k < terms.size(); ++k) s += terms[k].size;
  return s;
}

int naturalTermSize(const TermSpec& term, int num_joints, int num_actions, int num_feet) {
  switch (termIndex(term.name)) {
    case kBaseLinVel:
    case kBaseAngVel:
    case kProjectedGravity:
    case kVelocityCommands: return 3;
    case kJointPosRel:
    case kJointVel: return num_joints;
    case kLastAction: return num_actions;
    case kHeightScan:
      return gridCount(term.extent.x(), term.resolution) * gridCount(term.extent.y(), term.resolution);
    case kFootContact:
    case kContactSatisfied: return num_feet;
    case kFootPosBase:
    case kContactCommandErrorBase: return 3 * num_feet;
    default: return -1;
  }
}

ObservationLayout loadObservationLayout(const std::filesystem::path& file) {
  const ConfigNode root = ConfigNode::loadFile(file);
  root.allowKeys({"name", "description", "terms"});
  ObservationLayout layout;
  layout.file = file;
  layout.name = root.getString("name", file.stem().string());
  const ConfigNode terms = root.at("terms");
  if (!terms.isSequence() || terms.size() == 0) terms.fail("expected a non-empty list of terms");
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const ConfigNode tn = terms[i];
    tn.allowKeys({"name", "size", "scale", "offset", "clip", "resolution", "extent",
                  "ray_start_height"});
    TermSpec t;
    const ConfigNode name_node = tn.at("name");
    t.name = name_node.asString();
    t.file = tn.file();
    t.line = tn.line();
    t.key = tn.keyPath();
    const int kind = termIndex(t.name);
    if (kind < 0) {
      std::string list;
      for (const auto& n : termNames()) list += (list.empty() ? "" : ", ") + n;
      name_node.fail("unknown observation term '" + t.name + "' (known terms: " + list + ")");
    }
    if (kind != kHeightScan) {
      for (const char* k : {"resolution", "extent", "ray_start_height"})
        if (tn.has(k)) tn.at(k).fail(std::string("only height_scan takes '") + k + "'");
    } else {
      t.resolution = tn.getDouble("resolution", 0.1, 1e-3, 10.0);
      if (auto e = tn.find("extent")) {
        const auto v = e->asDoubleVector(2);
        if (!(v[0] >= 0.0 && v[1] >= 0.0)) e->fail("extents must be >= 0");
        t.extent = Vec2(v[0], v[1]);
      }
      t.ray_start_height = tn.getDouble("ray_start_height", 20.0, 0.0);
    }
    t.size = static_cast<int>(tn.getInt("size", std::nullopt, 1, 100000));
    // Sizes that do not depend on the robot are checked here; the rest when a builder meets a robot.
    if (kind == kBaseLinVel || kind == kBaseAngVel || kind == kProjectedGravity ||
        kind == kVelocityCommands || kind == kHeightScan) {
      const int natural = naturalTermSize(t, 0, 0, 0);
      if (t.size != natural)
        tn.at("size").fail("term '" + t.name + "' has " + std::to_string(natural) +
                           " values, the layout says " + std::to_string(t.size));
    }
    t.scale = tn.has("scale") ? readBroadcast(tn.at("scale"), t.size, 1.0) : VecX::Ones(t.size);
    t.offset = tn.has("offset") ? readBroadcast(tn.at("offset"), t.size, 0.0) : VecX::Zero(t.size);
    if (auto c = tn.find("clip")) {
      const auto v = c->asDoubleVector(2);
      if (!(v[0] <= v[1])) c->fail("clip must be [low, high] with low <= high");
      t.clip_lo = v[0];
      t.clip_hi = v[1];
    }
    layout.terms.push_back(std::move(t));
  }
  return layout;
}

ObservationBuilder::ObservationBuilder(ObservationLayout layout, const robot::RobotConfig& robot,
                                       std::vector<int> checkpoint_to_robot)
    : layout_(std::move(layout)), ckpt_to_robot_(std::move(checkpoint_to_robot)) {
  num_joints_ = static_cast<int>(robot.joint_order.size());
  num_feet_ = static_cast<int>(robot.feet.size());
  default_q_ = robot.default_joint_pos;
  if (default_q_.size() != num_joints_)
    throw Error("observation builder: the robot config has " + std::to_string(num_joints_) +
                " joints but a default pose of " + std::to_string(default_q_.size()));
  if (ckpt_to_robot_.empty()) {
    ckpt_to_robot_.resize(num_joints_);
    for (int i = 0; i < num_joints_; ++i) ckpt_to_robot_[i] = i;
  }
  if (static_cast<int>(ckpt_to_robot_.size()) != num_joints_)
    throw Error("observation builder: joint map of " + std::to_string(ckpt_to_robot_.size()) +
                " joints for a robot with " + std::to_string(num_joints_));
  int max_term = 0;
  size_ = 0;
  for (const auto& t : layout_.terms) {
    const int kind = termIndex(t.name);
    const int natural = naturalTermSize(t, num_joints_, num_joints_, num_feet_);
    if (t.size != natural)
      failAt(t, "term '" + t.name + "' has " + std::to_string(natural) + " values for robot '" +
                    robot.name + "', the layout says " + std::to_string(t.size));
    kinds_.push_back(kind);
    if (kind == kHeightScan) {
      scan_first_.push_back(static_cast<int>(scan_points_.size()));
      const int nx = gridCount(t.extent.x(), t.resolution);
      const int ny = gridCount(t.extent.y(), t.resolution);
      for (int iy = 0; iy < ny; ++iy)
        for (int ix = 0; ix < nx; ++ix)  // x fastest: IsaacLab's "xy" ordering
          scan_points_.emplace_back(-0.5 * t.extent.x() + ix * t.resolution,
                                    -0.5 * t.extent.y() + iy * t.resolution);
    } else {
      scan_first_.push_back(-1);
    }
    max_term = std::max(max_term, t.size);
    size_ += t.size;
  }
  scratch_.setZero(max_term);
}

void ObservationBuilder::rawTerm(const ObservationContext& ctx, std::size_t ti, Eigen::Ref<VecX> out) {
  const TermSpec& t = layout_.terms.at(ti);
  const int kind = kinds_[ti];
  const robot::RobotState* s = ctx.state;
  auto need = [&](const void* p, const char* what) {
    if (!p) throw Error("observation term '" + t.name + "' needs " + what + " (" + layout_.file.string() + ")");
  };
  if (kind != kVelocityCommands && kind != kLastAction) need(s, "the robot state");
  switch (kind) {
    case kBaseLinVel: out = s->v_WBcom_B; break;
    case kBaseAngVel: out = s->w_WB_B; break;
    case kProjectedGravity: out = s->gravity_B; break;
    case kVelocityCommands:
      need(ctx.velocity_command, "a velocity command");
      out << ctx.velocity_command->vx, ctx.velocity_command->vy, ctx.velocity_command->wz;
      break;
    case kJointPosRel:
      if (s->q.size() != num_joints_) throw Error("observation: the state has " + std::to_string(s->q.size()) + " joint positions, the robot " + std::to_string(num_joints_));
      for (int i = 0; i < num_joints_; ++i) {
        const int r = ckpt_to_robot_[i];
        out[i] = s->q[r] - default_q_[r];
      }
      break;
    case kJointVel:
      if (s->qd.size() != num_joints_) throw Error("observation: the state has " + std::to_string(s->qd.size()) + " joint velocities, the robot " + std::to_string(num_joints_));
      for (int i = 0; i < num_joints_; ++i) out[i] = s->qd[ckpt_to_robot_[i]];
      break;
    case kLastAction:
      if (!ctx.last_action) {
        out.setZero();
      } else {
        if (ctx.last_action->size() != t.size) throw Error("observation: last_action has " + std::to_string(ctx.last_action->size()) + " values, the layout " + std::to_string(t.size));
        out = *ctx.last_action;
      }
      break;
    case kHeightScan: {
      need(ctx.height_scanner, "a height scanner");
      // Yaw-aligned grid: ray starts rotate with the base yaw only, rays stay vertical.
      const double yaw = yawOf(s->q_WB);
      const double c = std::cos(yaw), sn = std::sin(yaw);
      const double z0 = s->p_WB.z();
      const double z_from = z0 + t.ray_start_height;
      const int first = scan_first_[ti];
      for (int k = 0; k < t.size; ++k) {
        const Vec2& g = scan_points_[first + k];
        const double x = s->p_WB.x() + c * g.x() - sn * g.y();
        const double y = s->p_WB.y() + sn * g.x() + c * g.y();
        const auto hit = ctx.height_scanner->hitZ(x, y, z_from);
        // A miss is a hit at +inf (IsaacLab), so the value is -inf and a clip makes it the low bound.
        out[k] = hit ? z0 - *hit : -std::numeric_limits<double>::infinity();
      }
      break;
    }
    case kFootContact:
      if (static_cast<int>(s->feet.size()) != num_feet_) throw Error("observation: the state has " + std::to_string(s->feet.size()) + " feet, the robot " + std::to_string(num_feet_));
      for (int f = 0; f < num_feet_; ++f) out[f] = s->feet[f].contact ? 1.0 : 0.0;
      break;
    case kFootPosBase:
      if (static_cast<int>(s->feet.size()) != num_feet_) throw Error("observation: the state has " + std::to_string(s->feet.size()) + " feet, the robot " + std::to_string(num_feet_));
      for (int f = 0; f < num_feet_; ++f) out.segment<3>(3 * f) = s->feet[f].p_B;
      break;
    case kContactCommandErrorBase:
      need(ctx.tracker, "a contact-plan tracker");
      if (static_cast<int>(ctx.tracker->error_B.size()) != num_feet_) throw Error("observation: the tracker reports " + std::to_string(ctx.tracker->error_B.size()) + " feet, the robot has " + std::to_string(num_feet_));
      for (int f = 0; f < num_feet_; ++f) out.segment<3>(3 * f) = ctx.tracker->error_B[f];
      break;
    case kContactSatisfied:
      need(ctx.tracker, "a contact-plan tracker");
      if (static_cast<int>(ctx.tracker->satisfied.size()) != num_feet_) throw Error("observation: the tracker reports " + std::to_string(ctx.tracker->satisfied.size()) + " feet, the robot has " + std::to_string(num_feet_));
      for (int f = 0; f < num_feet_; ++f) out[f] = ctx.tracker->satisfied[f] ? 1.0 : 0.0;
      break;
    default: throw Error("observation: unknown term kind");
  }
}

void ObservationBuilder::build(const ObservationContext& ctx,
                               Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> out) {
  if (out.size() != size_)
    throw Error("observation: a row of " + std::to_string(out.size()) + " values for a layout of " +
                std::to_string(size_));
  int off = 0;
  for (std::size_t ti = 0; ti < layout_.terms.size(); ++ti) {
    const TermSpec& t = layout_.terms[ti];
    auto raw = scratch_.head(t.size);
    rawTerm(ctx, ti, raw);
    // IsaacLab's order: compute -> noise -> clip -> scale (the offset is part of "compute").
    if (!noise_.empty() && noise_[ti].kind != NoiseSpec::Kind::None)
      for (int k = 0; k < t.size; ++k) raw[k] += noise_[ti].draw(noise_rng_[ti]);
    for (int k = 0; k < t.size; ++k) {
      double v = raw[k] - t.offset[k];
      if (v < t.clip_lo) v = t.clip_lo;
      else if (v > t.clip_hi) v = t.clip_hi;
      out[off + k] = t.scale[k] * v;
    }
    off += t.size;
  }
}

void ObservationBuilder::setNoise(std::vector<NoiseSpec> per_term, std::vector<Rng> streams) {
  if (per_term.size() != layout_.terms.size() || streams.size() != layout_.terms.size())
    throw Error("observation noise: " + std::to_string(per_term.size()) + " specs and " +
                std::to_string(streams.size()) + " streams for a layout of " + std::to_string(layout_.terms.size()) +
                " terms (" + layout_.file.string() + ")");
  noise_ = std::move(per_term);
  noise_rng_ = std::move(streams);
}

std::string NoiseSpec::describe() const {
  // Shortest text that reads back as the same double (0.1, not 0.10000000000000001).
  switch (kind) {
    case Kind::Uniform: return fmt::format("uniform [{}, {}]", a, b);
    case Kind::Gaussian: return fmt::format("gaussian [{}, {}]", a, b);
    default: return "none";
  }
}

void ObservationBuilder::build(const ObservationContext& ctx, MatX& obs, Eigen::Index row) {
  if (obs.cols() != size_)
    throw Error("observation: a matrix of " + std::to_string(obs.cols()) + " columns for a layout of " +
                std::to_string(size_));
  build(ctx, obs.row(row));
}

}  // namespace gecco::policy
