#pragma once
// What the sim tests share: gtest's printing of an engine parameter, and the one-joint rig (a base
// welded to the world, one arm on a revolute joint about y through the base origin) written as a
// robot.yaml for a test.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <ostream>
#include <string>

#include "gecco/sim/world.hpp"

// gtest prints a parameter with PrintTo: the engine's name instead of its bytes.
namespace gecco::sim {
inline void PrintTo(Engine e, std::ostream* os) { *os << engineName(e); }
}  // namespace gecco::sim

namespace gecco::test {

/// The arm's centre of mass `com_below` under the joint, its principal moment `i_com` about the
/// axis: its inertia about the axis is i_com + mass com_below^2.
struct Rig {
  double mass = 1.0;
  double com_below = 0.25;
  double i_com = 0.001;
  double pivotInertia() const { return i_com + mass * com_below * com_below; }
};

/// Writes the rig's URDF and robot.yaml (with `extra_yaml`, e.g. its actuator) into
/// GECCO_TEST_OUTPUT_DIR/<folder>/p<pid>/<name>; returns the robot.yaml. Per process, because ctest
/// runs an engine-parametrised test's instances at once: one rewrote the files the other was parsing.
inline std::filesystem::path writeRig(const std::string& folder, const std::string& name, const Rig& rig,
                                      const std::string& extra_yaml) {
  const std::filesystem::path dir =
      std::filesystem::path(GECCO_TEST_OUTPUT_DIR) / folder / ("p" + std::to_string(::getpid())) / name;
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "rig.urdf") << fmt::format(R"(<robot name="rig">
  <link name="base"><inertial><origin xyz="0 0 0"/><mass value="10"/>
    <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="J" type="continuous"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0"/><axis xyz="0 1 0"/><limit effort="1000" velocity="1000"/></joint>
  <link name="arm"><inertial><origin xyz="0 0 {}"/><mass value="{}"/>
    <inertia ixx="{}" iyy="{}" izz="{}" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>
)",
                                                 -rig.com_below, rig.mass, rig.i_com, rig.i_com, rig.i_com);
  std::ofstream(dir / "robot.yaml") << fmt::format(R"(name: rig
urdf: rig.urdf
base: base
joint_order: [J]
default_joint_pos: [0.0]
feet:
  - {{name: TIP, frame: arm, offset: [0.0, 0.0, {}], radius: 0.01}}
termination_bodies: []
spawn_height: 1.0
{}
)",
                                                   -rig.com_below, extra_yaml);
  return dir / "robot.yaml";
}

}  // namespace gecco::test
