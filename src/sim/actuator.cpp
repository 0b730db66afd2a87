#include "gecco/sim/actuator.hpp"

#include <onnx/onnx_pb.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#ifdef __SSE__
#include <xmmintrin.h>
#endif
#include <cstring>
#include <limits>
#include <fstream>
#include <map>

#include <fmt/format.h>

#include "gecco/core/error.hpp"
#include "gecco/core/paths.hpp"

namespace gecco::sim {

double dcMotorClip(double tau, double qd, double sat, double effort_limit, double vlim) {
  // IsaacLab first clips qd to +-vlim (1 + effort_limit/sat); past that speed both bounds are
  // already saturated (upper 0, lower -effort_limit, or mirrored), so the clip changes nothing and
  // is omitted here.
  const double upper = std::clamp(sat * (1.0 - qd / vlim), 0.0, effort_limit);
  const double lower = std::clamp(sat * (-1.0 - qd / vlim), -effort_limit, 0.0);
  return std::clamp(tau, lower, upper);
}

// ---------------------------------------------------------------------------------------------
PdActuator::PdActuator(int n, double kp, double kd, double effort_limit)
    : n_(n), kp_(kp), kd_(kd), effort_limit_(effort_limit) {
  if (n <= 0 || kp < 0 || kd < 0 || !(effort_limit > 0))
    throw Error(fmt::format("pd actuator: need joints > 0, kp >= 0, kd >= 0, effort_limit > 0 "
                            "(got {}, {}, {}, {})", n, kp, kd, effort_limit));
}

void PdActuator::compute(const VecX& q_des, const VecX& q, const VecX& qd, VecX& tau) {
  for (int i = 0; i < n_; ++i)
    tau[i] = std::clamp(kp_ * (q_des[i] - q[i]) - kd_ * qd[i], -effort_limit_, effort_limit_);
}

std::string PdActuator::describe() const {
  return fmt::format("pd kp={} kd={} effort_limit={}", kp_, kd_, effort_limit_);
}

// ---------------------------------------------------------------------------------------------
DcMotorActuator::DcMotorActuator(int n, double kp, double kd, double sat, double effort_limit,
                                 double vlim)
    : n_(n), kp_(kp), kd_(kd), sat_(sat), effort_limit_(effort_limit), vlim_(vlim) {
  if (n <= 0 || kp < 0 || kd < 0 || !(effort_limit > 0) || !(sat > 0) || !(vlim > 0))
    throw Error(fmt::format("dc_motor actuator: need joints > 0, kp, kd >= 0 and positive "
                            "saturation_effort, effort_limit, velocity_limit (got {}, {}, {}, {}, {}, {})",
                            n, kp, kd, sat, effort_limit, vlim));
}

void DcMotorActuator::compute(const VecX& q_des, const VecX& q, const VecX& qd, VecX& tau) {
  for (int i = 0; i < n_; ++i)
    tau[i] = dcMotorClip(kp_ * (q_des[i] - q[i]) - kd_ * qd[i], qd[i], sat_, effort_limit_, vlim_);
}

std::string DcMotorActuator::describe() const {
  return fmt::format("dc_motor kp={} kd={} saturation_effort={} effort_limit={} velocity_limit={}", kp_,
                     kd_, sat_, effort_limit_, vlim_);
}

// ---------------------------------------------------------------------------------------------
namespace {

std::vector<float> tensorFloats(const onnx::TensorProto& t, const std::string& file) {
  if (t.data_type() != onnx::TensorProto::FLOAT)
    throw Error(fmt::format("{}: tensor '{}' is not float32 (data type {})", file, t.name(), t.data_type()));
  std::size_t count = 1;
  for (auto d : t.dims()) count *= static_cast<std::size_t>(d);
  std::vector<float> v(count);
  if (!t.raw_data().empty()) {
    if (t.raw_data().size() != count * sizeof(float))
      throw Error(fmt::format("{}: tensor '{}' has {} bytes for {} floats", file, t.name(),
                              t.raw_data().size(), count));
    std::memcpy(v.data(), t.raw_data().data(), count * sizeof(float));  // ONNX raw data is little endian
  } else {
    if (static_cast<std::size_t>(t.float_data_size()) != count)
      throw Error(fmt::format("{}: tensor '{}' has {} values for {} elements", file, t.name(),
                              t.float_data_size(), count));
    std::copy(t.float_data().begin(), t.float_data().end(), v.begin());
  }
  return v;
}

std::vector<long> dims(const onnx::TensorProto& t) { return {t.dims().begin(), t.dims().end()}; }

}  // namespace

LstmWeights loadLstmOnnx(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot open the actuator network", file));
  onnx::ModelProto model;
  if (!model.ParseFromIstream(&in)) throw Error(fmt::format("{}: not an ONNX model (protobuf parse failed)", file));
  const auto& g = model.graph();
  std::map<std::string, const onnx::TensorProto*> init;
  for (const auto& t : g.initializer()) init[t.name()] = &t;
  auto tensor = [&](const std::string& name) -> const onnx::TensorProto& {
    auto it = init.find(name);
    if (it == init.end())
      throw Error(fmt::format("{}: expected '{}' to be an initializer (constant weights)", file, name));
    return *it->second;
  };
  // The first input of a binary Mul/Add that is a weight, whichever side it is on.
  auto constantOperand = [&](const onnx::NodeProto& n) -> const onnx::TensorProto& {
    for (const auto& s : n.input())
      if (init.count(s)) return *init[s];
    throw Error(fmt::format("{}: node '{}' ({}) has no constant operand", file, n.name(), n.op_type()));
  };

  LstmWeights w;
  bool saw_in_scale = false, saw_head = false, saw_bias = false, saw_out_scale = false;
  for (const auto& n : g.node()) {
    const std::string& op = n.op_type();
    if (op == "LSTM") {
      if (saw_head) throw Error(fmt::format("{}: an LSTM after the output layer is not supported", file));
      int hidden = 0;
      for (const auto& a : n.attribute()) {
        if (a.name() == "hidden_size") hidden = static_cast<int>(a.i());
        else if (a.name() == "direction" && a.s() != "forward")
          throw Error(fmt::format("{}: LSTM '{}' direction '{}' not supported", file, n.name(), a.s()));
        else if (a.name() == "activations" || a.name() == "clip" || a.name() == "input_forget")
          throw Error(fmt::format("{}: LSTM '{}' attribute '{}' not supported", file, n.name(), a.name()));
      }
      if (n.input_size() < 4 || n.input(3).empty())
        throw Error(fmt::format("{}: LSTM '{}' needs a bias input", file, n.name()));
      if (n.input_size() > 7 && !n.input(7).empty())
        throw Error(fmt::format("{}: LSTM '{}' has peepholes, not supported", file, n.name()));
      const auto& W = tensor(n.input(1));
      const auto& R = tensor(n.input(2));
      const auto& B = tensor(n.input(3));
      const auto dW = dims(W), dR = dims(R), dB = dims(B);
      const int in_size = dW.size() == 3 ? static_cast<int>(dW[2]) : -1;
      if (hidden <= 0 || dW.size() != 3 || dW[0] != 1 || dW[1] != 4 * hidden || dR.size() != 3 ||
          dR[0] != 1 || dR[1] != 4 * hidden || dR[2] != hidden || dB.size() != 2 || dB[0] != 1 ||
          dB[1] != 8 * hidden)
        throw Error(fmt::format("{}: LSTM '{}' weight shapes do not match hidden_size {}", file, n.name(), hidden));
      if (w.layers.empty()) {
        w.hidden = hidden;
        w.input = in_size;
      } else if (hidden != w.hidden || in_size != w.hidden) {
        throw Error(fmt::format("{}: stacked LSTM '{}' does not take the previous layer's {} outputs", file,
                                n.name(), w.hidden));
      }
      const auto wv = tensorFloats(W, file), rv = tensorFloats(R, file), bv = tensorFloats(B, file);
      LstmWeights::Layer L;
      L.W.resize(4 * hidden, in_size);
      L.R.resize(4 * hidden, hidden);
      L.b.resize(4 * hidden);
      // ONNX stores W as [num_directions, 4*hidden, input] row-major and B as [Wb | Rb].
      for (int r = 0; r < 4 * hidden; ++r) {
        for (int c = 0; c < in_size; ++c) L.W(r, c) = wv[static_cast<std::size_t>(r) * in_size + c];
        for (int c = 0; c < hidden; ++c) L.R(r, c) = rv[static_cast<std::size_t>(r) * hidden + c];
        L.b[r] = static_cast<double>(bv[r]) + static_cast<double>(bv[4 * hidden + r]);
      }
      w.layers.push_back(std::move(L));
    } else if (op == "Mul") {
      const auto& t = constantOperand(n);
      const auto v = tensorFloats(t, file);
      if (w.layers.empty()) {
        if (v.size() != 2) throw Error(fmt::format("{}: input scale '{}' must have 2 values", file, t.name()));
        w.in_scale = Vec2(v[0], v[1]);
        saw_in_scale = true;
      } else {
        if (v.size() != 1) throw Error(fmt::format("{}: output scale '{}' must be a scalar", file, t.name()));
        w.out_scale = v[0];
        saw_out_scale = true;
      }
    } else if (op == "MatMul" || op == "Gemm") {
      if (op == "Gemm")
        throw Error(fmt::format("{}: output layer as Gemm is not supported (expected MatMul + Add)", file));
      const auto& t = constantOperand(n);
      const auto d = dims(t);
      if (d.size() != 2 || d[0] != w.hidden || d[1] != 1)
        throw Error(fmt::format("{}: output layer '{}' must be {} x 1", file, t.name(), w.hidden));
      const auto v = tensorFloats(t, file);
      w.head_w = Eigen::Map<const Eigen::VectorXf>(v.data(), w.hidden).cast<double>();
      saw_head = true;
    } else if (op == "Add") {
      if (!saw_head) throw Error(fmt::format("{}: Add before the output layer is not supported", file));
      const auto v = tensorFloats(constantOperand(n), file);
      if (v.size() != 1) throw Error(fmt::format("{}: output bias must be a scalar", file));
      w.head_b = v[0];
      saw_bias = true;
    } else if (op != "Transpose" && op != "Squeeze" && op != "Unsqueeze" && op != "Slice" &&
               op != "Concat" && op != "Constant" && op != "Identity") {
      throw Error(fmt::format("{}: operator {} ('{}') is not part of the supported LSTM layout", file, op, n.name()));
    }
  }
  if (w.layers.empty() || !saw_head)
    throw Error(fmt::format("{}: expected LSTM layers followed by a MatMul output layer", file));
  if (w.input != 2) throw Error(fmt::format("{}: the network takes {} inputs per joint, expected 2", file, w.input));
  (void)saw_bias;
  w.has_in_scale = saw_in_scale;
  w.has_out_scale = saw_out_scale;
  return w;
}

namespace {

constexpr float kLog2e = 1.44269504088896340736f;

// Four floats, one SSE2 register (every x86-64 CPU has SSE2; GCC's generic vectors map to NEON or
// to scalar code elsewhere). Written out explicitly rather than left to the auto-vectoriser, which
// gives up on the clamps below. Every lane does exactly the float arithmetic a scalar loop would.
typedef float F4 __attribute__((vector_size(16)));
typedef std::uint32_t U4 __attribute__((vector_size(16)));
constexpr int kPack = 4;
// Joints per kernel call: four vectors, so the accumulators of one gate row stay in registers.
constexpr int kBlock = 16;

inline F4 load4(const float* p) {
  F4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store4(float* p, F4 v) { std::memcpy(p, &v, sizeof v); }
inline F4 splat(float x) { return F4{x, x, x, x}; }
// a < b ? a : b and a > b ? a : b, lane by lane; SSE's minps/maxps are exactly that, but GCC turns
// the vector ternary into four compare-and-blend instructions.
inline F4 vmin(F4 a, F4 b) {
#ifdef __SSE__
  return _mm_min_ps(a, b);
#else
  return a < b ? a : b;
#endif
}
inline F4 vmax(F4 a, F4 b) {
#ifdef __SSE__
  return _mm_max_ps(a, b);
#else
  return a > b ? a : b;
#endif
}

/// 2^z for |z| <= 63, z clamped there (beyond, a gate is 0 or 1 to 1e-19; the clamp keeps 2^n and
/// the product of two 1 + 2^z finite). 2^z = 2^n 2^f with n = round(z), |f| <= 1/2: n goes straight
/// into the exponent bits and 2^f is a degree-6 Chebyshev fit (relative error 2e-9, below float's
/// 6e-8). std::exp has no vector form without -ffast-math.
inline F4 exp2Clamped(F4 z) {
  z = vmax(vmin(z, splat(63.0f)), splat(-63.0f));
  const F4 round = splat(12582912.0f);  // 1.5 * 2^23: z + round rounds z to an integer
  const F4 t = z + round;
  const F4 f = z - (t - round);
  F4 p = splat(1.54614449e-4f);
  p = p * f + 1.34004280e-3f;
  p = p * f + 9.61805694e-3f;
  p = p * f + 5.55032715e-2f;
  p = p * f + 2.40226507e-1f;
  p = p * f + 6.93147182e-1f;
  p = p * f + 1.0f;
  U4 tb, pb;
  std::memcpy(&tb, &t, sizeof tb);
  std::memcpy(&pb, &p, sizeof pb);
  // The low 9 bits of t's pattern are n (two's complement): shifted up they add n to p's exponent.
  pb += tb << 23;
  std::memcpy(&p, &pb, sizeof p);
  return p;
}

/// gates = [W R] [x; h] + b for NP x 4 joints (one row of `gates` per gate, `stride` floats apart);
/// `wr` and `b` hold every weight four times (one vector), so no broadcast is needed in the loop.
template <int NP>
void gateProducts(const float* wr, const float* b, int rows, int cols, const float* xh, int stride,
                  float* gates) {
  for (int g = 0; g < rows; ++g) {
    F4 acc[NP];
    for (int p = 0; p < NP; ++p) acc[p] = load4(b + kPack * g);
    const float* w = wr + static_cast<std::ptrdiff_t>(kPack) * g * cols;
#pragma GCC unroll 16
    for (int k = 0; k < cols; ++k) {
      const F4 wk = load4(w + kPack * k);
      const float* x = xh + static_cast<std::ptrdiff_t>(k) * stride;
      for (int p = 0; p < NP; ++p) acc[p] += wk * load4(x + kPack * p);
    }
    float* out = gates + static_cast<std::ptrdiff_t>(g) * stride;
    for (int p = 0; p < NP; ++p) store4(out + kPack * p, acc[p]);
  }
}

/// c = f c + i g, h = o tanh(c) for NP x 4 joints; gate rows in ONNX's order (i, o, f, c). The
/// gates arrive pre-multiplied (the weights carry the factor) so that with p = 2^z,
/// sigmoid(a) = 1 / (1 + p) for z = -a log2 e and tanh(a) = (1 - p) / (1 + p) for z = -2 a log2 e;
/// products of them share one division. Over every finite float, against sigmoid and tanh in double
/// precision, the error is at most 9.5e-8 and 1.3e-7 (float's own 1 / (1 + std::exp(-a)) and
/// std::tanh: 8.9e-8 and 1.0e-7); tests/sim bounds the torque against a double-precision network.
/// First 2^z of every gate row, then the cell: many independent long dependency chains
/// (polynomial, division) in short loop bodies, which the CPU overlaps.
template <int NP>
void cellUpdate(float* gates, int hidden, int stride, float* c, float* h) {
  for (int r = 0; r < 4 * hidden; ++r) {
    float* g = gates + static_cast<std::ptrdiff_t>(r) * stride;
    for (int p = 0; p < NP; ++p) store4(g + kPack * p, exp2Clamped(load4(g + kPack * p)));
  }
  const F4 tanh_scale = splat(-2.0f * kLog2e);
  for (int k = 0; k < hidden; ++k) {
    const float* gi = gates + static_cast<std::ptrdiff_t>(k) * stride;
    const float* go = gi + static_cast<std::ptrdiff_t>(hidden) * stride;
    const float* gf = go + static_cast<std::ptrdiff_t>(hidden) * stride;
    const float* gc = gf + static_cast<std::ptrdiff_t>(hidden) * stride;
    float* ck = c + static_cast<std::ptrdiff_t>(k) * stride;
    float* hk = h + static_cast<std::ptrdiff_t>(k) * stride;
    for (int p = 0; p < NP; ++p) {
      const int o = kPack * p;
      const F4 pg = load4(gc + o);
      // f c + i g = c / (1 + p_f) + (1 - p_g) / ((1 + p_i) (1 + p_g))
      const F4 cn = load4(ck + o) / (1.0f + load4(gf + o)) + (1.0f - pg) / ((1.0f + load4(gi + o)) * (1.0f + pg));
      store4(ck + o, cn);
      const F4 pc = exp2Clamped(tanh_scale * cn);
      store4(hk + o, (1.0f - pc) / ((1.0f + load4(go + o)) * (1.0f + pc)));  // o tanh(c)
    }
  }
}

}  // namespace

LstmActuator::LstmActuator(int n, LstmWeights weights, double sat, double effort_limit, double vlim,
                           std::string source)
    : n_(n), w_(std::move(weights)), sat_(sat), effort_limit_(effort_limit), vlim_(vlim), source_(std::move(source)) {
  if (n <= 0 || w_.layers.empty() || w_.input != 2)
    throw Error("lstm actuator: need joints > 0 and a network with 2 inputs per joint");
  const int H = w_.hidden;
  const double sigmoid_scale = -static_cast<double>(kLog2e), tanh_scale = 2.0 * sigmoid_scale;
  int row0 = 0;
  for (const auto& L : w_.layers) {
    LayerF f;
    f.row0 = row0;
    const int in = static_cast<int>(L.W.cols());
    f.cols = in + H;
    f.wr.resize(static_cast<std::size_t>(kPack) * 4 * H * f.cols);
    f.b.resize(static_cast<std::size_t>(kPack) * 4 * H);
    for (int r = 0; r < 4 * H; ++r) {
      // Rows i, o, f feed a sigmoid, rows c a tanh (see cellUpdate); scaled in double, rounded once.
      const double s = r < 3 * H ? sigmoid_scale : tanh_scale;
      float* row = f.wr.data() + static_cast<std::size_t>(kPack) * r * f.cols;
      for (int k = 0; k < f.cols; ++k) {
        const float v = static_cast<float>(s * (k < in ? L.W(r, k) : L.R(r, k - in)));
        std::fill_n(row + kPack * k, kPack, v);
      }
      std::fill_n(f.b.data() + kPack * r, kPack, static_cast<float>(s * L.b[r]));
    }
    // The next layer's input is this layer's h: the rows right after this layer's input.
    row0 += static_cast<int>(L.W.cols());
    layers_f_.push_back(std::move(f));
  }
  head_w_f_.resize(H);
  for (int k = 0; k < H; ++k) head_w_f_[k] = static_cast<float>(w_.head_w[k]);
  lanes_ = (n + kPack - 1) / kPack * kPack;
  const std::size_t P = static_cast<std::size_t>(lanes_), L = w_.layers.size();
  xh_.assign((2 + L * H) * P, 0.0f);
  c_.assign(L * H * P, 0.0f);
  gates_.assign(4 * H * P, 0.0f);
  out_.assign(P, 0.0f);
  poisoned_.assign(n, 0);
  raw_.setZero(n);
}

void LstmActuator::reset() {
  std::fill(xh_.begin(), xh_.end(), 0.0f);
  std::fill(c_.begin(), c_.end(), 0.0f);
  std::fill(poisoned_.begin(), poisoned_.end(), 0);
}

template <int NP>
void LstmActuator::runBlock(int off) {
  const int H = w_.hidden, P = lanes_;
  for (std::size_t l = 0; l < layers_f_.size(); ++l) {
    const auto& L = layers_f_[l];
    gateProducts<NP>(L.wr.data(), L.b.data(), 4 * H, L.cols, xh_.data() + static_cast<std::size_t>(L.row0) * P + off,
                     P, gates_.data() + off);
    cellUpdate<NP>(gates_.data() + off, H, P, c_.data() + l * H * P + off,
                   xh_.data() + static_cast<std::size_t>(L.row0 + L.cols - H) * P + off);
  }
  const float* h = xh_.data() + (xh_.size() - static_cast<std::size_t>(H) * P) + off;
  F4 acc[NP] = {};
  for (int k = 0; k < H; ++k)
    for (int p = 0; p < NP; ++p) acc[p] += head_w_f_[k] * load4(h + static_cast<std::size_t>(k) * P + kPack * p);
  for (int p = 0; p < NP; ++p) store4(out_.data() + off + kPack * p, acc[p]);
}

void LstmActuator::compute(const VecX& q_des, const VecX& q, const VecX& qd, VecX& tau) {
  for (int j = 0; j < n_; ++j) {
    const double e = q_des[j] - q[j];
    // A non-finite input would leave arbitrary (finite) state in the bit-level exp; the joint's
    // torque is NaN until reset() instead, as a NaN state would make it.
    if (!std::isfinite(e) || !std::isfinite(qd[j])) poisoned_[j] = 1;
    xh_[j] = static_cast<float>(e * w_.in_scale[0]);
    xh_[lanes_ + j] = static_cast<float>(qd[j] * w_.in_scale[1]);
  }
  for (int off = 0; off < lanes_; off += kBlock) {
    switch (std::min(kBlock, lanes_ - off) / kPack) {
      case 1: runBlock<1>(off); break;
      case 2: runBlock<2>(off); break;
      case 3: runBlock<3>(off); break;
      default: runBlock<4>(off); break;
    }
  }
  for (int j = 0; j < n_; ++j) {
    raw_[j] = poisoned_[j] ? std::numeric_limits<double>::quiet_NaN()
                           : (static_cast<double>(out_[j]) + w_.head_b) * w_.out_scale;
    tau[j] = dcMotorClip(raw_[j], qd[j], sat_, effort_limit_, vlim_);
  }
}

std::unique_ptr<Actuator> LstmActuator::clone() const {
  auto a = std::make_unique<LstmActuator>(*this);
  a->reset();
  return a;
}

std::string LstmActuator::describe() const {
  return fmt::format("lstm network={} layers={} hidden={} in_scale=({}, {}) out_scale={} "
                     "saturation_effort={} effort_limit={} velocity_limit={}",
                     source_, w_.layers.size(), w_.hidden, w_.in_scale[0], w_.in_scale[1], w_.out_scale,
                     sat_, effort_limit_, vlim_);
}

// ---------------------------------------------------------------------------------------------
std::unique_ptr<Actuator> makeActuator(const robot::ActuatorConfig& cfg, int num_joints) {
  if (cfg.type == "pd") return std::make_unique<PdActuator>(num_joints, cfg.kp, cfg.kd, cfg.effort_limit);
  if (cfg.type == "dc_motor")
    return std::make_unique<DcMotorActuator>(num_joints, cfg.kp, cfg.kd, cfg.saturation_effort,
                                             cfg.effort_limit, cfg.velocity_limit);
  if (cfg.type == "lstm") {
    if (cfg.network.empty()) throw Error("lstm actuator: no network file given (actuator.network)");
    const auto file = findProjectFile(cfg.network);
    LstmWeights w = loadLstmOnnx(file);
    // The scales are baked into the exported graph; a robot.yaml that says otherwise describes a
    // different network, and silently using either value would hide that.
    auto differs = [](double a, double b) { return std::abs(a - b) > 1e-6 * std::max(1.0, std::abs(b)); };
    if (!w.has_in_scale) w.in_scale = Vec2(cfg.input_scale_pos, cfg.input_scale_vel);
    if (!w.has_out_scale) w.out_scale = cfg.output_scale;
    if (differs(w.in_scale[0], cfg.input_scale_pos) || differs(w.in_scale[1], cfg.input_scale_vel) ||
        differs(w.out_scale, cfg.output_scale))
      throw Error(fmt::format("{}: the network's scales (in {}, {}; out {}) differ from the actuator config "
                              "(input_scale_pos {}, input_scale_vel {}, output_scale {})",
                              file.string(), w.in_scale[0], w.in_scale[1], w.out_scale, cfg.input_scale_pos,
                              cfg.input_scale_vel, cfg.output_scale));
    return std::make_unique<LstmActuator>(num_joints, std::move(w), cfg.saturation_effort, cfg.effort_limit,
                                          cfg.velocity_limit, file.string());
  }
  throw Error(fmt::format("unknown actuator type '{}' (expected pd, dc_motor or lstm)", cfg.type));
}

}  // namespace gecco::sim
