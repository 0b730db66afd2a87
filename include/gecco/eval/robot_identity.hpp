#pragma once
// Which robot a result is of: its name, mass and the SHA-256 of its robot.yaml and URDF, in every
// results header, summary.json and report, beside the policies' identities (policy/identity.hpp).
// The suite digest covers robot.yaml's bytes but not the URDF's, and a report should say the robot
// in words: a Go2 number must never pass for an ANYmal one.
#include <string>

#include "gecco/core/json.hpp"
#include "gecco/robot/config.hpp"

namespace gecco::eval {

/// Who computed a robot's identity (as policy::IdentitySource does a policy's, plus the name alone
/// of a header from before robot identities).
enum class RobotSource {
  Run,        ///< the run, from the files it loaded
  Report,     ///< `report`, from a suite file with the run's digest
  SimParams,  ///< a header from before robot identities: the name from its simulator line, nothing else
};
/// "run", "report" or "sim_params": the identity's "recorded" value in results headers and summary.json.
const char* robotSourceName(RobotSource source);

struct RobotIdentity {
  std::string name;               ///< robot.yaml `name`; "" in a header from before robot identities
  double mass_kg = 0.0;           ///< the URDF's total mass (no payload), kg; 0 when not known
  std::string robot_yaml;         ///< display path (policy::displayPath)
  std::string robot_yaml_sha256;  ///< "" when not known
  std::string urdf;               ///< display path
  std::string urdf_sha256;        ///< "" when not known
  RobotSource recorded = RobotSource::Run;
  /// Why the digests are unknown or were computed later ("" for a run's own).
  std::string note;

  bool known() const { return !robot_yaml_sha256.empty(); }
  /// "anymal_c, 52.135 kg | robots/anymal_c/robot.yaml sha256 3a9b... | robots/anymal_c/anymal_c.urdf
  /// sha256 d8b6...", "anymal_c (robot.yaml and URDF digests unknown: <note>)", or "unknown": the one
  /// text of a robot in reports, header refusals and the gate's notes.
  std::string line() const;
};

/// The identity of a loaded robot: its files hashed (throws gecco::Error naming a file it cannot read).
RobotIdentity identifyRobot(const robot::Robot& robot);

/// One JSON object (text) for results headers and summary.json.
std::string robotIdentityToJson(const RobotIdentity& id);
/// Reads robotIdentityToJson's object; errors name the file, line and key.
RobotIdentity robotIdentityFromJson(const JsonValue& j);

/// The robot a header from before robot identities names in its simulator line ("... robot=NAME
/// (FILE) ..."), recorded "sim_params" with `note`; an empty name when the line has none.
RobotIdentity robotFromSimParams(const std::string& sim_params, const std::string& note);

}  // namespace gecco::eval
