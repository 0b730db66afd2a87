#include "gecco/eval/physics_variant.hpp"

#include <fmt/format.h>

#include <functional>

#include "gecco/core/suggest.hpp"

namespace gecco::eval {
namespace {

using sim::BulletOptions;
using sim::MujocoOptions;
using sim::WorldOptions;

/// One settable option: how to read it (typed, range-checked) and how to copy it between two
/// WorldOptions (so a variant changes only the fields it names).
struct Option {
  std::string name;
  std::function<void(const ConfigNode&, WorldOptions&)> read;
  std::function<void(const WorldOptions&, WorldOptions&)> copy;
};

template <typename F>
Option real(const char* name, F field, double lo, double hi) {
  return {name, [=](const ConfigNode& n, WorldOptions& o) { field(o) = n.asDouble(lo, hi); },
          [=](const WorldOptions& from, WorldOptions& to) { field(to) = field(const_cast<WorldOptions&>(from)); }};
}
template <typename F>
Option integer(const char* name, F field, long long lo, long long hi) {
  return {name, [=](const ConfigNode& n, WorldOptions& o) { field(o) = static_cast<int>(n.asInt(lo, hi)); },
          [=](const WorldOptions& from, WorldOptions& to) { field(to) = field(const_cast<WorldOptions&>(from)); }};
}
template <typename F>
Option boolean(const char* name, F field) {
  return {name, [=](const ConfigNode& n, WorldOptions& o) { field(o) = n.asBool(); },
          [=](const WorldOptions& from, WorldOptions& to) { field(to) = field(const_cast<WorldOptions&>(from)); }};
}
template <typename E, typename F>
Option choice(const char* name, F field, std::vector<std::pair<std::string, E>> names) {
  return {name,
          [=](const ConfigNode& n, WorldOptions& o) {
            const std::string s = n.asString();
            std::vector<std::string> known;
            for (const auto& [k, v] : names) {
              if (k == s) {
                field(o) = v;
                return;
              }
              known.push_back(k);
            }
            std::string list;
            for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
            n.fail("unknown value '" + s + "'" + didYouMean(s, known) + " (known: " + list + ")");
          },
          [=](const WorldOptions& from, WorldOptions& to) { field(to) = field(const_cast<WorldOptions&>(from)); }};
}
template <std::size_t N, typename F>
Option array(const char* name, F field, double lo, double hi) {
  return {name,
          [=](const ConfigNode& n, WorldOptions& o) {
            const std::vector<double> v = n.asDoubleVector(static_cast<long>(N));
            for (std::size_t i = 0; i < N; ++i) {
              if (!(v[i] >= lo && v[i] <= hi)) n[i].fail(fmt::format("must be between {} and {}", lo, hi));
              field(o)[i] = v[i];
            }
          },
          [=](const WorldOptions& from, WorldOptions& to) { field(to) = field(const_cast<WorldOptions&>(from)); }};
}

#define FIELD(expr) [](WorldOptions& o) -> auto& { return o.expr; }

// Common options: every engine has them. dt, fixed_base and profile_physics are not variant options:
// dt sets the policy period the suite's policies are loaded for, a fixed base is a rig, profiling is
// not physics.
const std::vector<Option>& commonOptions() {
  static const std::vector<Option> t = {
      real("gravity", FIELD(gravity), 0.0, 100.0),
      boolean("joint_limits", FIELD(joint_limits)),
      boolean("self_collision", FIELD(self_collision)),
      real("friction_robot_static", FIELD(friction_robot_static), 0.0, 10.0),
      real("friction_robot_dynamic", FIELD(friction_robot_dynamic), 0.0, 10.0),
      real("friction_ground", FIELD(friction_ground), 0.0, 10.0),
      real("restitution", FIELD(restitution), 0.0, 1.0),
      real("foot_contact_tolerance", FIELD(foot_contact_tolerance), 0.0, 0.1),
  };
  return t;
}

const std::vector<Option>& bulletOptions() {
  static const std::vector<Option> t = {
      integer("solver_iterations", FIELD(bullet.solver_iterations), 1, 1000),
      real("contact_erp", FIELD(bullet.contact_erp), 0.0, 1.0),
      real("joint_erp", FIELD(bullet.joint_erp), 0.0, 1.0),
      real("friction_erp", FIELD(bullet.friction_erp), 0.0, 1.0),
      real("global_cfm", FIELD(bullet.global_cfm), 0.0, 1.0),
      real("linear_slop", FIELD(bullet.linear_slop), 0.0, 0.1),
      real("warmstarting_factor", FIELD(bullet.warmstarting_factor), 0.0, 1.0),
      choice<BulletOptions::Friction>("friction_model", FIELD(bullet.friction_model),
                                      {{"one_direction", BulletOptions::Friction::OneDirection},
                                       {"pyramid", BulletOptions::Friction::Pyramid},
                                       {"cone", BulletOptions::Friction::Cone}}),
      boolean("friction_anchors", FIELD(bullet.friction_anchors)),
      real("contact_stiffness", FIELD(bullet.contact_stiffness), 0.0, 1e9),
      real("contact_damping", FIELD(bullet.contact_damping), 0.0, 1e9),
      real("link_damping", FIELD(bullet.link_damping), 0.0, 10.0),
      real("max_joint_velocity", FIELD(bullet.max_joint_velocity), 0.1, 1e4),
      real("max_applied_impulse", FIELD(bullet.max_applied_impulse), 0.0, 1e9),
      real("joint_limit_max_impulse", FIELD(bullet.joint_limit_max_impulse), 0.0, 1e9),
      boolean("gyroscopic_term", FIELD(bullet.gyroscopic_term)),
      real("convex_hull_margin", FIELD(bullet.convex_hull_margin), 0.0, 0.1),
  };
  return t;
}

const std::vector<Option>& mujocoOptions() {
  static const std::vector<Option> t = {
      choice<MujocoOptions::Integrator>("integrator", FIELD(mujoco.integrator),
                                        {{"euler", MujocoOptions::Integrator::Euler},
                                         {"implicit", MujocoOptions::Integrator::Implicit},
                                         {"rk4", MujocoOptions::Integrator::Rk4}}),
      choice<MujocoOptions::Cone>("cone", FIELD(mujoco.cone),
                                  {{"pyramidal", MujocoOptions::Cone::Pyramidal},
                                   {"elliptic", MujocoOptions::Cone::Elliptic}}),
      choice<MujocoOptions::Solver>("solver", FIELD(mujoco.solver),
                                    {{"pgs", MujocoOptions::Solver::Pgs},
                                     {"cg", MujocoOptions::Solver::Cg},
                                     {"newton", MujocoOptions::Solver::Newton}}),
      integer("iterations", FIELD(mujoco.iterations), 1, 10000),
      real("tolerance", FIELD(mujoco.tolerance), 0.0, 1.0),
      integer("noslip_iterations", FIELD(mujoco.noslip_iterations), 0, 10000),
      real("noslip_tolerance", FIELD(mujoco.noslip_tolerance), 0.0, 1.0),
      real("impratio", FIELD(mujoco.impratio), 1e-6, 1e6),
      array<2>("solref", FIELD(mujoco.solref), -1e9, 1e9),
      array<5>("solimp", FIELD(mujoco.solimp), 0.0, 1e3),
      real("margin", FIELD(mujoco.margin), 0.0, 0.1),
      boolean("warmstart", FIELD(mujoco.warmstart)),
  };
  return t;
}

#undef FIELD

const std::vector<Option>& engineOptions(sim::Engine e) {
  return e == sim::Engine::Bullet ? bulletOptions() : mujocoOptions();
}

const Option* findOption(sim::Engine e, const std::string& key) {
  for (const auto& o : commonOptions())
    if (o.name == key) return &o;
  for (const auto& o : engineOptions(e))
    if (o.name == key) return &o;
  return nullptr;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

std::vector<std::string> physicsOptionNames(sim::Engine engine) {
  std::vector<std::string> names;
  for (const auto& o : commonOptions()) names.push_back(o.name);
  for (const auto& o : engineOptions(engine)) names.push_back(o.name);
  return names;
}

PhysicsVariant readPhysicsVariant(const std::string& name, const ConfigNode& node) {
  if (!node.isMap() && !node.isNull()) node.fail("expected a map of engine: and option overrides");
  PhysicsVariant v;
  v.name = name;
  if (node.isMap() && node.has("engine")) {
    const std::string e = node.getString("engine");
    const auto engine = sim::engineFromName(e);
    if (!engine)
      node.at("engine").fail("unknown engine '" + e + "'" + didYouMean(e, sim::engineNames()) + " (known: " +
                             joined(sim::engineNames()) + ")");
    v.engine = *engine;
  } else if (node.isMap()) {
    node.fail("variant '" + name + "' needs engine: (" + joined(sim::engineNames()) + ")");
  } else {
    node.fail("variant '" + name + "' needs engine: (" + joined(sim::engineNames()) + ")");
  }
  v.options.engine = v.engine;
  for (const std::string& key : node.keys()) {
    if (key == "engine") continue;
    const ConfigNode at = node.at(key);
    const Option* opt = findOption(v.engine, key);
    if (!opt) {
      for (const sim::Engine other : {sim::Engine::Bullet, sim::Engine::Mujoco})
        if (other != v.engine && findOption(other, key))
          at.fail(fmt::format("'{}' is a {} option; engine {} does not have it (its options: {})", key,
                              sim::engineName(other), sim::engineName(v.engine),
                              joined(physicsOptionNames(v.engine))));
      const auto names = physicsOptionNames(v.engine);
      at.fail(fmt::format("unknown {} option '{}'{} (known: {})", sim::engineName(v.engine), key,
                          didYouMean(key, names), joined(names)));
    }
    opt->read(at, v.options);
    v.keys.push_back(key);
  }
  return v;
}

void applyPhysicsVariant(const PhysicsVariant& v, sim::WorldOptions& to) {
  to.engine = v.engine;
  for (const std::string& key : v.keys) findOption(v.engine, key)->copy(v.options, to);
}

}  // namespace gecco::eval
