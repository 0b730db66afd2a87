// The gate workflow end to end on the shipped IsaacLab checkpoint (needs ../shared: every test of
// this file is in the GateShared suite, label `shared`). Two terrains of the smoke suite (flat and
// slope_down, 3 seeds x 8 trials), the cells where a wrong action scale shows: measured by hand,
// scale 0.5 -> 0.3 takes flat 100 -> 41.7 % and slope_down 100 -> 54.2 %.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "test_files.hpp"

namespace fs = std::filesystem;
using gecco::test::readFile;
using gecco::test::shell;
using gecco::test::writeFile;

namespace {

const std::string kSrc = GECCO_SOURCE_DIR;
const fs::path kCkpt = fs::path(GECCO_SHARED_DIR) / "checkpoints/isaaclab_anymal_c_flat/physx_anymal.onnx";
// sha256sum of the shipped checkpoint (shared data, never rewritten).
const std::string kCkptSha = "d11535c3a4750631766ba38e6fc3a79c703e59104c8b4cce158f9ce74ab01613";

std::string suiteText(const std::string& policy_name, const fs::path& policy_file) {
  std::string s = readFile(kSrc + "/bench/smoke.yaml");
  s = std::regex_replace(s, std::regex("robot: \\.\\./robots"), "robot: " + kSrc + "/robots");
  s = std::regex_replace(s, std::regex("trials: [0-9]+"), "trials: 8");
  s = std::regex_replace(s, std::regex("terrains:\\n(  - .*\\n)+"), "terrains:\n  - flat\n  - slope_down\n");
  s = std::regex_replace(s, std::regex("policies:\\n(  .*\\n)+"),
                         "policies:\n  " + policy_name + ": " + policy_file.string() + "\n");
  return s;
}

struct Cli {
  int rc;
  std::string out;
};

Cli bench(const fs::path& dir, const std::string& args) {
  const fs::path log = dir / "cli.txt";
  const int rc = shell(std::string("\"") + GECCO_BENCH_EXE + "\" " + args + " > \"" + log.string() + "\" 2>&1");
  return {rc, readFile(log)};
}

std::string sha256sum(const fs::path& f, const fs::path& dir) {
  const fs::path out = dir / (f.filename().string() + ".sha256");
  if (shell("sha256sum '" + f.string() + "' > '" + out.string() + "'") != 0) return "";
  return readFile(out).substr(0, 64);
}

}  // namespace

TEST(GateShared, SameCheckpointPassesAndAWeakenedRenamedCopyFailsNamingTheCells) {
  if (!fs::exists(kCkpt)) GTEST_SKIP() << "needs " << kCkpt;
  const fs::path dir = fs::path(GECCO_TEST_OUTPUT_DIR) / "gate_shared";
  fs::remove_all(dir);
  fs::create_directories(dir);

  // A: the shipped policy file. B: a copy of it around a renamed copy of the checkpoint, under
  // another name, with the action scale 0.3 (a wrong export setting).
  const fs::path policy_a = kSrc + "/policies/isaaclab_anymal_c_flat.yaml";
  fs::copy_file(kCkpt, dir / "renamed_v2.onnx");
  std::string weak = readFile(policy_a);
  weak = std::regex_replace(weak, std::regex("name: isaaclab_anymal_c_flat"), "name: my_policy_v2");
  weak = std::regex_replace(weak, std::regex("scale: 0\\.5"), "scale: 0.3");
  weak = std::regex_replace(weak, std::regex("checkpoint: .*"), "checkpoint: " + (dir / "renamed_v2.onnx").string());
  weak = std::regex_replace(weak, std::regex("layout: layouts/"), "layout: " + kSrc + "/policies/layouts/");
  const fs::path policy_b = writeFile(dir, "my_policy_v2.yaml", weak);
  const fs::path suite_a = writeFile(dir, "suite_a.yaml", suiteText("isaaclab_anymal_c_flat", policy_a));
  const fs::path suite_b = writeFile(dir, "suite_b.yaml", suiteText("my_policy_v2", policy_b));

  Cli r = bench(dir, "-q run " + suite_a.string() + " --out " + (dir / "a").string() + " --threads 2");
  ASSERT_EQ(r.rc, 0) << r.out;
  r = bench(dir, "-q run " + suite_a.string() + " --out " + (dir / "a_again").string() + " --threads 2");
  ASSERT_EQ(r.rc, 0) << r.out;
  r = bench(dir, "-q run " + suite_b.string() + " --out " + (dir / "b").string() + " --threads 2");
  ASSERT_EQ(r.rc, 0) << r.out;

  // The same checkpoint twice: pass, and the verdict says the checkpoints are identical.
  r = bench(dir, "gate --reference " + (dir / "a/summary.json").string() + " --candidate " + (dir / "a_again").string());
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("PASS (no regression in 2 cells)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("identical checkpoints"), std::string::npos) << r.out;

  // The weakened copy, paired by role despite its other name and file: fail, naming both cells.
  const std::string md = (dir / "verdict.md").string();
  r = bench(dir, "gate --reference " + (dir / "a/summary.json").string() + " --candidate " + (dir / "b").string() +
                     " --role my_policy_v2=isaaclab_anymal_c_flat --markdown " + md);
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("FAIL (2 of 2 cells regressed)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| flat | isaaclab_anymal_c_flat | 100.0 % | 41.7 % |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| slope_down | isaaclab_anymal_c_flat | 100.0 % | 54.2 % |"), std::string::npos) << r.out;
  // Both sides' SHA-256s: the policy files differ, the checkpoints are the same bytes (warned).
  EXPECT_NE(r.out.find("sha256 `" + sha256sum(policy_a, dir) + "`"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sha256 `" + sha256sum(policy_b, dir) + "`"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("renamed_v2.onnx`, 164513 bytes, sha256 `" + kCkptSha + "`"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("physx_anymal.onnx`, 164513 bytes, sha256 `" + kCkptSha + "`"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("checkpoint is byte-identical to the reference's"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("producer pytorch"), std::string::npos) << r.out;
  EXPECT_EQ(readFile(md), r.out);

  // Without --role, one policy on each side pairs by default, and the verdict says so.
  r = bench(dir, "gate --reference " + (dir / "a/summary.json").string() + " --candidate " + (dir / "b").string());
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("is judged as the reference's only policy"), std::string::npos) << r.out;
  // A role the reference lacks is bad input (exit 2) naming it and the reference's policies.
  r = bench(dir, "gate --reference " + (dir / "a/summary.json").string() + " --candidate " + (dir / "b").string() +
                     " --role my_policy_v2=nope");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("no policy 'nope' (it has: isaaclab_anymal_c_flat)"), std::string::npos) << r.out;
}
