// Actuator model calls per second (items per second = compute() calls/s; one call = the 12 joints of
// one ANYmal C physics step): ideal PD, DC motor and the ANYdrive LSTM network of the shipped
// IsaacLab policy. The LSTM is evaluated every 5 ms physics step, so its cost per call is compared
// with a Bullet step (perf_sim_step) to see what share of the runner it takes. BM_ActuatorLstm runs
// the kernel this CPU gets (label: avx512, avx2 or sse2), BM_ActuatorLstmAvx2 at most AVX2,
// BM_ActuatorLstmSse2 the one every x86-64 CPU can.
//
// The inputs walk through a fixed table of gait-like joint errors and velocities (not constants), so
// the network's state moves as it does in a trial.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <vector>

#include "gecco/sim/actuator.hpp"

using namespace gecco;
namespace fs = std::filesystem;

namespace {

constexpr int kJoints = 12;
constexpr int kTable = 256;

robot::ActuatorConfig config(const std::string& type) {
  robot::ActuatorConfig c;
  c.type = type;
  c.kp = 80.0;
  c.kd = 2.0;
  c.effort_limit = 80.0;
  c.saturation_effort = 120.0;
  c.velocity_limit = 7.5;
  c.input_scale_pos = 2.0;
  c.input_scale_vel = 0.25;
  c.output_scale = 20.0;
  const char* env = std::getenv("GECCO_SHARED_DIR");  // overrides the build-time ../shared
  c.network = fs::path(env && *env ? env : GECCO_SHARED_DIR) / "actuators/anydrive_v3_lstm/anydrive_v3_lstm.onnx";
  return c;
}

struct Inputs {
  std::vector<VecX> q_des, q, qd;
  Inputs() {
    for (int k = 0; k < kTable; ++k) {
      VecX d(kJoints), p(kJoints), v(kJoints);
      for (int j = 0; j < kJoints; ++j) {
        // A 2 Hz gait sampled at 200 Hz with a phase per joint: errors up to 0.3 rad, up to 6 rad/s.
        const double ph = 2.0 * M_PI * (2.0 * k / 200.0) + 0.5 * j;
        p[j] = 0.4 * std::sin(ph);
        d[j] = p[j] + 0.3 * std::sin(ph + 1.0);
        v[j] = 6.0 * std::cos(ph);
      }
      q_des.push_back(d);
      q.push_back(p);
      qd.push_back(v);
    }
  }
};

/// Items are compute() calls; each iteration calls every actuator of `as` once, in turn (one: a
/// single World; several: a runner thread's batch of Worlds, each with its own clone).
void actuatorCalls(benchmark::State& state, std::vector<std::unique_ptr<sim::Actuator>> as) {
  static const Inputs in;
  VecX tau(kJoints);
  int k = 0;
  for (auto _ : state) {
    for (auto& a : as) {
      a->compute(in.q_des[k], in.q[k], in.qd[k], tau);
      benchmark::DoNotOptimize(tau.data());
      benchmark::ClobberMemory();
    }
    k = (k + 1) % kTable;
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(as.size()));
}
void actuatorCalls(benchmark::State& state, std::unique_ptr<sim::Actuator> a) {
  std::vector<std::unique_ptr<sim::Actuator>> one;
  one.push_back(std::move(a));
  actuatorCalls(state, std::move(one));
}

void BM_ActuatorPd(benchmark::State& s) { actuatorCalls(s, sim::makeActuator(config("pd"), kJoints)); }
void BM_ActuatorDcMotor(benchmark::State& s) { actuatorCalls(s, sim::makeActuator(config("dc_motor"), kJoints)); }
// The kernel the CPU gets (AVX-512 or AVX2 where it has them), then at most AVX2, then the SSE2 one
// every x86-64 CPU can run.
std::unique_ptr<sim::LstmActuator> lstmWith(sim::LstmActuator::Kernel kernel) {
  const auto c = config("lstm");
  return std::make_unique<sim::LstmActuator>(kJoints, sim::loadLstmOnnx(c.network), c.saturation_effort,
                                             c.effort_limit, c.velocity_limit, c.network.string(), kernel);
}
void BM_ActuatorLstm(benchmark::State& s) {
  auto a = sim::makeActuator(config("lstm"), kJoints);
  s.SetLabel(dynamic_cast<sim::LstmActuator&>(*a).kernelName());
  actuatorCalls(s, std::move(a));
}
void BM_ActuatorLstmAvx2(benchmark::State& s) {
  auto a = lstmWith(sim::LstmActuator::Kernel::Avx2);
  s.SetLabel(a->kernelName());
  actuatorCalls(s, std::move(a));
}
void BM_ActuatorLstmSse2(benchmark::State& s) {
  auto a = lstmWith(sim::LstmActuator::Kernel::Sse2);
  s.SetLabel(a->kernelName());
  actuatorCalls(s, std::move(a));
}

// What a runner thread does: a batch of 16 Worlds, each with its own clone, stepped in turn.
void BM_ActuatorLstm16Clones(benchmark::State& state) {
  const auto proto = sim::makeActuator(config("lstm"), kJoints);
  state.SetLabel(dynamic_cast<sim::LstmActuator&>(*proto).kernelName());
  std::vector<std::unique_ptr<sim::Actuator>> clones;
  for (int i = 0; i < 16; ++i) clones.push_back(proto->clone());
  actuatorCalls(state, std::move(clones));
}

}  // namespace

BENCHMARK(BM_ActuatorPd);
BENCHMARK(BM_ActuatorDcMotor);
BENCHMARK(BM_ActuatorLstm);
BENCHMARK(BM_ActuatorLstmAvx2);
BENCHMARK(BM_ActuatorLstmSse2);
BENCHMARK(BM_ActuatorLstm16Clones);
BENCHMARK_MAIN();
