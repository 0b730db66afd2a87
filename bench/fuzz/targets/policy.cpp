// Policy files: input = policy yaml, NUL, observation layout yaml. The seeds' `layout:` is rewritten
// to `layout.yaml` (bench/fuzz/seed), the file the second part is written to. No checkpoint is
// opened (loadPolicySpec does not; the ONNX reader has its own target).
#include "fuzz_common.hpp"
#include "gecco/policy/policy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gecco;
  auto [policy, layout] = fuzz::splitAtNul(data, size);
  const auto file = fuzz::writeInput("policy/policy.yaml", policy);
  fuzz::writeInput("policy/layout.yaml", layout);
  fuzz::refusalIsFine([&] { (void)policy::loadPolicySpec(file); });
  return 0;
}
