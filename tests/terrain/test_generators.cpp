// The paper's geometry, asserted on generated terrains; determinism; bad terrain files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "gecco/core/error.hpp"
#include "gecco/terrain/terrain.hpp"
#include "support/errors.hpp"

using namespace gecco;
using namespace gecco::terrain;

namespace {

Terrain make(const std::string& name, std::uint32_t trial = 0, std::uint64_t seed = 1) {
  return generate(loadTerrainSpec(name), TrialKey{seed, name, 0, trial});
}

std::vector<Box> ofKind(const Terrain& t, SurfaceKind k) {
  std::vector<Box> out;
  for (const auto& b : t.geometry.boxes)
    if (b.kind == k) out.push_back(b);
  std::sort(out.begin(), out.end(), [](const Box& a, const Box& b) {
    return a.center.x() != b.center.x() ? a.center.x() < b.center.x() : a.center.y() < b.center.y();
  });
  return out;
}

const std::vector<std::string> kSuite = {
    "flat",           "slope_up",       "slope_down",     "stairs_up",      "stairs_down",
    "stairs_up_05",   "stairs_up_10",   "stairs_up_15",   "stairs_down_05", "stairs_down_10",
    "stairs_down_15", "stepping_stones_easy", "stepping_stones", "narrow_beam", "rough",
    "pyramid_stairs", "random_boxes"};

}  // namespace

TEST(TerrainRegistry, ListsEveryShippedTerrain) {
  const auto names = terrainNames();
  for (const auto& n : kSuite) EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
}

TEST(TerrainGeometry, StairsHavePaperTreadAndRiser) {
  struct Case {
    const char* name;
    double riser;
  } cases[] = {{"stairs_up", 0.20},     {"stairs_down", -0.20},    {"stairs_up_15", 0.15},
               {"stairs_down_15", -0.15}, {"stairs_up_10", 0.10},   {"stairs_down_10", -0.10},
               {"stairs_up_05", 0.05},    {"stairs_down_05", -0.05}};
  for (const auto& c : cases) {
    const Terrain t = make(c.name);
    const auto steps = ofKind(t, SurfaceKind::Stair);
    ASSERT_GE(steps.size(), 20u) << c.name;  // the staircase fills the 5 m feature section
    for (std::size_t k = 0; k < steps.size(); ++k) {
      EXPECT_NEAR(2.0 * steps[k].half_extents.x(), 0.25, 1e-12) << c.name << " step " << k;
      EXPECT_NEAR(steps[k].top(), (k + 1) * c.riser, 1e-12) << c.name << " step " << k;
    }
    // The same, seen through the SurfaceMap at the middle of each tread, from hand values.
    const double x0 = t.course.feature_start;
    EXPECT_NEAR(x0, 0.8, 1e-12);
    for (int k = 1; k <= 20; ++k) {
      const auto h = t.surface.heightAt(x0 + (k - 0.5) * 0.25, 0.3);
      ASSERT_TRUE(h);
      EXPECT_NEAR(*h, k * c.riser, 1e-12) << c.name << " step " << k;
      // Both risers of a tread are edges: its middle is half a tread from them.
      EXPECT_NEAR(t.surface.edgeDistance(x0 + (k - 0.5) * 0.25, 0.3), 0.125, 1e-9) << c.name << " step " << k;
    }
    // Goal on the stairs, end platform at the top.
    EXPECT_GE(t.course.feature_end, t.course.goal_distance);
    EXPECT_NEAR(*t.surface.heightAt(t.course.length - 0.1, 0.0), steps.size() * c.riser, 1e-12);
  }
}

TEST(TerrainGeometry, SteppingStonesHavePaperSizeGapAndHeightSpread) {
  const Terrain t = make("stepping_stones", 3);
  const auto stones = ofKind(t, SurfaceKind::Stone);
  ASSERT_GE(stones.size(), 5u * 9u);
  double zmin = 1e9, zmax = -1e9;
  for (const auto& s : stones) {
    EXPECT_NEAR(2 * s.half_extents.x(), 0.35, 1e-12);
    EXPECT_NEAR(2 * s.half_extents.y(), 0.35, 1e-12);
    EXPECT_DOUBLE_EQ(s.yaw, 0.0);
    zmin = std::min(zmin, s.top());
    zmax = std::max(zmax, s.top());
  }
  EXPECT_LE(zmax - zmin, 0.10);
  EXPECT_GT(zmax - zmin, 0.05);  // 45 uniform draws in +-0.05 fill most of the range
  // Centre column: rows 0.20 m apart (+- twice the 0.02 m jitter), and the +-0.10 m stance is on stone.
  std::vector<Box> centre;
  for (const auto& s : stones)
    if (std::abs(s.center.y()) < 0.1) centre.push_back(s);
  ASSERT_GE(centre.size(), 9u);
  for (std::size_t k = 0; k + 1 < centre.size(); ++k) {
    const double gap = (centre[k + 1].center.x() - centre[k + 1].half_extents.x()) -
                       (centre[k].center.x() + centre[k].half_extents.x());
    EXPECT_GE(gap, 0.20 - 0.04 - 1e-12);
    EXPECT_LE(gap, 0.20 + 0.04 + 1e-12);
  }
  for (const auto& s : centre) {
    for (double y : {-0.10, 0.10}) {
      const auto hit = t.surface.raycastDown(s.center.x(), y, 5.0);
      ASSERT_TRUE(hit);
      EXPECT_EQ(hit->kind, SurfaceKind::Stone);
      EXPECT_NEAR(hit->p_W.z(), s.top(), 1e-12);
    }
  }
  // Between two centre stones is the pit, at least pit_depth below both.
  for (std::size_t k = 0; k + 1 < centre.size(); ++k) {
    const double xg = 0.5 * (centre[k].center.x() + centre[k].half_extents.x() + centre[k + 1].center.x() -
                             centre[k + 1].half_extents.x());
    const auto hit = t.surface.raycastDown(xg, 0.0, 5.0);
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->kind, SurfaceKind::Pit);
    EXPECT_GE(std::min(centre[k].top(), centre[k + 1].top()) - hit->p_W.z(), 1.0 - 1e-12);
  }
}

TEST(TerrainGeometry, EasySteppingStonesAreWideWithNarrowGaps) {
  const Terrain t = make("stepping_stones_easy", 5);
  const auto stones = ofKind(t, SurfaceKind::Stone);
  ASSERT_GE(stones.size(), 3u * 6u);
  std::set<long> columns;
  for (const auto& s : stones) {
    EXPECT_NEAR(2 * s.half_extents.x(), 0.80, 1e-12);
    EXPECT_NEAR(2 * s.half_extents.y(), 0.80, 1e-12);
    EXPECT_NEAR(s.top(), 0.0, 1e-12);
    columns.insert(std::lround(s.center.y() / 0.85));
  }
  EXPECT_EQ(columns.size(), 3u);
  // Gaps 0.05 m +- 2 x 0.01 m jitter along the centre column.
  std::vector<Box> centre;
  for (const auto& s : stones)
    if (std::abs(s.center.y()) < 0.2) centre.push_back(s);
  for (std::size_t k = 0; k + 1 < centre.size(); ++k) {
    const double gap = (centre[k + 1].center.x() - 0.4) - (centre[k].center.x() + 0.4);
    EXPECT_GE(gap, 0.03 - 1e-12);
    EXPECT_LE(gap, 0.07 + 1e-12);
  }
}

TEST(TerrainGeometry, NarrowBeamIsThirtyCentimetresWideOverAPit) {
  const Terrain t = make("narrow_beam");
  const auto beams = ofKind(t, SurfaceKind::Beam);
  ASSERT_EQ(beams.size(), 1u);
  EXPECT_NEAR(2 * beams[0].half_extents.y(), 0.30, 1e-12);
  for (double x = t.course.feature_start + 0.01; x < t.course.feature_end; x += 0.37) {
    EXPECT_NEAR(*t.surface.heightAt(x, 0.149), 0.0, 1e-12);
    EXPECT_NEAR(*t.surface.heightAt(x, -0.149), 0.0, 1e-12);
    const auto side = t.surface.raycastDown(x, 0.151, 5.0);
    ASSERT_TRUE(side);
    EXPECT_EQ(side->kind, SurfaceKind::Pit);
    EXPECT_NEAR(side->p_W.z(), -1.0, 1e-12);
    EXPECT_NEAR(t.surface.edgeDistance(x, 0.0), 0.15, 1e-9);
  }
}

TEST(TerrainGeometry, SlopesRiseAtTheirAngle) {
  for (const char* name : {"slope_up", "slope_down"}) {
    const Terrain t = make(name);
    const double sign = std::string(name) == "slope_up" ? 1.0 : -1.0;
    const double x0 = t.course.feature_start;
    for (double d : {0.01, 1.0, 2.5, 4.99}) {
      const auto hit = t.surface.raycastDown(x0 + d, 0.2, 5.0);
      ASSERT_TRUE(hit);
      EXPECT_EQ(hit->kind, SurfaceKind::Slope);
      EXPECT_NEAR(hit->p_W.z(), sign * d * std::tan(15.0 * M_PI / 180.0), 1e-9) << name << " d " << d;
      EXPECT_NEAR(std::acos(hit->normal_W.z()), 15.0 * M_PI / 180.0, 1e-9);
    }
    // Platforms meet the ramp without a step, and the joints are no edges (the sides are).
    EXPECT_NEAR(t.surface.edgeDistance(x0 + 0.01, 0.0), t.course.half_width, 1e-9) << name;
    EXPECT_NEAR(t.surface.edgeDistance(t.course.feature_end - 0.01, 0.0), t.course.half_width, 1e-9) << name;
    EXPECT_NEAR(*t.surface.heightAt(x0 - 0.01, 0.0), 0.0, 1e-12);
    EXPECT_NEAR(*t.surface.heightAt(t.course.feature_end + 0.01, 0.0), sign * 5.0 * std::tan(15.0 * M_PI / 180.0),
                1e-9);
  }
}

TEST(TerrainGeometry, RoughHasIsaacLabAmplitudes) {
  const Terrain t = make("rough");
  ASSERT_EQ(t.geometry.heightfields.size(), 1u);
  const auto& hf = t.geometry.heightfields[0];
  EXPECT_DOUBLE_EQ(hf.spacing, 0.1);
  std::map<long, int> levels;  // in millimetres
  for (int iy = 1; iy < hf.ny - 1; ++iy)
    for (int ix = 1; ix < hf.nx - 1; ++ix) levels[std::lround(hf.height(ix, iy) * 1000)]++;
  const std::set<long> expected = {20, 40, 60, 80, 100};
  std::set<long> seen;
  for (const auto& [mm, n] : levels) seen.insert(mm);
  EXPECT_EQ(seen, expected);
  for (int ix = 0; ix < hf.nx; ++ix) EXPECT_EQ(hf.height(ix, 0), 0.0);
  EXPECT_NEAR(hf.origin.x(), t.course.feature_start, 1e-12);
  // The field meets both platforms at their height: no edge there, only along the sides (pit).
  const double hw = 0.5 * (hf.ny - 1) * hf.spacing;
  EXPECT_NEAR(t.surface.edgeDistance(t.course.feature_start + 0.01, 0.0), hw, 1e-9);
  EXPECT_NEAR(t.surface.edgeDistance(t.course.feature_end - 0.01, 0.3), hw - 0.3, 1e-9);
}

TEST(TerrainGeometry, EveryCourseIsLongEnoughWithPitsDeepEnough) {
  for (const auto& name : kSuite) {
    const Terrain t = make(name);
    EXPECT_GE(t.course.length, t.course.goal_distance + 0.5) << name;
    EXPECT_DOUBLE_EQ(t.course.goal_distance, 5.0);
    EXPECT_NEAR(t.course.start_behind + t.course.feature_start, 2.0, 1e-12) << name;  // start platform length
    // The robot stands on the start platform, with ground under the whole body.
    for (double x : {-0.6, 0.0, 0.6})
      for (double y : {-0.3, 0.3}) {
        const auto hit = t.surface.raycastDown(x, y, 5.0);
        ASSERT_TRUE(hit) << name;
        EXPECT_EQ(hit->kind, SurfaceKind::Platform) << name;
        EXPECT_DOUBLE_EQ(hit->p_W.z(), 0.0) << name;
      }
    // Ground (not pit) under the course line all the way past the goal, on every terrain without gaps.
    if (name.find("stones") == std::string::npos) {
      for (double x = -1.0; x < t.course.length; x += 0.05) {
        const auto hit = t.surface.raycastDown(x, 0.0, 10.0);
        ASSERT_TRUE(hit) << name << " x " << x;
        EXPECT_NE(hit->kind, SurfaceKind::Pit) << name << " x " << x;
      }
    }
    // Every walkable box top stands at least pit_depth above the pit floor.
    EXPECT_DOUBLE_EQ(t.course.pit_depth, 1.0);
    for (const auto& b : t.geometry.boxes) {
      if (b.kind == SurfaceKind::Pit) {
        EXPECT_NEAR(b.top(), t.course.pit_floor_z, 1e-12);
        continue;
      }
      if (b.pitch != 0.0) continue;
      EXPECT_GE(b.top() - t.course.pit_floor_z, t.course.pit_depth - 1e-12) << name;
    }
    // Beside the course is the pit.
    const auto side = t.surface.raycastDown(2.0, t.course.half_width + 0.2, 10.0);
    ASSERT_TRUE(side) << name;
    EXPECT_EQ(side->kind, SurfaceKind::Pit) << name;
  }
}

TEST(TerrainDeterminism, SameKeySameGeometryBitForBit) {
  for (const auto& name : kSuite) {
    const TerrainSpec spec = loadTerrainSpec(name);
    const TrialKey key{77, name, 2, 123};
    const Terrain a = generate(spec, key), b = generate(spec, key);
    ASSERT_EQ(a.geometry.boxes.size(), b.geometry.boxes.size());
    for (std::size_t i = 0; i < a.geometry.boxes.size(); ++i) {
      const Box &p = a.geometry.boxes[i], &q = b.geometry.boxes[i];
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(p.center[k], q.center[k]);
        ASSERT_EQ(p.half_extents[k], q.half_extents[k]);
      }
      ASSERT_EQ(p.yaw, q.yaw);
      ASSERT_EQ(p.pitch, q.pitch);
    }
    ASSERT_EQ(a.geometry.heightfields.size(), b.geometry.heightfields.size());
    for (std::size_t i = 0; i < a.geometry.heightfields.size(); ++i)
      ASSERT_TRUE(a.geometry.heightfields[i].heights == b.geometry.heightfields[i].heights);
  }
}

TEST(TerrainDeterminism, DifferentKeysGiveDifferentStones) {
  const TerrainSpec spec = loadTerrainSpec("stepping_stones");
  const Terrain a = generate(spec, {1, "stepping_stones", 0, 0});
  for (const TrialKey& k : {TrialKey{1, "stepping_stones", 0, 1}, TrialKey{1, "stepping_stones", 1, 0},
                            TrialKey{2, "stepping_stones", 0, 0}}) {
    const Terrain b = generate(spec, k);
    ASSERT_EQ(a.geometry.boxes.size(), b.geometry.boxes.size());
    int differ_top = 0, differ_xy = 0;
    for (std::size_t i = 0; i < a.geometry.boxes.size(); ++i) {
      if (a.geometry.boxes[i].kind != SurfaceKind::Stone) continue;
      differ_top += a.geometry.boxes[i].top() != b.geometry.boxes[i].top();
      differ_xy += a.geometry.boxes[i].center.head<2>() != b.geometry.boxes[i].center.head<2>();
    }
    EXPECT_GT(differ_top, 40) << k.str();
    EXPECT_GT(differ_xy, 40) << k.str();
  }
  const TerrainSpec rs = loadTerrainSpec("rough");
  EXPECT_FALSE(generate(rs, {1, "rough", 0, 0}).geometry.heightfields[0].heights ==
               generate(rs, {1, "rough", 0, 1}).geometry.heightfields[0].heights);
}

// ------------------------------------------------------------------------------------------
// Bad input: one clear error naming the file and the key.

namespace {

std::string writeTemp(const std::string& stem, const std::string& text) {
  const auto dir = std::filesystem::path(GECCO_TEST_OUTPUT_DIR) / "terrain_bad";
  std::filesystem::create_directories(dir);
  const auto p = dir / (stem + ".yaml");
  std::ofstream(p) << text;
  return p.string();
}

std::string errorOf(const std::string& name_or_path) { return test::errorOf([&] { loadTerrainSpec(name_or_path); }); }

}  // namespace

TEST(TerrainBadInput, UnknownTerrainNameIsNamed) {
  const std::string msg = errorOf("stairs_sideways");
  EXPECT_NE(msg.find("unknown terrain 'stairs_sideways'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("stairs_up"), std::string::npos) << msg;  // lists the known ones
}

TEST(TerrainBadInput, MissingSizeNamesFileAndKey) {
  const auto p = writeTemp("missing_riser", "generator: stairs\nstairs:\n  direction: up\n  tread: 0.25\n");
  const std::string msg = errorOf(p);
  EXPECT_NE(msg.find(p), std::string::npos) << msg;
  EXPECT_NE(msg.find("stairs.riser"), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing"), std::string::npos) << msg;
}

TEST(TerrainBadInput, NegativeSizeNamesFileLineAndKey) {
  const auto p = writeTemp("negative_width", "generator: beam\nbeam:\n  width: -0.3\n");
  const std::string msg = errorOf(p);
  EXPECT_NE(msg.find(p + ":3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("beam.width"), std::string::npos) << msg;
  EXPECT_NE(msg.find("positive"), std::string::npos) << msg;
  const auto q = writeTemp("negative_course", "generator: flat\ncourse:\n  pit_depth: -1\n");
  EXPECT_NE(errorOf(q).find("course.pit_depth"), std::string::npos) << errorOf(q);
}

TEST(TerrainBadInput, GapWiderThanTheCourseAllows) {
  const auto p = writeTemp("wide_gap",
                           "generator: stepping_stones\nstepping_stones:\n  stone_length: 0.35\n"
                           "  stone_width: 0.35\n  gap: 2.5\n");
  const std::string msg = errorOf(p);
  EXPECT_NE(msg.find(p), std::string::npos) << msg;
  EXPECT_NE(msg.find("stepping_stones.gap"), std::string::npos) << msg;
  EXPECT_NE(msg.find("wider than the course allows"), std::string::npos) << msg;
}

TEST(TerrainBadInput, UnknownKeyIsNamed) {
  const auto p = writeTemp("typo", "generator: stairs\nstairs:\n  direction: up\n  tread: 0.25\n  risr: 0.2\n");
  const std::string msg = errorOf(p);
  EXPECT_NE(msg.find(p + ":5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("stairs.risr"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key"), std::string::npos) << msg;
  const auto q = writeTemp("stray_section", "generator: flat\nbeam:\n  width: 0.3\n");
  EXPECT_NE(errorOf(q).find("'beam' does not apply"), std::string::npos) << errorOf(q);
}

TEST(TerrainBadInput, CourseTooShortForTheGoal) {
  const auto p = writeTemp("short", "generator: flat\ncourse:\n  feature_length: 2.0\n  end_length: 0.5\n");
  const std::string msg = errorOf(p);
  EXPECT_NE(msg.find("short of goal_distance"), std::string::npos) << msg;
  EXPECT_NE(msg.find(p), std::string::npos) << msg;
}

// The goal check measures the course each generator builds (the default course: the feature
// section starts 0.8 m past the start; the goal is at 5 m and needs 0.5 m of ground beyond it).
// Each case is one a check of feature_length alone judged wrongly, or a flat one at the limit.
TEST(TerrainBadInput, TheGoalCheckMeasuresTheCourseAsEachGeneratorBuildsIt) {
  struct Case {
    std::string name, yaml;
    bool accepted;
    std::string refused_at;  // the key named when refused
  };
  const std::string stairs = "generator: stairs\nstairs:\n  tread: 0.25\n  riser: 0.1\n";
  const std::vector<Case> cases = {
      // 10 risers end at 0.8 + 2.5 m, the end platform at 4.8 m: the goal lies over the pit.
      {"stairs_up_10_risers", stairs + "  direction: up\n  num_steps: 10\n", false, "stairs.num_steps"},
      {"stairs_down_10_risers", stairs + "  direction: down\n  num_steps: 10\n", false, "stairs.num_steps"},
      // 3 up, a 0.5 m top, 2 down: 0.8 + 1.75 + 1.5 = 4.05 m.
      {"pyramid_3", stairs + "  direction: pyramid\n  num_steps: 3\n  top_length: 0.5\n", false, "stairs.num_steps"},
      // 18 risers: 0.8 + 4.5 + 1.5 = 6.8 m.
      {"stairs_up_18_risers", stairs + "  direction: up\n  num_steps: 18\n", true, ""},
      // Whole samples of 1 m: 4.4 m of field is 4 m, the course 0.8 + 4 + 0.5 = 5.3 m.
      {"rough_rounded_down", "generator: rough\nrough:\n  spacing: 1.0\ncourse:\n  feature_length: 4.4\n  end_length: 0.5\n",
       false, "course"},
      // Whole rows of stones: 5 rows of 0.8 m and a last gap of 0.3 m make 4.3 m of 4.1: 5.6 m.
      {"stones_rounded_up", "generator: stepping_stones\nstepping_stones:\n  stone_length: 0.5\n  stone_width: 0.5\n"
       "  gap: 0.3\ncourse:\n  feature_length: 4.1\n  end_length: 0.5\n", true, ""},
      // Whole boxes of 0.75 m: 6 make 4.5 m of 4.1: 5.8 m.
      {"boxes_rounded_up", "generator: random_boxes\nrandom_boxes:\n  grid_width: 0.75\ncourse:\n  feature_length: 4.1\n"
       "  end_length: 0.5\n", true, ""},
      {"flat_at_the_limit", "generator: flat\ncourse:\n  feature_length: 4.2\n  end_length: 0.5\n", true, ""},
      {"flat_short", "generator: flat\ncourse:\n  feature_length: 4.1\n  end_length: 0.5\n", false, "course"},
      {"slope_at_the_limit", "generator: slope\nslope:\n  angle_deg: 10\n  direction: up\ncourse:\n"
       "  feature_length: 4.2\n  end_length: 0.5\n", true, ""},
      {"beam_short", "generator: beam\nbeam:\n  width: 0.3\ncourse:\n  feature_length: 4.1\n  end_length: 0.5\n",
       false, "course"},
  };
  for (const auto& c : cases) {
    const std::string file = c.name + ".yaml";
    if (c.accepted) {
      TerrainSpec spec;
      ASSERT_NO_THROW(spec = parseTerrainSpec(c.yaml, c.name, file)) << c.name;
      for (std::uint32_t trial : {0u, 7u}) {
        const Terrain t = generate(spec, TrialKey{3, c.name, 1, trial});
        EXPECT_GE(t.course.length, 5.5 - 1e-9) << c.name;
        // Ground under the goal: the robot that reaches it stands on something.
        const auto hit = t.surface.raycastDown(5.0 + 0.25, 0.0, 5.0);
        if (spec.generator != Generator::SteppingStones && spec.generator != Generator::RandomBoxes)
          EXPECT_TRUE(hit && hit->kind != SurfaceKind::Pit) << c.name;
      }
    } else {
      std::string msg;
      try {
        parseTerrainSpec(c.yaml, c.name, file);
      } catch (const Error& e) {
        msg = e.what();
      }
      EXPECT_NE(msg.find("short of goal_distance"), std::string::npos) << c.name << ": " << msg;
      EXPECT_NE(msg.find("key '" + c.refused_at + "'"), std::string::npos) << c.name << ": " << msg;
    }
  }
}

// Limits that protect the machine: a terrain that would allocate too much is refused when its file
// is read, at the key that sets its resolution, before any memory is taken.
namespace {
std::string terrainError(const std::string& yaml) {
  return test::errorOf([&] { parseTerrainSpec(yaml, "big", "terrains/big.yaml"); });
}
}  // namespace

TEST(TerrainLimits, AHeightfieldOfTenToTheTenSamplesIsRefusedAtItsSpacing) {
  // 1000 m x 1000 m at 0.01 m: 10^5 x 10^5 samples, 240 GB.
  const std::string msg = terrainError(
      "generator: rough\ncourse: {feature_length: 1000, half_width: 500}\nrough:\n  spacing: 0.01\n");
  EXPECT_NE(msg.find("terrains/big.yaml:4: key 'rough.spacing': this terrain would need 1e+10 heightfield samples; "
                     "the limit is 1e+06"),
            std::string::npos)
      << msg;
  // The same course at 1 m spacing: 1002 x 1002 samples, just over; 10 m course at 0.01 m: 1002 x 102, under.
  EXPECT_NE(terrainError("generator: rough\ncourse: {feature_length: 1000, half_width: 500}\nrough:\n  spacing: 1.0\n")
                .find("1.004e+06 heightfield samples"),
            std::string::npos);
  EXPECT_EQ(terrainError("generator: rough\ncourse: {feature_length: 10, half_width: 0.5}\nrough:\n  spacing: 0.01\n"),
            "(no error)");
}

TEST(TerrainLimits, TerrainsOfTooManyBoxesAreRefusedAtTheKeyThatMakesThem) {
  EXPECT_NE(terrainError("generator: stairs\ncourse: {feature_length: 1000}\nstairs:\n  direction: up\n"
                         "  tread: 0.001\n  riser: 0.1\n")
                .find("big.yaml:5: key 'stairs.tread': this terrain would need 1e+06 boxes (steps); the limit is 2e+04"),
            std::string::npos);
  EXPECT_NE(terrainError("generator: random_boxes\ncourse: {feature_length: 1000, half_width: 10}\nrandom_boxes:\n"
                         "  grid_width: 0.05\n")
                .find("big.yaml:4: key 'random_boxes.grid_width': this terrain would need 8e+06 boxes"),
            std::string::npos);
  EXPECT_NE(terrainError("generator: stepping_stones\ncourse: {feature_length: 1000}\nstepping_stones:\n"
                         "  stone_length: 0.05\n  stone_width: 0.05\n  gap: 0.05\n  columns: 99\n")
                .find("big.yaml:4: key 'stepping_stones.stone_length': this terrain would need 9.9e+05 boxes (stones)"),
            std::string::npos);
}
