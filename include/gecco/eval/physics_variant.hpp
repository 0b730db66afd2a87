#pragma once
// Physics variants: a suite's `physics_variants:` list, each a name, an engine and option overrides
// (docs/physics_variants.md). Every variant runs the same trial keys; the keyed RNG never sees the
// variant, so every variant meets the same terrain, start and plan and their outcomes pair.
//
// The option names are one table per engine (common WorldOptions fields, then sim::BulletOptions or
// sim::MujocoOptions fields), each typed and range-checked; a key of another engine, or no engine's
// key, is an error naming the file, line and key (with the closest name of the chosen engine).
#include <string>
#include <vector>

#include "gecco/core/config.hpp"
#include "gecco/sim/world.hpp"

namespace gecco::eval {

struct PhysicsVariant {
  std::string name;                    ///< e.g. "bullet_50it"; part of each trial record's identity
  sim::Engine engine = sim::Engine::Bullet;
  std::vector<std::string> keys;       ///< the option keys the variant sets, in file order
  sim::WorldOptions options;           ///< WorldOptions{} with the engine and the overrides applied
};

/// Reads one variant (`node` is its map: `engine:` plus option keys) on the default WorldOptions.
/// Throws ConfigError naming the file, line and key for an unknown engine, an unknown key, a key
/// of another engine, a wrong type or an out-of-range value.
PhysicsVariant readPhysicsVariant(const std::string& name, const ConfigNode& node);

/// `to` with the variant's engine and each key it sets copied from its options; every other field
/// of `to` is kept (a benchmark's dt or profiling stays).
void applyPhysicsVariant(const PhysicsVariant& v, sim::WorldOptions& to);

/// The option names a variant of `engine` may set (common ones first), for messages and docs.
std::vector<std::string> physicsOptionNames(sim::Engine engine);

}  // namespace gecco::eval
