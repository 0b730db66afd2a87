#pragma once
// The MJCF text MuJoCo compiles for one robot on static terrain (private to the MuJoCo backend).
//
// Written from the project's own RobotModel, not through MuJoCo's URDF import: that import fuses
// the root link into the world body and drops mesh collisions. MJCF body frames are the URDF body
// frames (the inertial goes into <inertial pos fullinertia>), so MuJoCo's xpos/xquat are the frames
// every public pose means, with no conversion.
//
// Elements are named by index (the robot's names may hold characters XML or MuJoCo refuse):
// mjcfName() gives each name, and the backend finds ids with mj_name2id.
#include <string>
#include <vector>

#include "gecco/core/types.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/sim/actuator.hpp"
#include "gecco/sim/world.hpp"
#include "gecco/terrain/geometry.hpp"

namespace gecco::sim::detail {

/// The geom group that holds the terrain and nothing else: mj_ray is given this group alone.
constexpr int kMjTerrainGroup = 2;

/// Element names: body b ("b<b>"), the joint of body b ("j<b>"), shape s of body b ("g<b>_<s>"),
/// terrain geom k ("t<k>", boxes first, then heightfields), heightfield asset k ("h<k>"), the
/// actuator of policy joint i ("a<i>").
std::string mjcfBodyName(int b);
std::string mjcfJointName(int b);
std::string mjcfGeomName(int b, int s);
std::string mjcfTerrainName(int k);
std::string mjcfHfieldName(int k);
std::string mjcfActuatorName(int i);

/// Where MuJoCo's heightfield geom goes and how it is scaled: the geom at (grid centre, z_min),
/// elevation = z_range * data with data in [0, 1] (what the backend writes into hfield_data after
/// compiling), and a solid base of `base` below z_min.
struct MjHfieldPlacement {
  Vec3 pos = Vec3::Zero();
  double half_x = 0.0, half_y = 0.0;
  double z_min = 0.0, z_range = 0.0;
  double base = 0.0;
};
MjHfieldPlacement mjHfieldPlacement(const terrain::HeightField& hf);

/// Everything the text depends on. `drive` may be null (no implicit drive: the actuators have no gains).
struct MjcfScene {
  const robot::Robot* robot = nullptr;
  const WorldOptions* options = nullptr;
  const std::vector<terrain::Box>* boxes = nullptr;
  const std::vector<terrain::HeightField>* heightfields = nullptr;
  const robot::JointDynamics* joint_dynamics = nullptr;
  const ImplicitDrive* drive = nullptr;
};

/// The whole model as MJCF. Throws gecco::Error for a robot MuJoCo cannot simulate (a moving body
/// without mass, a floating joint below the base).
std::string writeMjcf(const MjcfScene& scene);

}  // namespace gecco::sim::detail
