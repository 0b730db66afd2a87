#pragma once
// The set-up of the tests that put ANYmal on flat ground: the project's robot (loaded once per
// process), the ground, and the options a standing robot needs on each engine.
#include <string>

#include "gecco/eval/flat_walk.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/sim/world.hpp"

namespace gecco::test {

/// robots/anymal_c/robot.yaml of this checkout.
inline const robot::Robot& anymal() {
  static const robot::Robot r = robot::loadRobot(std::string(GECCO_SOURCE_DIR) + "/robots/anymal_c/robot.yaml");
  return r;
}

/// One box, its top at z = 0, reaching `half_extent` m from the origin in x and y (the harness's
/// own flat ground; the default is the sim tests' size).
inline terrain::Geometry flatGround(double half_extent = 20.0) { return eval::flatGround(half_extent); }

/// MuJoCo stands with MuJoCo Menagerie's quadruped setting, elliptic cones with impratio 100, not
/// with its defaults: under the pyramidal cone (where impratio 1 is all there is) each friction row
/// is as soft as the normal one (solref 0.02, solimp 0.9-0.95), a standing foot's tangential load
/// makes it creep, and ANYmal's feet splay 10 cm in 10 s while the base sinks onto its knees
/// (MujocoStanding.UnderMujocosDefaultConeTheFeetCreepApartAndTheBaseSinks in tests/sim pins that).
inline sim::WorldOptions standingOptions(sim::Engine engine) {
  sim::WorldOptions o;
  o.engine = engine;
  if (engine == sim::Engine::Mujoco) {
    o.mujoco.cone = sim::MujocoOptions::Cone::Elliptic;
    o.mujoco.impratio = 100.0;
  }
  return o;
}

}  // namespace gecco::test
