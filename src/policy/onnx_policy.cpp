#include "gecco/policy/onnx_policy.hpp"

#include <onnx/onnx_pb.h>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <set>
#include <sstream>

#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"
#include "gecco/core/log.hpp"

namespace gecco::policy {

namespace {

/// A checkpoint larger than this is refused before it is read. Its bytes are held once (shared by
/// every environment's clone), parsed once into protobuf's tree and once into OpenCV's net: about
/// three copies, 0.75 GB at the limit. Locomotion policies are 0.1-10 MB (the shared ones 164 kB).
constexpr std::uintmax_t kMaxCheckpointBytes = 256u << 20;

std::shared_ptr<const std::vector<char>> readBytes(const std::filesystem::path& file) {
  if (!pathExists(file)) throw Error(file.string() + ": checkpoint not found");
  if (isDirectory(file))
    throw Error(file.string() + ": is a directory, not an ONNX checkpoint");
  if (const std::uintmax_t size = fileSize(file); size > kMaxCheckpointBytes)
    throw Error(file.string() + ": the checkpoint is " + std::to_string(size) + " bytes, more than the " +
                std::to_string(kMaxCheckpointBytes >> 20) + " MiB an ONNX policy may have (kMaxCheckpointBytes)");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string() + ": cannot open the checkpoint for reading");
  auto bytes = std::make_shared<std::vector<char>>((std::istreambuf_iterator<char>(in)),
                                                   std::istreambuf_iterator<char>());
  return bytes;
}

std::vector<std::string> dimsOf(const onnx::ValueInfoProto& v) {
  std::vector<std::string> out;
  if (!v.has_type() || !v.type().has_tensor_type() || !v.type().tensor_type().has_shape()) return out;
  for (const auto& d : v.type().tensor_type().shape().dim()) {
    if (d.has_dim_value()) out.push_back(std::to_string(d.dim_value()));
    else if (d.has_dim_param() && !d.dim_param().empty()) out.push_back(d.dim_param());
    else out.push_back("?");
  }
  return out;
}

bool allDigits(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

/// The last dimension as a size, -1 when it is symbolic. dim_value is an int64 and dim_param free
/// text, so a digit string need not fit an int: such a graph is refused here, by name, rather than
/// letting std::stoi's out_of_range reach the user without the file.
int lastDim(const std::vector<std::string>& dims, const std::filesystem::path& file, const char* what,
            const std::string& name) {
  if (dims.empty() || !allDigits(dims.back())) return -1;
  const std::string& s = dims.back();
  int v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    throw Error(file.string() + ": the ONNX graph's " + what + " '" + name + "' declares " + s +
                " values, more than any observation or action vector can have");
  return v;
}

OnnxGraphInfo inspectBytes(const std::vector<char>& bytes, const std::filesystem::path& file) {
  onnx::ModelProto model;
  if (bytes.empty() || !model.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())) ||
      !model.has_graph() || model.graph().node_size() == 0)
    throw Error(file.string() + ": not an ONNX model (the file does not parse as an ONNX ModelProto "
                                "with a graph)");
  const auto& g = model.graph();
  std::set<std::string> inits;
  for (const auto& t : g.initializer()) inits.insert(t.name());
  OnnxGraphInfo info;
  info.producer = model.producer_name();
  info.producer_version = model.producer_version();
  for (const auto& kv : model.metadata_props()) info.metadata.emplace_back(kv.key(), kv.value());
  for (const auto& op : model.opset_import())
    if (op.domain().empty() || op.domain() == "ai.onnx") info.opset = op.version();
  bool first = true;
  for (const auto& in : g.input()) {
    if (inits.count(in.name())) continue;
    if (first) {
      info.input_name = in.name();
      info.input_dims = dimsOf(in);
      first = false;
    } else {
      info.extra_inputs.push_back(in.name());
    }
  }
  if (first) throw Error(file.string() + ": the ONNX graph has no input");
  if (g.output_size() == 0) throw Error(file.string() + ": the ONNX graph has no output");
  info.output_name = g.output(0).name();
  info.output_dims = dimsOf(g.output(0));
  info.input_size = lastDim(info.input_dims, file, "input", info.input_name);
  info.output_size = lastDim(info.output_dims, file, "output", info.output_name);
  if (!info.input_dims.empty()) {
    // A fixed batch is a positive number; digits beyond int64 are a (huge) fixed batch too.
    const std::string& b = info.input_dims.front();
    info.dynamic_batch = !(allDigits(b) && b.find_first_not_of('0') != std::string::npos);
  }
  return info;
}

std::string joinDims(const std::vector<std::string>& d) {
  std::string s = "[";
  for (std::size_t i = 0; i < d.size(); ++i) s += (i ? ", " : "") + d[i];
  return s + "]";
}

}  // namespace

OnnxGraphInfo inspectOnnx(const std::filesystem::path& file) {
  return inspectBytes(*readBytes(file), file);
}

struct OnnxPolicy::Net {
  cv::dnn::Net net;
  cv::Mat in;   // float32, rows x n
  cv::Mat out;
};

namespace {

cv::dnn::Net makeNet(const std::vector<char>& bytes, const std::filesystem::path& file) {
  cv::dnn::Net net;
  try {
    net = cv::dnn::readNetFromONNX(bytes.data(), bytes.size());
  } catch (const cv::Exception& e) {
    throw Error(file.string() + ": OpenCV DNN cannot load this ONNX model: " + e.what());
  }
  if (net.empty()) throw Error(file.string() + ": OpenCV DNN returned an empty network");
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  return net;
}

cv::Mat forward(cv::dnn::Net& net, const cv::Mat& in, const OnnxGraphInfo& info) {
  net.setInput(in, info.input_name);
  return net.forward(info.output_name);
}

}  // namespace

OnnxPolicy::OnnxPolicy() = default;
OnnxPolicy::~OnnxPolicy() = default;

std::unique_ptr<OnnxPolicy> OnnxPolicy::load(const std::filesystem::path& file, int expected_inputs,
                                             int expected_outputs, int threads) {
  std::unique_ptr<OnnxPolicy> p(new OnnxPolicy());
  p->file_ = file;
  p->bytes_ = readBytes(file);
  p->info_ = inspectBytes(*p->bytes_, file);
  p->threads_ = std::max(1, threads);
  if (!p->info_.extra_inputs.empty()) {
    std::string names;
    for (const auto& n : p->info_.extra_inputs) names += (names.empty() ? "" : ", ") + n;
    throw Error(file.string() + ": the ONNX graph has further inputs (" + names +
                "): recurrent ONNX policies are not supported yet");
  }
  // OpenCV's thread pool is process-wide; the runner parallelises over worker threads instead.
  cv::setNumThreads(p->threads_);

  const int n_graph = p->info_.input_size;
  if (n_graph > 0 && expected_inputs >= 0 && n_graph != expected_inputs)
    throw Error(file.string() + ": the network takes " + std::to_string(n_graph) +
                " observation values (input '" + p->info_.input_name + "' " +
                joinDims(p->info_.input_dims) + ") but the observation layout has " +
                std::to_string(expected_inputs));
  const int n = n_graph > 0 ? n_graph : expected_inputs;
  if (n <= 0)
    throw Error(file.string() + ": the graph does not declare its input size and no layout gives it");
  p->input_size_ = n;

  p->net_ = std::make_unique<Net>();
  p->net_->net = makeNet(*p->bytes_, file);
  cv::Mat zero = cv::Mat::zeros(1, n, CV_32F);
  cv::Mat out;
  try {
    out = forward(p->net_->net, zero, p->info_).clone();
  } catch (const cv::Exception& e) {
    throw Error(file.string() + ": running a zero observation of " + std::to_string(n) +
                " values through the network failed (OpenCV: " + e.what() +
                "); is the layout the one this network was trained with?");
  }
  const int m = static_cast<int>(out.total());
  if (p->info_.output_size > 0 && p->info_.output_size != m)
    log::warn("{}: the graph declares {} outputs but returns {}", file.string(),
              p->info_.output_size, m);
  if (expected_outputs >= 0 && m != expected_outputs)
    throw Error(file.string() + ": the network returns " + std::to_string(m) +
                " action values but the action map has " + std::to_string(expected_outputs) +
                " joints");
  p->output_size_ = m;

  // A declared dynamic batch is trusted only if a 2-row batch reproduces two single-row calls
  // bit for bit: a Reshape to [1, -1] inside an export would mix rows silently, and results must
  // not depend on how the runner batches environments (DESIGN: determinism).
  p->batched_ = false;
  if (p->info_.dynamic_batch) {
    try {
      cv::Mat two(2, n, CV_32F);
      for (int j = 0; j < n; ++j) {
        two.at<float>(0, j) = 0.0f;
        two.at<float>(1, j) = 0.1f * static_cast<float>((j % 7) - 3);
      }
      cv::Mat b = forward(p->net_->net, two, p->info_).clone();
      cv::Mat r1 = forward(p->net_->net, two.row(1).clone(), p->info_).clone();
      bool same = b.total() == static_cast<std::size_t>(2 * m);
      for (int j = 0; same && j < m; ++j) {
        same = b.ptr<float>()[j] == out.ptr<float>()[j] && b.ptr<float>()[m + j] == r1.ptr<float>()[j];
      }
      p->batched_ = same;
      if (!same) log::warn("{}: a batch of 2 is not bit-identical to two single rows; evaluating row by row",
                  file.string());
    } catch (const cv::Exception&) {
      log::warn("{}: the network declares a dynamic batch but fails on one; evaluating row by row",
                file.string());
    }
  }
  return p;
}

int OnnxPolicy::maxBatch() const { return batched_ ? 1 << 20 : 1; }

void OnnxPolicy::act(const MatX& obs, MatX& actions) {
  const auto B = static_cast<int>(obs.rows());
  if (obs.cols() != input_size_)
    throw Error(file_.string() + ": act() given " + std::to_string(obs.cols()) +
                " observation values per row, the network takes " + std::to_string(input_size_));
  actions.resize(B, output_size_);
  if (B == 0) return;
  Net& N = *net_;
  const int rows_per_call = batched_ ? B : 1;
  if (N.in.rows != rows_per_call || N.in.cols != input_size_) N.in.create(rows_per_call, input_size_, CV_32F);
  for (int r0 = 0; r0 < B; r0 += rows_per_call) {
    for (int r = 0; r < rows_per_call; ++r) {
      float* dst = N.in.ptr<float>(r);
      for (int j = 0; j < input_size_; ++j) dst[j] = static_cast<float>(obs(r0 + r, j));
    }
    N.net.setInput(N.in, info_.input_name);
    N.net.forward(N.out, info_.output_name);
    const float* src = N.out.ptr<float>();
    for (int r = 0; r < rows_per_call; ++r)
      for (int j = 0; j < output_size_; ++j)
        actions(r0 + r, j) = static_cast<double>(src[r * output_size_ + j]);
  }
}

std::unique_ptr<Policy> OnnxPolicy::clone() const {
  std::unique_ptr<OnnxPolicy> p(new OnnxPolicy());
  p->file_ = file_;
  p->bytes_ = bytes_;
  p->info_ = info_;
  p->input_size_ = input_size_;
  p->output_size_ = output_size_;
  p->batched_ = batched_;
  p->threads_ = threads_;
  p->net_ = std::make_unique<Net>();
  p->net_->net = makeNet(*bytes_, file_);
  return p;
}

std::string OnnxPolicy::describe() const {
  std::ostringstream s;
  s << "onnx " << file_.string() << ": input '" << info_.input_name << "' "
    << joinDims(info_.input_dims) << " -> output '" << info_.output_name << "' "
    << joinDims(info_.output_dims) << ", opset " << info_.opset << ", "
    << (batched_ ? "dynamic batch (one call per batch)" : "static batch of 1 (one call per row)")
    << ", checked sizes " << input_size_ << " -> " << output_size_;
  return s.str();
}

void writeMlpOnnx(const MlpWeights& mlp, const std::filesystem::path& file,
                  const OnnxExportOptions& options) {
  if (mlp.W.empty() || mlp.W.size() != mlp.b.size()) throw Error("writeMlpOnnx: bad layer list");
  onnx::ModelProto model;
  model.set_ir_version(options.opset >= 16 ? 8 : 7);
  model.set_producer_name("gecco-bench");
  auto* op = model.add_opset_import();
  op->set_domain("");
  op->set_version(options.opset);
  auto* g = model.mutable_graph();
  g->set_name("mlp");
  auto addValue = [&](onnx::ValueInfoProto* v, const std::string& name, long long width) {
    v->set_name(name);
    auto* tt = v->mutable_type()->mutable_tensor_type();
    tt->set_elem_type(onnx::TensorProto::FLOAT);
    auto* d0 = tt->mutable_shape()->add_dim();
    if (options.dynamic_batch) d0->set_dim_param("batch");
    else d0->set_dim_value(1);
    tt->mutable_shape()->add_dim()->set_dim_value(width);
  };
  addValue(g->add_input(), options.input_name, mlp.W.front().cols());
  addValue(g->add_output(), options.output_name, mlp.W.back().rows());
  std::string x = options.input_name;
  for (std::size_t l = 0; l < mlp.W.size(); ++l) {
    const MatX& W = mlp.W[l];
    const VecX& b = mlp.b[l];
    if (b.size() != W.rows() || (l > 0 && W.cols() != mlp.W[l - 1].rows()))
      throw Error("writeMlpOnnx: layer " + std::to_string(l) + " has inconsistent sizes");
    const std::string wn = "W" + std::to_string(l), bn = "b" + std::to_string(l);
    auto* wt = g->add_initializer();
    wt->set_name(wn);
    wt->set_data_type(onnx::TensorProto::FLOAT);
    wt->add_dims(W.rows());
    wt->add_dims(W.cols());
    for (Eigen::Index r = 0; r < W.rows(); ++r)
      for (Eigen::Index c = 0; c < W.cols(); ++c) wt->add_float_data(static_cast<float>(W(r, c)));
    auto* bt = g->add_initializer();
    bt->set_name(bn);
    bt->set_data_type(onnx::TensorProto::FLOAT);
    bt->add_dims(b.size());
    for (Eigen::Index r = 0; r < b.size(); ++r) bt->add_float_data(static_cast<float>(b[r]));
    const bool last = l + 1 == mlp.W.size();
    const std::string y = last ? options.output_name : "h" + std::to_string(l);
    auto* gemm = g->add_node();
    gemm->set_op_type("Gemm");
    gemm->set_name("gemm" + std::to_string(l));
    gemm->add_input(x);
    gemm->add_input(wn);
    gemm->add_input(bn);
    const std::string pre = last ? y : y + "_pre";
    gemm->add_output(pre);
    auto* tb = gemm->add_attribute();
    tb->set_name("transB");
    tb->set_type(onnx::AttributeProto::INT);
    tb->set_i(1);
    if (!last) {
      auto node = [&](const char* type, const std::vector<std::string>& ins, const std::string& out) {
        auto* n = g->add_node();
        n->set_op_type(type);
        n->set_name(out);
        for (const auto& i : ins) n->add_input(i);
        n->add_output(out);
        return n;
      };
      if (mlp.activation == "elu") {
        auto* n = node("Elu", {pre}, y);
        auto* a = n->add_attribute();
        a->set_name("alpha");
        a->set_type(onnx::AttributeProto::FLOAT);
        a->set_f(1.0f);
      } else if (mlp.activation == "mish") {
        node("Softplus", {pre}, y + "_sp");
        node("Tanh", {y + "_sp"}, y + "_th");
        node("Mul", {pre, y + "_th"}, y);
      } else if (mlp.activation == "relu") {
        node("Relu", {pre}, y);
      } else if (mlp.activation == "tanh") {
        node("Tanh", {pre}, y);
      } else {
        throw Error("writeMlpOnnx: unknown activation '" + mlp.activation + "'");
      }
    }
    x = y;
  }
  std::ofstream out(file, std::ios::binary);
  if (!out || !model.SerializeToOstream(&out))
    throw Error(file.string() + ": cannot write the ONNX model");
}

}  // namespace gecco::policy
