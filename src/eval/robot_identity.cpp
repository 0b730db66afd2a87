#include "gecco/eval/robot_identity.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "gecco/core/digest.hpp"
#include "gecco/policy/identity.hpp"

namespace gecco::eval {

const char* robotSourceName(RobotSource source) {
  switch (source) {
    case RobotSource::Run: return "run";
    case RobotSource::Report: return "report";
    case RobotSource::SimParams: return "sim_params";
  }
  return "?";
}

std::string RobotIdentity::line() const {
  if (name.empty()) return "unknown";
  if (!known()) return name + " (robot.yaml and URDF digests unknown" + (note.empty() ? std::string() : ": " + note) + ")";
  return fmt::format("{}, {:.3f} kg | {} sha256 {} | {} sha256 {}", name, mass_kg, robot_yaml, robot_yaml_sha256, urdf,
                     urdf_sha256);
}

RobotIdentity identifyRobot(const robot::Robot& robot) {
  RobotIdentity id;
  id.name = robot.config.name;
  id.mass_kg = robot.model.totalMass();
  id.robot_yaml = policy::displayPath(robot.config.file);
  id.robot_yaml_sha256 = sha256File(robot.config.file).sha256;
  id.urdf = policy::displayPath(robot.config.urdf);
  id.urdf_sha256 = sha256File(robot.config.urdf).sha256;
  return id;
}

std::string robotIdentityToJson(const RobotIdentity& id) {
  nlohmann::ordered_json j;
  j["name"] = id.name;
  j["mass_kg"] = id.mass_kg;
  j["robot_yaml"] = id.robot_yaml;
  j["robot_yaml_sha256"] = id.robot_yaml_sha256;
  j["urdf"] = id.urdf;
  j["urdf_sha256"] = id.urdf_sha256;
  j["recorded"] = robotSourceName(id.recorded);
  if (!id.note.empty()) j["note"] = id.note;
  return j.dump();
}

RobotIdentity robotIdentityFromJson(const JsonValue& j) {
  if (!j.isObject()) j.fail("expected the robot's identity (an object)");
  RobotIdentity id;
  id.name = j.at("name").asString();
  if (id.name.empty()) j.at("name").fail("expected the robot's name");
  id.mass_kg = j.at("mass_kg").asNumberOrNaN();
  if (!(id.mass_kg >= 0.0)) j.at("mass_kg").fail("expected a mass >= 0 (kg)");
  id.robot_yaml = j.at("robot_yaml").asString();
  id.robot_yaml_sha256 = j.at("robot_yaml_sha256").asString();
  id.urdf = j.at("urdf").asString();
  id.urdf_sha256 = j.at("urdf_sha256").asString();
  const std::string recorded = j.at("recorded").asString();
  bool found = false;
  for (const RobotSource r : {RobotSource::Run, RobotSource::Report, RobotSource::SimParams})
    if (recorded == robotSourceName(r)) id.recorded = r, found = true;
  if (!found) j.at("recorded").fail("expected \"run\", \"report\" or \"sim_params\", got '" + recorded + "'");
  if (const auto n = j.find("note")) id.note = n->asString();
  return id;
}

RobotIdentity robotFromSimParams(const std::string& sim_params, const std::string& note) {
  RobotIdentity id;
  id.recorded = RobotSource::SimParams;
  id.note = note;
  // SuiteEnvironmentFactory::simParameters writes " robot=NAME (FILE)".
  const std::string tag = " robot=";
  const auto at = sim_params.find(tag);
  if (at == std::string::npos) return id;
  const auto from = at + tag.size();
  const auto end = sim_params.find_first_of(" |", from);
  id.name = sim_params.substr(from, end == std::string::npos ? std::string::npos : end - from);
  return id;
}

}  // namespace gecco::eval
