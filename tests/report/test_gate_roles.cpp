// The gate workflow's verdict: cells paired by policy role, both sides' identities, the identical-
// checkpoint warning and each cell's smallest detectable drop (hand-counted synthetic runs).
#include <gtest/gtest.h>

#include <functional>

#include "gecco/core/error.hpp"
#include "gecco/core/rng.hpp"
#include "gecco/report/compare.hpp"
#include "gecco/report/summary.hpp"

using namespace gecco;
using namespace gecco::report;

namespace {

// One terrain, 3 seeds x 100 trials; trial k of seed s passes when (7 s + k) % 10 < 8 (240 of 300),
// and `weak` fails a further 3 in 10 of them.
Summary run(const std::string& policy, bool weak, const std::vector<policy::PolicyIdentity>& ids) {
  eval::RunHeader h;
  h.suite_name = "smoke";
  h.suite_digest = "d";
  h.revision = "r";
  h.terrains = {"flat"};
  h.policies = {policy};
  h.seeds = 3;
  h.trials = 100;
  h.identities = ids;
  std::vector<eval::TrialResult> v;
  for (std::uint32_t s = 0; s < 3; ++s)
    for (std::uint32_t k = 0; k < 100; ++k) {
      eval::TrialResult r;
      r.terrain = "flat";
      r.policy = policy;
      r.seed_index = s;
      r.trial_index = k;
      r.key = TrialKey{2026, "flat", s, k}.hash();
      r.success = (7 * s + k) % 10 < 8 && !(weak && (7 * s + k) % 10 < 3);
      r.outcome = r.success ? eval::Outcome::Success : eval::Outcome::BodyContact;
      v.push_back(r);
    }
  return summarize(h, v);
}

policy::PolicyIdentity id(const std::string& role, const std::string& file_sha, const std::string& ckpt_sha) {
  policy::PolicyIdentity i;
  i.role = role;
  i.kind = "onnx";
  i.policy_file = "policies/" + role + ".yaml";
  i.policy_sha256 = file_sha;
  i.has_checkpoint = true;
  i.checkpoint = "ckpt/" + role + ".onnx";
  i.checkpoint_bytes = 10;
  i.checkpoint_sha256 = ckpt_sha;
  return i;
}

const std::string kA(64, 'a'), kB(64, 'b'), kC(64, 'c');

}  // namespace

TEST(GateRoles, ARenamedCandidatePairsWithTheReferenceRole) {
  const Summary ref = run("my_policy", false, {id("my_policy", kA, kB)});
  const Summary cand_run = run("my_policy_v2", true, {id("my_policy_v2", kA, kC)});
  const Summary cand = applyRoles(cand_run, {{"my_policy_v2", "my_policy"}});
  GateOptions o;
  o.policies = {"my_policy"};
  const GateResult r = compareSummaries(ref, cand, o);
  ASSERT_EQ(r.cells.size(), 1u);
  EXPECT_EQ(r.cells[0].policy, "my_policy");
  EXPECT_EQ(r.cells[0].shared, 300);
  EXPECT_EQ(r.cells[0].b, 90);  // 3 in 10 of the trials lost, none gained
  EXPECT_EQ(r.cells[0].c, 0);
  EXPECT_EQ(r.cells[0].verdict, Verdict::Regression);
  ASSERT_EQ(r.identities.size(), 1u);
  ASSERT_NE(r.identities[0].candidate, nullptr);
  EXPECT_EQ(r.identities[0].candidate->checkpoint, "ckpt/my_policy_v2.onnx");
  EXPECT_FALSE(r.identities[0].identical_checkpoint);
  const std::string md = gateMarkdown(r, "ref.json", ref, "cand", cand);
  EXPECT_NE(md.find("sha256 `" + kB + "`"), std::string::npos) << md;
  EXPECT_NE(md.find("sha256 `" + kC + "`"), std::string::npos) << md;
  EXPECT_EQ(md.find("identical"), std::string::npos) << md;
}

TEST(GateRoles, UnknownRoleOrACollisionIsBadInput) {
  const Summary cand = run("b", false, {});
  EXPECT_THROW(applyRoles(cand, {{"nope", "a"}}), Error);
  Summary two = cand;
  two.policies.push_back("a");
  EXPECT_THROW(applyRoles(two, {{"b", "a"}}), Error);
}

TEST(GateRoles, VerdictSaysIdenticalCheckpointsOrWarnsOnTheSameNetwork) {
  const Summary ref = run("p", false, {id("p", kA, kB)});
  const Summary same = run("p", false, {id("p", kA, kB)});
  GateResult r = compareSummaries(ref, same, {});
  ASSERT_EQ(r.identities.size(), 1u);
  EXPECT_TRUE(r.identities[0].identical_files);
  EXPECT_NE(gateMarkdown(r, "a", ref, "b", same).find("identical checkpoints"), std::string::npos);

  // Another policy file around the same network (e.g. an action scale edited): a warning.
  const Summary rescaled = run("p", true, {id("p", kC, kB)});
  r = compareSummaries(ref, rescaled, {});
  EXPECT_TRUE(r.identities[0].identical_checkpoint);
  EXPECT_FALSE(r.identities[0].identical_files);
  const std::string md = gateMarkdown(r, "a", ref, "b", rescaled);
  EXPECT_NE(md.find("warning: the candidate's checkpoint is byte-identical"), std::string::npos) << md;

  // A run from before identities: said, not guessed.
  const Summary old = run("p", false, {});
  r = compareSummaries(ref, old, {});
  EXPECT_EQ(r.identities[0].candidate, nullptr);
  EXPECT_NE(gateMarkdown(r, "a", ref, "b", old).find("candidate: not recorded"), std::string::npos);
}

TEST(GateRoles, EachCellStatesTheSmallestDropItCouldDetect) {
  const Summary ref = run("p", false, {});
  const GateResult r = compareSummaries(ref, ref, {});
  // 300 trials, tolerance 5 pp: more than 15 lost are needed (16 / 300 = 5.3 pp; 6 would do for p).
  EXPECT_DOUBLE_EQ(r.cells[0].min_detectable, 16.0 / 300.0);
  EXPECT_NE(gateMarkdown(r, "a", ref, "b", ref).find("| 5.3 pp | ok |"), std::string::npos);
}
