#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "gecco/core/config.hpp"
#include "gecco/core/digest.hpp"
#include "gecco/core/error.hpp"
#include "gecco/core/suggest.hpp"
#include "gecco/core/rng.hpp"
#include "gecco/core/types.hpp"

using namespace gecco;

TEST(Rng, SameKeyAndStreamGiveSameSequence) {
  const TrialKey k{42, "stairs_up", 1, 7};
  Rng a = Rng::forKey(k, "terrain"), b = Rng::forKey(k, "terrain");
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.nextU64(), b.nextU64());
}

TEST(Rng, StreamsAndKeysAreIndependent) {
  const TrialKey k{42, "stairs_up", 1, 7};
  TrialKey k2 = k;
  k2.trial_index = 8;
  TrialKey k3 = k;
  k3.terrain = "stairs_down";
  std::set<std::uint64_t> firsts = {Rng::forKey(k, "terrain").nextU64(), Rng::forKey(k, "plan").nextU64(),
                                    Rng::forKey(k2, "terrain").nextU64(), Rng::forKey(k3, "terrain").nextU64()};
  EXPECT_EQ(firsts.size(), 4u);
}

TEST(Rng, KeyHashIsStableAcrossReleases) {
  // Pinned: results files store this hash; changing it silently breaks paired comparisons and merges.
  // The literals come from tests/core/rng_reference.py, a Python rewrite of the documented algorithm
  // (FNV-1a 64 of the terrain, SplitMix64's finaliser chained over seed, terrain, seed<<32|trial).
  EXPECT_EQ(TrialKey({0, "", 0, 0}).hash(), 0xa6bbc8dcbe30928cULL);
  EXPECT_EQ(TrialKey({1, "flat", 0, 0}).hash(), 0xe3e5099de17cebefULL);
  EXPECT_EQ(TrialKey({42, "stairs_up", 2, 499}).hash(), 0xc28e867940e3ed8aULL);
  EXPECT_EQ(TrialKey({7, "gaps", 4294967295u, 1}).hash(), 0x2f4ad437cbf641f1ULL);
  // Published vectors of the two building blocks: SplitMix64's first output from state 0, and FNV-1a 64.
  EXPECT_EQ(mix64(0), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(hashString(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(hashString("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(hashString("foobar"), 0x85944171f73967e8ULL);
}

TEST(Rng, UniformMomentsAndRange) {
  Rng r(123);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform(0.15, 0.20);
    ASSERT_GE(u, 0.15);
    ASSERT_LT(u, 0.20);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.175, 2e-4);
  EXPECT_NEAR(var, 0.05 * 0.05 / 12.0, 1e-5);
}

TEST(Rng, NormalMoments) {
  Rng r(7);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal(0.2, 0.1);
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.2, 1e-3);
  EXPECT_NEAR(sd, 0.1, 1e-3);
}

TEST(Rng, UniformIntCoversInclusiveRange) {
  Rng r(9);
  std::set<long long> seen;
  for (int i = 0; i < 1000; ++i) {
    const auto v = r.uniformInt(-2, 2);
    ASSERT_GE(v, -2);
    ASSERT_LE(v, 2);
    seen.insert(v);
  }
  EXPECT_EQ(seen.size(), 5u);
}

TEST(Config, ReadsTypedValuesWithDefaults) {
  auto c = ConfigNode::loadString("kp: 80\nkd: 2.5\nname: pd\nlist: [1, 2, 3]\nflag: true\n", "t.yaml");
  EXPECT_DOUBLE_EQ(c.getDouble("kp"), 80.0);
  EXPECT_DOUBLE_EQ(c.getDouble("missing", 3.0), 3.0);
  EXPECT_EQ(c.getString("name"), "pd");
  EXPECT_EQ(c.getDoubleVector("list", 3), (std::vector<double>{1, 2, 3}));
  EXPECT_TRUE(c.getBool("flag"));
  EXPECT_EQ(c.getInt("kp"), 80);
}

TEST(Config, UnknownKeyNamesFileLineAndKey) {
  auto c = ConfigNode::loadString("actuator:\n  kp: 80\n  kdd: 2\n", "robot.yaml");
  try {
    c.at("actuator").allowKeys({"kp", "kd"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "robot.yaml");
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.key(), "actuator.kdd");
    EXPECT_NE(std::string(e.what()).find("robot.yaml:3: key 'actuator.kdd': unknown key"), std::string::npos)
        << e.what();
  }
}

TEST(Config, UnknownKeyAndEnumValueSuggestTheClosestAllowedOne) {
  auto c = ConfigNode::loadString("actuator:\n  kp: 80\n  kdd: 2\ntype: lstmm\n", "robot.yaml");
  try {
    c.at("actuator").allowKeys({"kp", "kd", "effort_limit"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key (did you mean 'kd'?)"), std::string::npos) << e.what();
  }
  try {
    c.getEnum("type", {"pd", "lstm", "implicit_pd"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("(did you mean 'lstm'?)"), std::string::npos) << e.what();
  }
  // Nothing close: no suggestion, only the list.
  auto far = ConfigNode::loadString("zzzzzz: 1\n", "a.yaml");
  try {
    far.allowKeys({"kp", "kd"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).find("did you mean"), std::string::npos) << e.what();
  }
}

TEST(Suggest, EditDistanceCountsInsertionsDeletionsSubstitutionsAndSwaps) {
  EXPECT_EQ(editDistance("", ""), 0u);
  EXPECT_EQ(editDistance("kitten", "sitting"), 3u);  // the textbook pair: k->s, e->i, +g
  EXPECT_EQ(editDistance("flat", ""), 4u);
  EXPECT_EQ(editDistance("stairs_up", "stairs_upp"), 1u);
  EXPECT_EQ(editDistance("velocity_rf", "velocity_ref"), 1u);
  EXPECT_EQ(editDistance("ab", "ba"), 1u);  // a swap of neighbours is one edit
  EXPECT_EQ(editDistance("rnu", "run"), 1u);
  EXPECT_EQ(editDistance("ca", "abc"), 3u);  // optimal string alignment: no edit of a swapped pair
}

TEST(Suggest, ClosestNameTakesTyposAndAbbreviationsButNotStrangers) {
  const std::vector<std::string> terrains = {"flat", "slope_up", "slope_down", "stairs_up", "stairs_down", "rough"};
  EXPECT_EQ(closestName("stairs_upp", terrains), "stairs_up");
  EXPECT_EQ(closestName("slope-down", terrains), "slope_down");
  EXPECT_EQ(closestName("flta", terrains), "flat");  // two neighbours swapped: one edit
  EXPECT_EQ(closestName("fkta", terrains), "");      // 2 edits in 4 letters is not a typo
  EXPECT_EQ(closestName("stairs", terrains), "stairs_up");  // a prefix: the first that has it
  EXPECT_EQ(closestName("lava", terrains), "");
  EXPECT_EQ(closestName("flat", terrains), "");  // an exact name needs no suggestion
  EXPECT_EQ(didYouMean("rugh", terrains), " (did you mean 'rough'?)");
  EXPECT_EQ(didYouMean("lava", terrains), "");
}

// Found by fuzz_plan_yaml (tests/fuzz_regressions/plan_yaml): a flow list as a key escaped as
// yaml-cpp's "bad conversion", naming neither file nor key.
TEST(Config, AKeyThatIsAListOrAMapIsAConfigErrorAtItsLine) {
  auto c = ConfigNode::loadString("actuator:\n  kp: 80\n  [kd, 2]: 1\n", "robot.yaml");
  for (int which = 0; which < 2; ++which) {
    try {
      if (which == 0) c.at("actuator").allowKeys({"kp", "kd"});
      else (void)c.at("actuator").keys();
      FAIL() << "no error";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), "robot.yaml");
      EXPECT_EQ(e.line(), 3);
      EXPECT_EQ(e.key(), "actuator");
      EXPECT_NE(std::string(e.what()).find("a key must be a name, found a list as a key"), std::string::npos)
          << e.what();
    }
  }
}

TEST(Config, WrongTypeAndRangeAreErrors) {
  auto c = ConfigNode::loadString("kp: fast\nkd: -1\nv: [1, 2]\n", "a.yaml");
  EXPECT_THROW(c.getDouble("kp"), ConfigError);
  EXPECT_THROW(c.getDouble("kd", {}, 0.0), ConfigError);
  EXPECT_THROW(c.getDoubleVector("v", 3), ConfigError);
  EXPECT_THROW(c.getDouble("absent"), ConfigError);
  EXPECT_THROW(c.getEnum("kp", {"pd", "dc"}), ConfigError);
  try {
    c.getDouble("kd", {}, 0.0);
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.key(), "kd");
  }
}

TEST(Config, SyntaxErrorHasLine) {
  try {
    ConfigNode::loadString("a: 1\nb: [1, 2\nc: 3\n", "bad.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_GT(e.line(), 1);
  }
}

TEST(Config, MissingFileIsAnError) {
  EXPECT_THROW(ConfigNode::loadFile("/nonexistent/x.yaml"), ConfigError);
}

TEST(Config, SequenceElementsCarryIndexedKeyPaths) {
  auto c = ConfigNode::loadString("feet:\n  - name: LF\n  - name: RF\n    radius: x\n", "r.yaml");
  auto f = c.at("feet")[1];
  EXPECT_EQ(f.keyPath(), "feet[1]");
  try {
    f.getDouble("radius");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "feet[1].radius");
    EXPECT_EQ(e.line(), 4);
  }
}

TEST(Types, ProjectedGravityAndYaw) {
  EXPECT_TRUE(projectedGravity(Quat::Identity()).isApprox(Vec3(0, 0, -1)));
  // Yawing does not change projected gravity; pitching nose-down tilts it forward (+x in base frame).
  EXPECT_TRUE(projectedGravity(quatFromYaw(1.0)).isApprox(Vec3(0, 0, -1)));
  const Vec3 g = projectedGravity(quatFromRpy(0, 0.3, 0));
  EXPECT_NEAR(g.x(), std::sin(0.3), 1e-12);
  EXPECT_NEAR(yawOf(quatFromYaw(2.0)), 2.0, 1e-12);
  EXPECT_TRUE(rpyOf(quatFromRpy(0.3, -0.7, 2.5)).isApprox(Vec3(0.3, -0.7, 2.5), 1e-12));
  // At pitch 90 degrees roll and yaw are one rotation: it comes back as yaw, the same rotation.
  const Vec3 lock = rpyOf(quatFromRpy(0.2, M_PI / 2, 0.5));
  EXPECT_TRUE(quatFromRpy(lock.x(), lock.y(), lock.z()).isApprox(quatFromRpy(0.2, M_PI / 2, 0.5), 1e-9));
  const Quat q = quatWxyz(0.5, 0.5, 0.5, 0.5);
  EXPECT_TRUE(toWxyz(q).isApprox(Vec4(0.5, 0.5, 0.5, 0.5)));
}

// SHA-256 against the FIPS 180-2 examples (Appendix B) and `sha256sum` of the empty file.
TEST(Sha256, MatchesFipsExamples) {
  EXPECT_EQ(gecco::sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(gecco::sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(gecco::sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, FileOfAMillionAsIsReadInChunks) {
  // FIPS 180-2 B.3: one million 'a', larger than the reader's 64 KiB chunk.
  const auto dir = std::filesystem::temp_directory_path() / ("gecco_sha_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto f = dir / "a.bin";
  std::ofstream(f, std::ios::binary) << std::string(1000000, 'a');
  const gecco::FileDigest d = gecco::sha256File(f);
  EXPECT_EQ(d.bytes, 1000000u);
  EXPECT_EQ(d.sha256, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  try {
    gecco::sha256File(dir / "missing.onnx");
    ADD_FAILURE() << "a missing file hashed";
  } catch (const gecco::Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.onnx"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}
