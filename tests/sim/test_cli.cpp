// gecco-bench sim stand, end to end through the binary.
#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "gecco/robot/config.hpp"
#include "support/shared_data.hpp"

namespace fs = std::filesystem;

namespace {

struct Run {
  int exit_code = -1;
  std::string output;
};

Run bench(const std::string& args) {
  const fs::path dir = fs::path(GECCO_TEST_OUTPUT_DIR) / "sim_cli";
  fs::create_directories(dir);
  // One capture file per process: ctest runs the tests of this file in parallel processes.
  const fs::path out = dir / ("out_" + std::to_string(::getpid()) + ".txt");
  const std::string cmd = "GECCO_SHARED_DIR='" + std::string(GECCO_SHARED_DIR) + "' '" + GECCO_BENCH_EXE + "' " + args +
                          " > '" + out.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  Run r;
  if (status != -1 && WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  std::ifstream f(out);
  std::stringstream ss;
  ss << f.rdbuf();
  r.output = ss.str();
  return r;
}

}  // namespace

TEST(SimStandCli, PrintsHeightsAndASummaryAndSucceedsWhenStanding) {
  const auto r = bench("sim stand --seconds 3 --rate 2");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("height_m"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("    3.00 "), std::string::npos) << r.output;  // a sample at t = 3 s
  EXPECT_NE(r.output.find("summary: actuator pd steady height 0.51"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("stands"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("# world bullet"), std::string::npos) << r.output;  // every solver setting logged
}

// "stands" at the height the robot's geometry gives. Kinematic height: the base over the contact
// spheres' centres at the default pose (the URDF's kinematic chain, no simulator) plus their radius.
// Under its weight a PD leg sags by about m g / kp: at kp 500 a few millimetres below that height,
// at robot.yaml's kp 80 some 500/80 times as far. The feet carry the robot's weight, m g.
TEST(SimStandCli, TheSteadyHeightIsTheKinematicHeightLessAPdSagThatScalesWithOneOverKp) {
  auto steadyOf = [](const auto& r) {
    const auto at = r.output.find("steady height ");
    return at == std::string::npos ? -1.0 : std::stod(r.output.substr(at + std::string("steady height ").size()));
  };
  const auto soft = bench("sim stand --seconds 3 --rate 2");
  const auto stiff = bench("sim stand --seconds 3 --rate 2 --kp 500 --kd 10");
  ASSERT_EQ(soft.exit_code, 0) << soft.output;
  ASSERT_EQ(stiff.exit_code, 0) << stiff.output;
  EXPECT_NE(stiff.output.find(": stands"), std::string::npos) << stiff.output;
  const auto robot = gecco::robot::loadRobot(fs::path(GECCO_SOURCE_DIR) / "robots/anymal_c/robot.yaml");
  ASSERT_EQ(robot.config.actuator.kp, 80.0);
  double centre_depth = 0.0;
  for (std::size_t i = 0; i < robot.config.feet.size(); ++i)
    centre_depth -= gecco::robot::footPositionInBase(robot, i, robot.config.default_joint_pos).z() / 4.0;
  const double kinematic = centre_depth + robot.config.feet[0].radius;
  const double h80 = steadyOf(soft), h500 = steadyOf(stiff);
  EXPECT_LT(h500, kinematic + 1e-3) << "kinematic " << kinematic;
  EXPECT_GT(h500, kinematic - 0.01) << "kinematic " << kinematic;
  const double ratio = (kinematic - h80) / (kinematic - h500);
  EXPECT_GT(ratio, 0.8 * 500.0 / 80.0) << h80 << " " << h500 << " " << kinematic;
  EXPECT_LT(ratio, 1.2 * 500.0 / 80.0) << h80 << " " << h500 << " " << kinematic;
  const double mg = robot.model.totalMass() * 9.81;
  const auto carry = stiff.output.find("feet carry ");
  ASSERT_NE(carry, std::string::npos) << stiff.output;
  EXPECT_NEAR(std::stod(stiff.output.substr(carry + std::string("feet carry ").size())), mg, 0.5);
}

TEST(SimStandCli, RunsTheLstmActuatorFromTheSharedNetwork) {
  GECCO_REQUIRE_SHARED();
  const auto r = bench("sim stand --seconds 2 --actuator lstm");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("# actuator lstm network="), std::string::npos) << r.output;
}

TEST(SimStandCli, AMissingRobotFileIsOneClearErrorAndExit2) {
  const auto r = bench("sim stand --robot /nonexistent/robot.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/robot.yaml"), std::string::npos) << r.output;
}

TEST(SimStandCli, ARobotThatDoesNotStandStillExitsNonZero) {
  // Kp 40 / Kd 5 (IsaacLab's DC motor) pitches the base ~8.7 deg: not level within 2 deg.
  const auto r = bench("sim stand --seconds 6 --actuator dc_motor");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("DOES NOT STAND STILL"), std::string::npos) << r.output;
}
