#include "gecco/sim/actuator.hpp"

#include <onnx/onnx_pb.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <fstream>
#include <map>

#include <fmt/format.h>

#ifdef __SSE__
#include <immintrin.h>
#endif
// GCC on x86: AVX2 and AVX-512F kernels beside the SSE2 one, chosen by the CPU at run time (#pragma
// GCC target, not a build flag: the binary runs on any x86-64 CPU).
#if defined(__GNUC__) && !defined(__clang__) && defined(__SSE__)
#define GECCO_LSTM_HAVE_X86_KERNELS 1
#else
#define GECCO_LSTM_HAVE_X86_KERNELS 0
#endif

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
namespace {

// One limit per joint; a scalar is every joint's (n <= 0 is the constructors' own error).
VecX everyJoint(int n, double effort_limit) { return VecX::Constant(std::max(n, 0), effort_limit); }

// The per-joint limits as a result line shows them: one number when they are all alike, so that a
// robot with one limit keeps the line it always had.
std::string effortText(const VecX& e) {
  if (e.size() == 0 || (e.array() == e[0]).all()) return fmt::format("{}", e.size() ? e[0] : 0.0);
  std::string s = "[";
  for (Eigen::Index i = 0; i < e.size(); ++i) s += fmt::format("{}{}", i ? " " : "", e[i]);
  return s + "]";
}

bool positiveLimits(const VecX& e, int n) { return e.size() == n && (e.array() > 0.0).all(); }

// Alike limits are the scalar form (ActuatorInfo::effort_limits empty), as robot.yaml's parser and
// ImplicitDrive keep them, so that a robot with one limit describes itself as it always did.
void setEffortLimits(ActuatorInfo& a, const VecX& e) {
  if (e.size() == 0) return;
  a.effort_limit = e.maxCoeff();
  if (!(e.array() == e[0]).all()) a.effort_limits = e;
}

// The fields of the models whose law is a PD (the DC motor's before its clip).
ActuatorInfo pdLawInfo(ActuatorKind kind, double kp, double kd, const VecX& effort_limits) {
  ActuatorInfo a;
  a.kind = kind;
  a.kp = kp;
  a.kd = kd;
  setEffortLimits(a, effort_limits);
  return a;
}

}  // namespace

PdActuator::PdActuator(int n, double kp, double kd, double effort_limit)
    : PdActuator(n, kp, kd, everyJoint(n, effort_limit)) {}

PdActuator::PdActuator(int n, double kp, double kd, const VecX& effort_limits)
    : n_(n), kp_(kp), kd_(kd), effort_(effort_limits) {
  if (n <= 0 || kp < 0 || kd < 0 || !positiveLimits(effort_, n))
    throw Error(fmt::format("pd actuator: need joints > 0, kp >= 0, kd >= 0, effort_limit > 0 for each joint "
                            "(got {}, {}, {}, {})", n, kp, kd, effortText(effort_)));
}

void PdActuator::compute(const VecX& q_des, const VecX& q, const VecX& qd, VecX& tau) {
  for (int i = 0; i < n_; ++i)
    tau[i] = std::clamp(kp_ * (q_des[i] - q[i]) - kd_ * qd[i], -effort_[i], effort_[i]);
}

ActuatorInfo PdActuator::info() const { return pdLawInfo(ActuatorKind::Pd, kp_, kd_, effort_); }

// ---------------------------------------------------------------------------------------------
DcMotorActuator::DcMotorActuator(int n, double kp, double kd, double sat, double effort_limit,
                                 double vlim)
    : DcMotorActuator(n, kp, kd, sat, everyJoint(n, effort_limit), vlim) {}

DcMotorActuator::DcMotorActuator(int n, double kp, double kd, double sat, const VecX& effort_limits, double vlim)
    : n_(n), kp_(kp), kd_(kd), sat_(sat), effort_(effort_limits), vlim_(vlim) {
  if (n <= 0 || kp < 0 || kd < 0 || !positiveLimits(effort_, n) || !(sat > 0) || !(vlim > 0))
    throw Error(fmt::format("dc_motor actuator: need joints > 0, kp, kd >= 0 and positive "
                            "saturation_effort, effort_limit (each joint), velocity_limit (got {}, {}, {}, {}, {}, {})",
                            n, kp, kd, sat, effortText(effort_), vlim));
}

void DcMotorActuator::compute(const VecX& q_des, const VecX& q, const VecX& qd, VecX& tau) {
  for (int i = 0; i < n_; ++i)
    tau[i] = dcMotorClip(kp_ * (q_des[i] - q[i]) - kd_ * qd[i], qd[i], sat_, effort_[i], vlim_);
}

ActuatorInfo DcMotorActuator::info() const {
  ActuatorInfo a = pdLawInfo(ActuatorKind::DcMotor, kp_, kd_, effort_);
  a.saturation_effort = sat_;
  a.velocity_limit = vlim_;
  return a;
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

template <typename Layer>
struct KernelArgs {
  const Layer* layers;
  int num_layers, hidden, lanes;
  const float* head_w;
  float *xh, *c, *gates, *out;
};

#define GECCO_LSTM_NS sse2
#define GECCO_LSTM_WIDTH 4
#include "lstm_kernel.inc"
#undef GECCO_LSTM_NS
#undef GECCO_LSTM_WIDTH

#if GECCO_LSTM_HAVE_X86_KERNELS
#pragma GCC push_options
#pragma GCC target("avx2")
#define GECCO_LSTM_NS avx2
#define GECCO_LSTM_WIDTH 8
#include "lstm_kernel.inc"
#undef GECCO_LSTM_NS
#undef GECCO_LSTM_WIDTH
#pragma GCC pop_options

// 12 joints fill three quarters of one 16-float vector, against two 8-float ones with AVX2: half the
// instructions for the same lanes. AVX-512F has fused multiply-adds of its own, which GCC would
// contract a * b + c into (one rounding instead of two): contraction off keeps the bits of the others.
#pragma GCC push_options
#pragma GCC target("avx512f")
#pragma GCC optimize("fp-contract=off")
#define GECCO_LSTM_NS avx512
#define GECCO_LSTM_WIDTH 16
#include "lstm_kernel.inc"
#undef GECCO_LSTM_NS
#undef GECCO_LSTM_WIDTH
#pragma GCC pop_options
#endif

/// Floats per vector of the widest kernel the CPU runs that `kernel` allows.
int kernelWidth(LstmActuator::Kernel kernel) {
#if GECCO_LSTM_HAVE_X86_KERNELS
  static const bool avx2 = __builtin_cpu_supports("avx2");
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  if (kernel == LstmActuator::Kernel::Fastest && avx512) return 16;
  if (kernel != LstmActuator::Kernel::Sse2 && avx2) return 8;
#else
  (void)kernel;
#endif
  return 4;
}

}  // namespace

LstmActuator::LstmActuator(int n, LstmWeights weights, double sat, double effort_limit, double vlim,
                           std::string source, Kernel kernel)
    : LstmActuator(n, std::move(weights), sat, everyJoint(n, effort_limit), vlim, std::move(source), kernel) {}

LstmActuator::LstmActuator(int n, LstmWeights weights, double sat, const VecX& effort_limits, double vlim,
                           std::string source, Kernel kernel)
    : n_(n), w_(std::move(weights)), sat_(sat), effort_(effort_limits), vlim_(vlim), source_(std::move(source)),
      width_(kernelWidth(kernel)) {
  if (n <= 0 || w_.layers.empty() || w_.input != 2)
    throw Error("lstm actuator: need joints > 0 and a network with 2 inputs per joint");
  if (effort_.size() != n) throw Error(fmt::format("lstm actuator: {} effort limits for {} joints", effort_.size(), n));
  const int H = w_.hidden;
  const double sigmoid_scale = -static_cast<double>(kLog2e), tanh_scale = 2.0 * sigmoid_scale;
  auto net = std::make_shared<NetworkF>();
  int row0 = 0;
  for (const auto& L : w_.layers) {
    LayerF f;
    f.row0 = row0;
    const int in = static_cast<int>(L.W.cols());
    f.cols = in + H;
    f.wr.resize(static_cast<std::size_t>(4 * H) * f.cols);
    f.b.resize(static_cast<std::size_t>(4 * H));
    for (int r = 0; r < 4 * H; ++r) {
      // Rows i, o, f feed a sigmoid, rows c a tanh (see cellUpdate); scaled in double, rounded once.
      const double s = r < 3 * H ? sigmoid_scale : tanh_scale;
      float* row = f.wr.data() + static_cast<std::size_t>(r) * f.cols;
      for (int k = 0; k < f.cols; ++k) row[k] = static_cast<float>(s * (k < in ? L.W(r, k) : L.R(r, k - in)));
      f.b[r] = static_cast<float>(s * L.b[r]);
    }
    // The next layer's input is this layer's h: the rows right after this layer's input.
    row0 += static_cast<int>(L.W.cols());
    net->layers.push_back(std::move(f));
  }
  net->head_w.resize(H);
  for (int k = 0; k < H; ++k) net->head_w[k] = static_cast<float>(w_.head_w[k]);
  net_f_ = std::move(net);
  lanes_ = (n + width_ - 1) / width_ * width_;  // joints are padded to whole vectors of the kernel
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

void LstmActuator::compute(const VecX& q_des, const VecX& q, const VecX& qd, VecX& tau) {
  for (int j = 0; j < n_; ++j) {
    const double e = q_des[j] - q[j];
    // A non-finite input would leave arbitrary (finite) state in the bit-level exp; the joint's
    // torque is NaN until reset() instead, as a NaN state would make it.
    if (!std::isfinite(e) || !std::isfinite(qd[j])) poisoned_[j] = 1;
    xh_[j] = static_cast<float>(e * w_.in_scale[0]);
    xh_[lanes_ + j] = static_cast<float>(qd[j] * w_.in_scale[1]);
  }
  const NetworkF& net = *net_f_;
  const KernelArgs<LayerF> args{net.layers.data(), static_cast<int>(net.layers.size()), w_.hidden, lanes_,
                                net.head_w.data(), xh_.data(), c_.data(), gates_.data(), out_.data()};
#if GECCO_LSTM_HAVE_X86_KERNELS
  if (width_ == 16) {
    avx512::run(args);
  } else if (width_ == 8) {
    avx2::run(args);
  } else {
    sse2::run(args);
  }
#else
  sse2::run(args);
#endif
  for (int j = 0; j < n_; ++j) {
    raw_[j] = poisoned_[j] ? std::numeric_limits<double>::quiet_NaN()
                           : (static_cast<double>(out_[j]) + w_.head_b) * w_.out_scale;
    tau[j] = dcMotorClip(raw_[j], qd[j], sat_, effort_[j], vlim_);
  }
}

std::unique_ptr<Actuator> LstmActuator::clone() const {
  auto a = std::make_unique<LstmActuator>(*this);
  a->reset();
  return a;
}

ActuatorInfo LstmActuator::info() const {
  ActuatorInfo a;
  a.kind = ActuatorKind::Lstm;
  a.network = source_;
  a.layers = w_.layers.size();
  a.hidden = w_.hidden;
  a.in_scale = w_.in_scale;
  a.out_scale = w_.out_scale;
  a.saturation_effort = sat_;
  setEffortLimits(a, effort_);
  a.velocity_limit = vlim_;
  return a;
}

// ---------------------------------------------------------------------------------------------
ImplicitPdActuator::ImplicitPdActuator(int num_joints, double kp, double kd, double effort_limit)
    : n_(num_joints), drive_{kp, kd, effort_limit, VecX()} {
  if (num_joints <= 0) throw Error("implicit_pd actuator: needs at least one joint");
  // A zero limit would be a drive that never pushes (MuJoCo's backend leaves it out): refused, as pd does.
  if (!(kp >= 0) || !(kd >= 0) || !(effort_limit > 0))
    throw Error(fmt::format("implicit_pd actuator: need kp >= 0, kd >= 0, effort_limit > 0 (got {}, {}, {})", kp, kd,
                            effort_limit));
}

ImplicitPdActuator::ImplicitPdActuator(int num_joints, double kp, double kd, const VecX& effort_limits)
    : ImplicitPdActuator(num_joints, kp, kd, effort_limits.size() > 0 ? effort_limits.maxCoeff() : 0.0) {
  // As the scalar form: a joint whose limit is 0 would be one the drive never pushes.
  if (!positiveLimits(effort_limits, num_joints))
    throw Error(fmt::format("implicit_pd actuator: {} effort limits for {} joints, each must be > 0 (got {})",
                            effort_limits.size(), num_joints, effortText(effort_limits)));
  // Alike limits stay the scalar drive, which every engine has always been handed.
  if (!(effort_limits.array() == effort_limits[0]).all()) drive_.effort_limits = effort_limits;
}

void ImplicitPdActuator::compute(const VecX&, const VecX&, const VecX&, VecX& tau) {
  // Nothing to compute before the step; World solves the drive (implicitDrive()).
  tau.setZero();
}

ActuatorInfo ImplicitPdActuator::info() const {
  return pdLawInfo(ActuatorKind::ImplicitPd, drive_.kp, drive_.kd,
                   drive_.effort_limits.size() > 0 ? drive_.effort_limits : everyJoint(n_, drive_.effort_limit));
}

// ---------------------------------------------------------------------------------------------
const char* actuatorKindName(ActuatorKind kind) {
  switch (kind) {
    case ActuatorKind::Pd: return "pd";
    case ActuatorKind::DcMotor: return "dc_motor";
    case ActuatorKind::Lstm: return "lstm";
    case ActuatorKind::ImplicitPd: return "implicit_pd";
  }
  return "?";
}

std::string describeActuator(const ActuatorInfo& a, NetworkPath path) {
  const std::string effort = a.effort_limits.size() > 0 ? effortText(a.effort_limits) : fmt::format("{}", a.effort_limit);
  switch (a.kind) {
    case ActuatorKind::Pd:
      return fmt::format("pd kp={} kd={} effort_limit={}", a.kp, a.kd, effort);
    case ActuatorKind::DcMotor:
      return fmt::format("dc_motor kp={} kd={} saturation_effort={} effort_limit={} velocity_limit={}", a.kp, a.kd,
                         a.saturation_effort, effort, a.velocity_limit);
    case ActuatorKind::Lstm:
      return fmt::format("lstm network={} layers={} hidden={} in_scale=({}, {}) out_scale={} "
                         "saturation_effort={} effort_limit={} velocity_limit={}",
                         path == NetworkPath::FileName ? std::filesystem::path(a.network).filename().string() : a.network,
                         a.layers, a.hidden, a.in_scale[0], a.in_scale[1], a.out_scale, a.saturation_effort, effort,
                         a.velocity_limit);
    case ActuatorKind::ImplicitPd:
      return fmt::format("implicit_pd kp={} kd={} effort_limit={} (solved in the physics step)", a.kp, a.kd, effort);
  }
  return actuatorKindName(a.kind);
}

// ---------------------------------------------------------------------------------------------
std::unique_ptr<Actuator> makeActuator(const robot::ActuatorConfig& cfg, int num_joints) {
  if (cfg.effort_limits.size() > 0 && cfg.effort_limits.size() != num_joints)
    throw Error(fmt::format("{} actuator: {} per-joint effort limits for {} joints", cfg.type, cfg.effort_limits.size(),
                            num_joints));
  const VecX effort = cfg.effort_limits.size() > 0 ? cfg.effort_limits : everyJoint(num_joints, cfg.effort_limit);
  if (cfg.type == "pd") return std::make_unique<PdActuator>(num_joints, cfg.kp, cfg.kd, effort);
  if (cfg.type == "dc_motor")
    return std::make_unique<DcMotorActuator>(num_joints, cfg.kp, cfg.kd, cfg.saturation_effort, effort,
                                             cfg.velocity_limit);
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
    return std::make_unique<LstmActuator>(num_joints, std::move(w), cfg.saturation_effort, effort,
                                          cfg.velocity_limit, file.string());
  }
  if (cfg.type == "implicit_pd") return std::make_unique<ImplicitPdActuator>(num_joints, cfg.kp, cfg.kd, effort);
  throw Error(fmt::format("unknown actuator type '{}' (expected pd, dc_motor, lstm or implicit_pd)", cfg.type));
}

}  // namespace gecco::sim
