// Contact plans (`--plan file`), JSON or YAML by extension (GECCO_FUZZ_PLAN_EXT). An accepted plan
// must survive write -> read -> write unchanged (plan_io.hpp promises bit-for-bit round trips).
#include "fuzz_common.hpp"
#include "gecco/plan/plan_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gecco;
  const auto file =
      fuzz::writeInput(std::string("plan/plan") + GECCO_FUZZ_PLAN_EXT, {reinterpret_cast<const char*>(data), size});
  fuzz::refusalIsFine([&] {
    plan::ContactPlan p = plan::loadPlan(file);
    const std::string json = plan::planToJson(p);
    const std::string yaml = plan::planToYaml(p);
    fuzz::require(plan::planToJson(plan::parsePlan(json, "roundtrip.json")) == json,
                  "plan JSON write -> read -> write differs");
    fuzz::require(plan::planToJson(plan::parsePlan(yaml, "roundtrip.yaml")) == json,
                  "plan YAML write -> read differs from the JSON");
  });
  return 0;
}
