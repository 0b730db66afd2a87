#pragma once
// ONNX policies through OpenCV DNN (OpenCV stays inside this module's sources).
//
// Exports seen in practice: IsaacLab's exporter writes a static batch of 1 (input "obs" [1, n],
// output "actions" [1, m], opset 11); a torch.onnx export with dynamic_axes gives [batch, n].
// The graph's declared input shape decides: a symbolic or non-positive first dimension is a dynamic
// batch (one forward per act() call, confirmed at load by a batch-2 probe), anything else is
// evaluated row by row.
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "gecco/policy/policy.hpp"

namespace gecco::policy {

/// What the graph says about itself (from the ONNX protobuf, before OpenCV sees it).
struct OnnxGraphInfo {
  std::string input_name, output_name;
  std::vector<std::string> input_dims, output_dims;  ///< "batch", "1", "48", "?" per dimension
  int input_size = -1;    ///< last input dimension, -1 if the graph does not say
  int output_size = -1;   ///< last output dimension, -1 if the graph does not say
  bool dynamic_batch = false;
  long long opset = 0;
  std::string producer;           ///< ModelProto producer_name ("pytorch", ...), empty if not written
  std::string producer_version;   ///< ModelProto producer_version
  std::vector<std::string> extra_inputs;  ///< further graph inputs (recurrent state: h_in, c_in)
  /// The model's metadata_props (key, value) in file order; parseCheckpointMetadata interprets them.
  std::vector<std::pair<std::string, std::string>> metadata;
};

/// Parses the ONNX file's graph. Throws gecco::Error (naming the file) when it is missing or is not
/// an ONNX model.
OnnxGraphInfo inspectOnnx(const std::filesystem::path& file);

class OnnxPolicy final : public Policy {
 public:
  /// Loads and probes the network: runs a zero observation to learn the output size, and checks
  /// the sizes against `expected_inputs` / `expected_outputs` (skipped when < 0). Throws
  /// gecco::Error with both numbers on a mismatch.
  static std::unique_ptr<OnnxPolicy> load(const std::filesystem::path& file, int expected_inputs,
                                          int expected_outputs, int threads = 1);
  ~OnnxPolicy() override;

  int inputSize() const override { return input_size_; }
  int outputSize() const override { return output_size_; }
  int maxBatch() const override;
  void act(const MatX& obs, MatX& actions) override;
  std::unique_ptr<Policy> clone() const override;
  std::string describe() const override;

  const OnnxGraphInfo& graph() const { return info_; }
  /// True when one forward call evaluates the whole batch.
  bool batched() const { return batched_; }

 private:
  OnnxPolicy();
  struct Net;
  std::filesystem::path file_;
  std::shared_ptr<const std::vector<char>> bytes_;
  OnnxGraphInfo info_;
  int input_size_ = 0, output_size_ = 0;
  bool batched_ = false;
  int threads_ = 1;
  std::unique_ptr<Net> net_;
};

/// A multilayer perceptron to export (weights as in torch.nn.Linear: W is out x in).
struct MlpWeights {
  std::vector<MatX> W;
  std::vector<VecX> b;
  std::string activation = "elu";   ///< "elu", "mish" (Softplus+Tanh+Mul), "relu", "tanh"
};
struct OnnxExportOptions {
  long long opset = 11;
  bool dynamic_batch = true;
  std::string input_name = "obs";
  std::string output_name = "actions";
};
/// Writes an MLP as an ONNX file (Gemm + activation nodes, float32 initializers), as an rsl_rl
/// export would look. Used by benchmarks; throws gecco::Error when the file cannot be written.
void writeMlpOnnx(const MlpWeights& mlp, const std::filesystem::path& file,
                  const OnnxExportOptions& options = {});

}  // namespace gecco::policy
