#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "gecco/core/config.hpp"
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
  EXPECT_EQ(TrialKey({0, "", 0, 0}).hash(), TrialKey({0, "", 0, 0}).hash());
  const std::uint64_t h = TrialKey({1, "flat", 0, 0}).hash();
  EXPECT_EQ(h, mix64(mix64(mix64(1) ^ hashString("flat")) ^ 0));
  EXPECT_EQ(hashString(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(hashString("a"), 0xaf63dc4c8601ec8cULL);  // FNV-1a test vector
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
