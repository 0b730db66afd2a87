// Batched policy inference through the harness's ONNX path (OpenCV DNN, one thread):
// observations per second at batch 1, 64 and 512, for
//   flat48: the real IsaacLab checkpoint, 48 -> [128, 128, 128] ELU -> 12 (../shared)
//   gecco77: a GeCCo-shaped actor, 77 -> [512, 256, 128] Mish -> 12, written at start (random weights)
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include "gecco/core/rng.hpp"
#include "gecco/policy/onnx_policy.hpp"

namespace gp = gecco::policy;
using gecco::MatX;
using gecco::VecX;

namespace {

std::filesystem::path sharedDir() {
  if (const char* s = std::getenv("GECCO_SHARED_DIR"); s && *s) return s;
  return GECCO_SHARED_DIR;
}

std::filesystem::path gecco77File() {
  static const std::filesystem::path file = [] {
    gecco::Rng rng(77);
    gp::MlpWeights w;
    w.activation = "mish";
    const int sizes[] = {77, 512, 256, 128, 12};
    for (int l = 0; l < 4; ++l) {
      const double s = 1.0 / std::sqrt(static_cast<double>(sizes[l]));
      MatX W(sizes[l + 1], sizes[l]);
      VecX b(sizes[l + 1]);
      for (Eigen::Index i = 0; i < W.size(); ++i) W.data()[i] = rng.uniform(-s, s);
      for (Eigen::Index i = 0; i < b.size(); ++i) b[i] = rng.uniform(-0.1, 0.1);
      w.W.push_back(W);
      w.b.push_back(b);
    }
    const auto f = std::filesystem::temp_directory_path() / "gecco_perf_actor77_mish.onnx";
    gp::writeMlpOnnx(w, f);
    return f;
  }();
  return file;
}

void run(benchmark::State& state, const std::filesystem::path& file, int n) {
  std::unique_ptr<gp::OnnxPolicy> p;
  try {
    p = gp::OnnxPolicy::load(file, n, 12, 1);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const int B = static_cast<int>(state.range(0));
  gecco::Rng rng(1);
  MatX obs(B, n), act;
  for (Eigen::Index i = 0; i < obs.size(); ++i) obs.data()[i] = rng.uniform(-1, 1);
  for (auto _ : state) {
    p->act(obs, act);
    benchmark::DoNotOptimize(act.data());
  }
  state.SetItemsProcessed(state.iterations() * B);
  state.counters["batch"] = B;
}

void BM_Flat48Elu(benchmark::State& state) {
  run(state, sharedDir() / "checkpoints/isaaclab_anymal_c_flat/physx_anymal.onnx", 48);
}
void BM_Gecco77Mish(benchmark::State& state) { run(state, gecco77File(), 77); }

BENCHMARK(BM_Flat48Elu)->Arg(1)->Arg(8)->Arg(16)->Arg(64)->Arg(512)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Gecco77Mish)->Arg(1)->Arg(64)->Arg(512)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
