// Rendering speed: frames per second of `trace --video` at 640 x 360 (items per second), drawing
// alone (Mesa's llvmpipe through OSMesa, the overlay, the 2 x supersampling shrink) and drawing plus
// H.264 encoding by ffmpeg of a whole 30 s trial at 30 fps (the issue asks for well under a minute).
// The trial: the velocity reference walking IsaacLab's rough heightfield for 30 s (success disabled),
// recorded once; only the drawing is timed.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "gecco/eval/episode.hpp"
#include "gecco/eval/suite.hpp"
#include "gecco/eval/trace.hpp"
#include "gecco/render/scene.hpp"
#include "gecco/render/video.hpp"

using namespace gecco;
namespace fs = std::filesystem;

namespace {

struct Recorded {
  eval::Suite suite;
  std::unique_ptr<eval::SuiteEnvironmentFactory> factory;
  eval::TrialSpec spec;
  eval::TrialTrace trace;
  terrain::Terrain terrain;
};

const Recorded& recorded(const std::string& terrain) {
  static std::map<std::string, std::unique_ptr<Recorded>> cache;
  auto& r = cache[terrain];
  if (r) return *r;
  r = std::make_unique<Recorded>();
  const fs::path dir = fs::temp_directory_path() / "gecco_perf_render";
  fs::create_directories(dir);
  const fs::path p = dir / ("suite_" + terrain + ".yaml");
  std::ofstream(p) << "name: perf_render\nseed: 3\nseeds: 1\ntrials: 1\nrobot: " << GECCO_SOURCE_DIR
                   << "/robots/anymal_c/robot.yaml\nterrains: [" << terrain << "]\npolicies:\n  velocity: "
                   << GECCO_SOURCE_DIR << "/policies/velocity_ref.yaml\n"
                   << "time_limit: 30.0\nsuccess_distance: 1000\nstall_time: 100\n";
  r->suite = eval::loadSuite(p);
  r->factory = std::make_unique<eval::SuiteEnvironmentFactory>(r->suite);
  r->spec = eval::findTrial(r->suite, terrain, "velocity", 0, 0);
  r->trace = eval::traceTrial(*r->factory, r->spec);
  r->terrain = terrain::generate(r->factory->terrainSpec(r->spec.terrain_index), r->spec.key);
  return *r;
}

void BM_RenderFrame(benchmark::State& state, const std::string& terrain, render::Camera camera) {
  const Recorded& rec = recorded(terrain);
  render::RenderOptions o;  // 640 x 360, 30 fps
  o.camera = camera;
  o.supersample = static_cast<int>(state.range(0));
  render::SceneRenderer r(rec.factory->policyRobot(rec.spec.policy_index), rec.terrain, o);
  const int n = render::frameCount(rec.trace, o);
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(r.renderFrame(rec.trace, i).pixels.data());
    i = (i + 1) % n;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["trial_seconds"] = rec.trace.result.time;
}

void BM_RenderVideo30s(benchmark::State& state) {
  const Recorded& rec = recorded("rough");
  render::RenderOptions o;
  render::SceneRenderer r(rec.factory->policyRobot(rec.spec.policy_index), rec.terrain, o);
  const fs::path mp4 = fs::temp_directory_path() / "gecco_perf_render" / "rough_30s.mp4";
  int frames = 0;
  for (auto _ : state) frames += render::writeVideo(r, rec.trace, mp4).frames;
  state.SetItemsProcessed(frames);
  state.counters["frames_per_video"] = render::frameCount(rec.trace, o);
  state.counters["trial_seconds"] = rec.trace.result.time;
  state.counters["mp4_kB"] = fs::file_size(mp4) / 1000.0;
}

}  // namespace

BENCHMARK_CAPTURE(BM_RenderFrame, rough_side, std::string("rough"), render::Camera::Side)
    ->Arg(1)->Arg(2)->ArgName("supersample")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_RenderFrame, rough_follow, std::string("rough"), render::Camera::Follow)
    ->Arg(2)->ArgName("supersample")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_RenderFrame, stairs_up_side, std::string("stairs_up"), render::Camera::Side)
    ->Arg(2)->ArgName("supersample")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderVideo30s)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

BENCHMARK_MAIN();
