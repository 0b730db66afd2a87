// robot.yaml + URDF: input = robot.yaml, NUL, URDF text. Both are written to the scratch folder
// (robot.yaml names its URDF, relative to itself, as the project's does: seeds say
// `urdf: anymal_c.urdf`) and read as loadRobot does, with meshes stubbed (load_meshes = false: a mesh
// path from the input must not make assimp read arbitrary files of the machine).
#include "fuzz_common.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/robot/model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gecco;
  auto [yaml, urdf] = fuzz::splitAtNul(data, size);
  const auto yaml_file = fuzz::writeInput("robot/robot.yaml", yaml);
  fuzz::writeInput("robot/anymal_c.urdf", urdf);
  fuzz::refusalIsFine([&] {
    robot::RobotConfig config = robot::loadRobotConfig(yaml_file);
    robot::UrdfOptions opt;
    opt.package_paths = config.package_paths;
    opt.load_meshes = false;
    robot::RobotModel model = robot::loadUrdf(config.urdf, opt);
    robot::validateAgainstModel(config, model);
    // What the World and the planners do first with a loaded robot.
    robot::Robot r{model, config, {}};
    for (const auto& j : config.joint_order) r.policy_to_body.push_back(model.bodyOfJoint(j));
    for (std::size_t i = 0; i < config.feet.size(); ++i)
      (void)robot::footPositionInBase(r, i, config.default_joint_pos);
  });
  return 0;
}
