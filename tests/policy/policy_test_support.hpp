#pragma once
// Shared by the policy tests: a hand-written ANYmal C robot config (so these tests do not depend
// on robot.yaml parsing), an MLP written straight into an onnx::ModelProto, and an Eigen forward
// pass of the same MLP to check OpenCV's output against.
#include <onnx/onnx_pb.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gecco/core/rng.hpp"
#include "gecco/core/types.hpp"
#include "gecco/robot/config.hpp"

namespace gecco::policy::testing {

inline std::filesystem::path outDir() {
  std::filesystem::path d = std::filesystem::path(GECCO_TEST_OUTPUT_DIR) / "policy";
  std::filesystem::create_directories(d);
  return d;
}

inline void useSharedDir() { setenv("GECCO_SHARED_DIR", GECCO_SHARED_DIR, 1); }

inline std::filesystem::path sourceFile(const std::string& rel) {
  return std::filesystem::path(GECCO_SOURCE_DIR) / rel;
}

/// ANYmal C as robot.yaml describes it: IsaacLab joint order, IsaacLab default pose, feet LF LH RF RH.
inline robot::RobotConfig anymalConfig() {
  robot::RobotConfig c;
  c.name = "anymal_c";
  c.base = "base";
  c.joint_order = {"LF_HAA", "LH_HAA", "RF_HAA", "RH_HAA", "LF_HFE", "LH_HFE",
                   "RF_HFE", "RH_HFE", "LF_KFE", "LH_KFE", "RF_KFE", "RH_KFE"};
  c.default_joint_pos.resize(12);
  c.default_joint_pos << 0, 0, 0, 0, 0.4, -0.4, 0.4, -0.4, -0.8, 0.8, -0.8, 0.8;
  for (const char* f : {"LF_FOOT", "LH_FOOT", "RF_FOOT", "RH_FOOT"}) {
    robot::FootConfig fc;
    fc.name = f;
    fc.frame = f;
    fc.offset_F = Vec3(0, 0, 0.0225);
    c.feet.push_back(fc);
  }
  c.termination_bodies = {"base"};
  return c;
}

struct Mlp {
  std::vector<MatX> W;  // out x in
  std::vector<VecX> b;
  bool mish = true;     // else ELU
};

inline Mlp randomMlp(const std::vector<int>& sizes, bool mish, std::uint64_t seed) {
  Rng rng(seed);
  Mlp m;
  m.mish = mish;
  for (std::size_t l = 0; l + 1 < sizes.size(); ++l) {
    const double s = 1.0 / std::sqrt(static_cast<double>(sizes[l]));  // keeps activations O(1)
    MatX W(sizes[l + 1], sizes[l]);
    VecX b(sizes[l + 1]);
    for (Eigen::Index i = 0; i < W.size(); ++i) W.data()[i] = rng.uniform(-s, s);
    for (Eigen::Index i = 0; i < b.size(); ++i) b[i] = rng.uniform(-0.1, 0.1);
    // Round to float so that the file and the Eigen pass use identical weights.
    m.W.push_back(W.cast<float>().cast<double>());
    m.b.push_back(b.cast<float>().cast<double>());
  }
  return m;
}

/// Forward pass in double (the network is evaluated in float32 by OpenCV).
inline VecX forward(const Mlp& m, const VecX& x) {
  VecX h = x;
  for (std::size_t l = 0; l < m.W.size(); ++l) {
    h = m.W[l] * h + m.b[l];
    if (l + 1 < m.W.size()) {
      for (Eigen::Index i = 0; i < h.size(); ++i) {
        const double v = h[i];
        h[i] = m.mish ? v * std::tanh(std::log1p(std::exp(-std::abs(v))) + std::max(v, 0.0))
                      : (v > 0 ? v : std::expm1(v));
      }
    }
  }
  return h;
}

/// Writes `m` as ONNX through libonnx's protobuf classes: Gemm(transB=1) layers, Mish spelled
/// Softplus -> Tanh -> Mul as torch.onnx exports it, ELU as Elu. `batch` <= 0 writes a symbolic
/// (dynamic) batch dimension.
inline void writeOnnx(const Mlp& m, const std::filesystem::path& file, long long opset = 11,
                      long long batch = 0, const std::string& in_name = "obs",
                      const std::string& out_name = "actions") {
  onnx::ModelProto model;
  model.set_ir_version(7);
  model.set_producer_name("gecco-bench tests");
  auto* op = model.add_opset_import();
  op->set_domain("");
  op->set_version(opset);
  onnx::GraphProto* g = model.mutable_graph();
  g->set_name("actor");
  auto io = [&](onnx::ValueInfoProto* v, const std::string& name, long long width) {
    v->set_name(name);
    auto* t = v->mutable_type()->mutable_tensor_type();
    t->set_elem_type(onnx::TensorProto::FLOAT);
    auto* d = t->mutable_shape()->add_dim();
    if (batch > 0) d->set_dim_value(batch);
    else d->set_dim_param("batch");
    t->mutable_shape()->add_dim()->set_dim_value(width);
  };
  io(g->add_input(), in_name, m.W.front().cols());
  io(g->add_output(), out_name, m.W.back().rows());
  auto tensor = [&](const std::string& name, const MatX& a, bool vector) {
    onnx::TensorProto* t = g->add_initializer();
    t->set_name(name);
    t->set_data_type(onnx::TensorProto::FLOAT);
    if (vector) {
      t->add_dims(a.size());
    } else {
      t->add_dims(a.rows());
      t->add_dims(a.cols());
    }
    for (Eigen::Index r = 0; r < a.rows(); ++r)
      for (Eigen::Index c = 0; c < a.cols(); ++c) t->add_float_data(static_cast<float>(a(r, c)));
  };
  auto node = [&](const std::string& type, std::vector<std::string> in, const std::string& out) {
    onnx::NodeProto* n = g->add_node();
    n->set_op_type(type);
    n->set_name(out + "_" + type);
    for (auto& s : in) n->add_input(s);
    n->add_output(out);
    return n;
  };
  std::string x = in_name;
  for (std::size_t l = 0; l < m.W.size(); ++l) {
    const std::string L = std::to_string(l);
    tensor("actor." + L + ".weight", m.W[l], false);
    tensor("actor." + L + ".bias", m.b[l], true);
    const bool last = l + 1 == m.W.size();
    const std::string lin = last ? out_name : "lin" + L;
    onnx::NodeProto* gemm = node("Gemm", {x, "actor." + L + ".weight", "actor." + L + ".bias"}, lin);
    onnx::AttributeProto* a = gemm->add_attribute();
    a->set_name("transB");
    a->set_type(onnx::AttributeProto::INT);
    a->set_i(1);
    if (last) break;
    if (m.mish) {
      node("Softplus", {lin}, "sp" + L);
      node("Tanh", {"sp" + L}, "th" + L);
      node("Mul", {lin, "th" + L}, "act" + L);
    } else {
      onnx::NodeProto* e = node("Elu", {lin}, "act" + L);
      onnx::AttributeProto* al = e->add_attribute();
      al->set_name("alpha");
      al->set_type(onnx::AttributeProto::FLOAT);
      al->set_f(1.0f);
    }
    x = "act" + L;
  }
  std::ofstream out(file, std::ios::binary);
  model.SerializeToOstream(&out);
}

inline void writeText(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
}

}  // namespace gecco::policy::testing
