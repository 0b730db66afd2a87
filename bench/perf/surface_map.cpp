// SurfaceMap queries per second on the suite's stairs, stones and rough ground, and terrain
// generation per second (geometry + SurfaceMap, as the runner builds one per trial).
#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <vector>

#include "gecco/core/rng.hpp"
#include "gecco/terrain/terrain.hpp"

using namespace gecco;
using namespace gecco::terrain;

namespace {

const Terrain& terrainFor(const std::string& name) {
  static std::map<std::string, Terrain> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, generate(loadTerrainSpec(name), TrialKey{1, name, 0, 0})).first;
  return it->second;
}

// Query points over the course (start platform to end platform, platforms' width plus a margin).
std::vector<Vec3> points(const Terrain& t, int n) {
  Rng r(42);
  std::vector<Vec3> p(n);
  for (auto& q : p)
    q = Vec3(r.uniform(-t.course.start_behind, t.course.length), r.uniform(-t.course.half_width - 0.2, t.course.half_width + 0.2),
             r.uniform(-0.2, 0.3));
  return p;
}

const char* kNames[] = {"stairs_up", "stepping_stones", "rough"};

void BM_HeightAt(benchmark::State& st) {
  const Terrain& t = terrainFor(kNames[st.range(0)]);
  const auto p = points(t, 4096);
  std::size_t i = 0;
  for (auto _ : st) {
    const Vec3& q = p[i++ & 4095];
    benchmark::DoNotOptimize(t.surface.heightAt(q.x(), q.y()));
  }
  st.SetItemsProcessed(st.iterations());
  st.SetLabel(kNames[st.range(0)]);
}

void BM_RaycastDown(benchmark::State& st) {
  const Terrain& t = terrainFor(kNames[st.range(0)]);
  const auto p = points(t, 4096);
  std::size_t i = 0;
  for (auto _ : st) {
    const Vec3& q = p[i++ & 4095];
    benchmark::DoNotOptimize(t.surface.raycastDown(q.x(), q.y(), q.z() + 1.0));
  }
  st.SetItemsProcessed(st.iterations());
  st.SetLabel(kNames[st.range(0)]);
}

void BM_NearestFoothold(benchmark::State& st) {
  const Terrain& t = terrainFor(kNames[st.range(0)]);
  const auto p = points(t, 4096);
  std::size_t i = 0;
  for (auto _ : st) {
    const Vec3& q = p[i++ & 4095];
    benchmark::DoNotOptimize(t.surface.nearestFoothold(q, 0.3, 0.05));
  }
  st.SetItemsProcessed(st.iterations());
  st.SetLabel(kNames[st.range(0)]);
}

void BM_EdgeDistance(benchmark::State& st) {
  const Terrain& t = terrainFor(kNames[st.range(0)]);
  const auto p = points(t, 4096);
  std::size_t i = 0;
  for (auto _ : st) {
    const Vec3& q = p[i++ & 4095];
    benchmark::DoNotOptimize(t.surface.edgeDistance(q.x(), q.y()));
  }
  st.SetItemsProcessed(st.iterations());
  st.SetLabel(kNames[st.range(0)]);
}

void BM_Generate(benchmark::State& st) {
  const std::string name = kNames[st.range(0)];
  const TerrainSpec spec = loadTerrainSpec(name);
  std::uint32_t trial = 0;
  for (auto _ : st) benchmark::DoNotOptimize(generate(spec, TrialKey{1, name, 0, trial++}));
  st.SetItemsProcessed(st.iterations());
  st.SetLabel(name);
}

}  // namespace

BENCHMARK(BM_HeightAt)->DenseRange(0, 2);
BENCHMARK(BM_RaycastDown)->DenseRange(0, 2);
BENCHMARK(BM_NearestFoothold)->DenseRange(0, 2);
BENCHMARK(BM_EdgeDistance)->DenseRange(0, 2);
BENCHMARK(BM_Generate)->DenseRange(0, 2);

BENCHMARK_MAIN();
