// A policy made in code (policy::LoadOptions::make_policy, eval::SuitePolicy::make_policy: how the
// Python module runs a callable) gets the policy file's layout and action map, the same size checks
// as a kind, and is marked in the suite digest and the run header.
#include <gtest/gtest.h>

#include <filesystem>

#include "gecco/core/error.hpp"
#include "gecco/eval/episode.hpp"
#include "gecco/eval/run_header.hpp"
#include "gecco/eval/runner.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/policy/policy.hpp"
#include "test_files.hpp"

using namespace gecco;
using namespace gecco::eval;
namespace fs = std::filesystem;

namespace {

const fs::path kOut = fs::path(GECCO_TEST_OUTPUT_DIR) / "made_in_code";

// Every action value `value`; a wrong input size on request.
class Constant final : public policy::Policy {
 public:
  Constant(int n, int m, double value) : n_(n), m_(m), value_(value) {}
  int inputSize() const override { return n_; }
  int outputSize() const override { return m_; }
  int maxBatch() const override { return 1 << 20; }
  void act(const MatX& obs, MatX& actions) override { actions.setConstant(obs.rows(), m_, value_); }
  std::unique_ptr<policy::Policy> clone() const override { return std::make_unique<Constant>(*this); }
  std::string describe() const override { return "constant"; }

 private:
  int n_, m_;
  double value_;
};

// The file's own kind, test_constant, makes the same actions (0.3 on every joint): with the same
// file, both must give the same trials.
Suite constantSuite() {
  const fs::path pol = test::writeFile(
      kOut, "const.yaml",
      "name: c\nkind: test_constant\nlayout: " + std::string(GECCO_SOURCE_DIR) +
          "/policies/layouts/isaaclab_velocity_flat_48.yaml\ncommand: velocity\n"
          "action: {scale: 0.5, offset: default_pose}\nparams: {value: 0.3}\n");
  const fs::path suite = test::writeFile(
      kOut, "suite.yaml",
      "name: mic\nseed: 9\nseeds: 1\ntrials: 3\nrobot: " + std::string(GECCO_SOURCE_DIR) +
          "/robots/anymal_c/robot.yaml\nterrains: [flat, rough]\npolicies:\n  c: " + pol.string() +
          "\ntime_limit: 1.0\n");
  return loadSuite(suite);
}

std::vector<std::string> records(const Suite& s) {
  SuiteEnvironmentFactory f(s);
  RunnerOptions o;
  o.threads = 1;
  o.batch_size = 3;
  std::vector<std::string> out;
  for (const auto& r : runTrials(enumerateTrials(s), f, o)) out.push_back(trialToJson(r));
  return out;
}

}  // namespace

TEST(MadeInCode, APolicyMadeInCodeRunsThePolicyFilesLayoutAndActionMapAsItsKindWould) {
  const Suite by_kind = constantSuite();
  Suite in_code = by_kind;
  int n_seen = -1, m_seen = -1;
  in_code.policies[0].make_policy = [&](const robot::Robot&, const policy::LoadedPolicy& lp) {
    n_seen = lp.observation.size();
    m_seen = lp.action_map.size();
    return std::unique_ptr<policy::Policy>(std::make_unique<Constant>(n_seen, m_seen, 0.3));
  };
  in_code.policies[0].made_in_code = "test";
  const auto a = records(by_kind), b = records(in_code);
  EXPECT_EQ(n_seen, 48);  // IsaacLab's flat layout
  EXPECT_EQ(m_seen, 12);  // ANYmal C's joints
  ASSERT_EQ(a.size(), 6u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a[0], a[3]);  // flat and rough trials differ: the equality above is not vacuous
}

TEST(MadeInCode, TheDigestAndTheHeaderSayThePolicyWasMadeInCode) {
  const Suite by_kind = constantSuite();
  Suite in_code = by_kind;
  in_code.policies[0].make_policy = [](const robot::Robot&, const policy::LoadedPolicy& lp) {
    return std::unique_ptr<policy::Policy>(
        std::make_unique<Constant>(lp.observation.size(), lp.action_map.size(), 0.3));
  };
  in_code.policies[0].made_in_code = "python";
  EXPECT_NE(by_kind.digest(), in_code.digest());  // never resumed or merged with the file's network
  EXPECT_NE(in_code.canonicalText().find("made in code by python"), std::string::npos);
  SuiteEnvironmentFactory f_kind(by_kind), f_code(in_code);
  const RunHeader h_kind = runHeader(f_kind, Shard{}), h_code = runHeader(f_code, Shard{});
  ASSERT_EQ(h_code.identities.size(), 1u);
  EXPECT_EQ(h_kind.identities[0].kind, "test_constant");
  EXPECT_EQ(h_code.identities[0].kind, "python");
  EXPECT_FALSE(h_code.identities[0].has_checkpoint);
  EXPECT_EQ(h_code.identities[0].policy_sha256, h_kind.identities[0].policy_sha256);  // the same file
  EXPECT_EQ(h_code.contracts, h_kind.contracts);  // the same layout, actuator and delays
}

TEST(MadeInCode, APolicyMadeInCodeOfTheWrongSizeIsRefusedAsAKindsWouldBe) {
  Suite s = constantSuite();
  s.policies[0].make_policy = [](const robot::Robot&, const policy::LoadedPolicy& lp) {
    return std::unique_ptr<policy::Policy>(std::make_unique<Constant>(47, lp.action_map.size(), 0.0));
  };
  s.policies[0].made_in_code = "test";
  try {
    SuiteEnvironmentFactory f(s);
    FAIL() << "a 47-input policy for a 48-value layout loaded";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("takes 47 observation values but the layout"), std::string::npos) << m;
    EXPECT_NE(m.find("has 48"), std::string::npos) << m;
  }
}
