// The evaluation planner's robot-sized values from robot.yaml (plan::robotPlannerDefaults): ANYmal C's
// against the constants every shipped plan was made with, the Go2's against figures computed by hand
// from its URDF, and the errors of a robot.yaml that lacks them.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>

#include "gecco/core/error.hpp"
#include "gecco/plan/evaluation_planner.hpp"
#include "gecco/robot/config.hpp"

using namespace gecco;
using namespace gecco::plan;
namespace fs = std::filesystem;

namespace {

const fs::path kAnymal = fs::path(GECCO_SOURCE_DIR) / "robots/anymal_c/robot.yaml";
const fs::path kGo2 = fs::path(GECCO_SOURCE_DIR) / "robots/go2/robot.yaml";

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

/// The Go2's robot.yaml with `from` replaced by `to`, its URDF path made absolute.
fs::path patchedGo2(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = readText(kGo2);
  text = std::regex_replace(text, std::regex("urdf: go2.urdf"), "urdf: " + (kGo2.parent_path() / "go2.urdf").string());
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  const fs::path dir = fs::path(GECCO_TEST_OUTPUT_DIR) / "robot_planner";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p;
}

/// The first line holding `needle`; a needle ending in a newline must be the whole line.
int lineOf(const fs::path& p, const std::string& needle) {
  std::ifstream f(p);
  std::string l;
  const bool whole = !needle.empty() && needle.back() == '\n';
  for (int n = 1; std::getline(f, l); ++n)
    if (whole ? l + "\n" == needle : l.find(needle) != std::string::npos) return n;
  return -1;
}

const char* kGo2Block = "planner:\n  step_length_min: 0.104\n  step_length_max: 0.139\n  stance_width: 0.139\n";

}  // namespace

TEST(RobotPlannerDefaults, AnymalGivesTheConstantsEveryShippedPlanWasMadeWith) {
  // Bit for bit: a last-bit change would move footholds and so trials.
  const EvaluationPlannerParams p = robotPlannerDefaults(robot::loadRobot(kAnymal));
  EXPECT_EQ(p.step_length_min, 0.15);
  EXPECT_EQ(p.step_length_max, 0.20);
  EXPECT_EQ(p.stance_width, 0.2);
  EXPECT_EQ(p.stance_length, 0.9054);
  EXPECT_EQ(p.base_height, 0.55);
  EXPECT_EQ(p.contact_height, 0.03);
  // And the struct's own defaults are still ANYmal's (code that plans without a robot).
  const EvaluationPlannerParams d;
  EXPECT_EQ(d.step_length_min, p.step_length_min);
  EXPECT_EQ(d.step_length_max, p.step_length_max);
  EXPECT_EQ(d.stance_width, p.stance_width);
  EXPECT_EQ(d.stance_length, p.stance_length);
  EXPECT_EQ(d.base_height, p.base_height);
  EXPECT_EQ(d.contact_height, p.contact_height);
}

TEST(RobotPlannerDefaults, Go2StanceFollowsFromItsKinematicsAndFeet) {
  const EvaluationPlannerParams p = robotPlannerDefaults(robot::loadRobot(kGo2));
  // By hand from go2.urdf: hip joints at x = +-0.1934, thigh and calf 0.213 m (z in their frames),
  // the sphere 0.002 m behind the foot frame; default thighs 0.8 (front) / 1.0 (rear), calves -1.5.
  // A pitch phi about y takes (x, 0, z) to x cos(phi) + z sin(phi) along base x; the hip roll leaves x.
  auto footX = [](double hip_x, double thigh, double calf) {
    const double knee = thigh + calf;
    return hip_x - 0.213 * std::sin(thigh) - 0.002 * std::cos(knee) - 0.213 * std::sin(knee);
  };
  const double front = footX(0.1934, 0.8, -1.5), rear = footX(-0.1934, 1.0, -1.5);
  EXPECT_NEAR(front, 0.17629, 1e-5);
  EXPECT_NEAR(rear, -0.27227, 1e-5);
  EXPECT_NEAR(p.stance_length, front - rear, 1e-12);
  EXPECT_EQ(p.base_height, 0.319);   // nominal_base_height
  EXPECT_EQ(p.contact_height, 0.022);  // the URDF's foot sphere radius
  // robot.yaml's step lengths and width: ANYmal's 0.15, 0.20 and 0.2 m times the leg length ratio,
  // thigh + shank in the sagittal plane from the two URDFs (Go2: 0.213 + |(-0.002, -0.213)|; ANYmal:
  // 0.285 + |(-0.08795, -0.33797 + 0.0225)|, the foot sphere 0.0225 above the FOOT frame), to the mm.
  const double k = (0.213 + std::hypot(0.002, 0.213)) / (0.285 + std::hypot(0.08795, 0.33797 - 0.0225));
  EXPECT_NEAR(k, 0.6955, 1e-4);
  EXPECT_NEAR(p.step_length_min, 0.15 * k, 5e-4);
  EXPECT_NEAR(p.step_length_max, 0.20 * k, 5e-4);
  EXPECT_NEAR(p.stance_width, 0.2 * k, 5e-4);
}

TEST(RobotPlannerDefaults, ExplicitKeysOverTheRules) {
  const fs::path p = patchedGo2("explicit.yaml", kGo2Block,
                                std::string(kGo2Block) + "  stance_length: 0.5\n  base_height: 0.3\n  contact_height: 0.02\n");
  const EvaluationPlannerParams d = robotPlannerDefaults(robot::loadRobot(p));
  EXPECT_EQ(d.stance_length, 0.5);
  EXPECT_EQ(d.base_height, 0.3);
  EXPECT_EQ(d.contact_height, 0.02);
}

TEST(RobotPlannerDefaults, AMissingKeyNamesRobotYamlLineAndKey) {
  {
    // No planner: block at all: the top of the file.
    const fs::path p = patchedGo2("no_block.yaml", kGo2Block, "");
    try {
      robotPlannerDefaults(robot::loadRobot(p));
      FAIL() << "no error";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), p.string());
      EXPECT_EQ(e.line(), 1);
      EXPECT_EQ(e.key(), "planner.step_length_min");
      EXPECT_NE(std::string(e.what()).find("required key is missing"), std::string::npos) << e.what();
    }
  }
  {
    // A block without stance_width: the block (the line it starts on, its first key's).
    const fs::path p = patchedGo2("no_width.yaml", "  stance_width: 0.139\n", "");
    try {
      robotPlannerDefaults(robot::loadRobot(p));
      FAIL() << "no error";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), p.string());
      EXPECT_EQ(e.line(), lineOf(p, "planner:\n") + 1);
      EXPECT_EQ(e.key(), "planner.stance_width");
    }
  }
  {
    // base_height's rule needs nominal_base_height.
    const fs::path p = patchedGo2("no_height.yaml", "nominal_base_height: 0.319\n", "");
    try {
      robotPlannerDefaults(robot::loadRobot(p));
      FAIL() << "no error";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), "planner.base_height");
      EXPECT_NE(std::string(e.what()).find("nominal_base_height"), std::string::npos) << e.what();
    }
  }
}

TEST(RobotPlannerDefaults, FeetOfDifferentRadiiNeedAContactHeight) {
  const fs::path p = patchedGo2("radii.yaml", "{name: RL_foot, frame: RL_foot, offset: [-0.002, 0.0, 0.0], radius: 0.022}",
                                "{name: RL_foot, frame: RL_foot, offset: [-0.002, 0.0, 0.0], radius: 0.025}");
  try {
    robotPlannerDefaults(robot::loadRobot(p));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), p.string());
    EXPECT_EQ(e.key(), "feet[2].radius");
    EXPECT_EQ(e.line(), lineOf(p, "name: RL_foot"));
  }
}

TEST(RobotPlannerDefaults, BadValuesAreRefusedWhereRobotYamlSaysThem) {
  const fs::path p = patchedGo2("bad_max.yaml", "step_length_max: 0.139", "step_length_max: 0.05");
  try {
    robot::loadRobotConfig(p);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "planner.step_length_max");
    EXPECT_EQ(e.line(), lineOf(p, "step_length_max"));
  }
  const fs::path q = patchedGo2("typo.yaml", "  stance_width: 0.139\n", "  stance_widht: 0.139\n");
  try {
    robot::loadRobotConfig(q);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), lineOf(q, "stance_widht"));
  }
}
