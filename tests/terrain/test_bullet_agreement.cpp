// SurfaceMap against Bullet: the terrain put into sim::World through addTerrain, and 10,000 random
// downward rays per suite terrain answered by both. They must agree on hit or miss, and on the
// height to 1 mm.
#include <gtest/gtest.h>

#include <cmath>

#include "gecco/core/rng.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/sim/world.hpp"
#include "gecco/terrain/terrain.hpp"
#include "support/flat_world.hpp"

using namespace gecco;
using namespace gecco::terrain;

namespace {

using test::anymal;

}  // namespace

TEST(TerrainBullet, TenThousandDownwardRaysAgreeWithBulletToOneMillimetre) {
  for (const auto& name : terrainNames()) {
    const Terrain t = generate(loadTerrainSpec(name), TrialKey{5, name, 1, 17});
    sim::World world(anymal());
    world.addTerrain(t.geometry);
    // The robot stands far from the course: World's ray test ignores it anyway, this keeps it honest.
    world.reset(Vec3(-30.0, 0.0, 0.6), Quat::Identity(), anymal().config.default_joint_pos);

    const Vec4 b = t.surface.boundsXY();
    const Vec2 z = t.surface.boundsZ();
    const double z_from = z.y() + 1.0, z_to = z.x() - 1.0;
    Rng rng(hashString(name));
    int hits = 0, disagree = 0;
    double worst = 0.0;
    for (int i = 0; i < 10000; ++i) {
      // Sample a little beyond the geometry so that misses are tested too.
      const double x = rng.uniform(b[0] - 0.3, b[2] + 0.3), y = rng.uniform(b[1] - 0.3, b[3] + 0.3);
      const auto ours = t.surface.raycastDown(x, y, z_from);
      const auto bullet = world.rayTestDown(x, y, z_from, z_to);
      if (ours.has_value() != bullet.has_value()) {
        if (++disagree <= 5)
          ADD_FAILURE() << name << ": at (" << x << ", " << y << ") SurfaceMap " << (ours ? "hits" : "misses")
                        << ", Bullet " << (bullet ? "hits" : "misses");
        continue;
      }
      if (!ours) continue;
      ++hits;
      const double err = std::abs(ours->p_W.z() - *bullet);
      worst = std::max(worst, err);
      if (err > 1e-3 && ++disagree <= 5)
        ADD_FAILURE() << name << ": at (" << x << ", " << y << ") SurfaceMap z " << ours->p_W.z() << " ("
                      << surfaceKindName(ours->kind) << "), Bullet z " << *bullet;
    }
    EXPECT_EQ(disagree, 0) << name;
    EXPECT_GT(hits, 5000) << name;  // most rays land on the terrain
    RecordProperty(name + "_worst_mm", std::to_string(worst * 1e3));
  }
}
