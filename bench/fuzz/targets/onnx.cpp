// ONNX checkpoints: what the harness reads before OpenCV DNN sees the bytes (the graph's input and
// output sizes, its further inputs, the metadata_props that fill in joint order, scales and gains).
// OpenCV's own ONNX importer is not fuzzed here: OnnxPolicy::load calls it only after these checks.
#include "fuzz_common.hpp"
#include "gecco/policy/checkpoint_metadata.hpp"
#include "gecco/policy/onnx_policy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gecco;
  const auto file = fuzz::writeInput("onnx/model.onnx", {reinterpret_cast<const char*>(data), size});
  fuzz::refusalIsFine([&] {
    policy::OnnxGraphInfo info = policy::inspectOnnx(file);
    (void)policy::parseCheckpointMetadata(file, info.metadata);
  });
  fuzz::refusalIsFine([&] { (void)policy::readCheckpointMetadata(file); });
  return 0;
}
