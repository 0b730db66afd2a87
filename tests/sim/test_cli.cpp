// gecco-bench sim stand, end to end through the binary.
#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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

TEST(SimStandCli, RunsTheLstmActuatorFromTheSharedNetwork) {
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
