// summary.json (what `gate`, `compare` and `report` read as a reference). An accepted summary must
// survive write -> read unchanged: the gate pairs trials through trial_keys and success_bits, so a
// reader that drops or reorders a key would silently change a verdict.
#include "fuzz_common.hpp"
#include "gecco/report/summary.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gecco;
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::refusalIsFine([&] {
    const report::Summary s = report::parseSummaryJson(text, "summary.json");
    const std::string once = report::summaryToJson(s);
    const report::Summary back = report::parseSummaryJson(once, "summary.json (written again)");
    fuzz::require(back.cells.size() == s.cells.size(), "summary write -> read lost cells");
    for (std::size_t i = 0; i < s.cells.size(); ++i)
      fuzz::require(back.cells[i].trials == s.cells[i].trials, "summary write -> read changed a cell's trials");
    fuzz::require(report::summaryToJson(back) == once, "summary write -> read changed the summary");
  });
  return 0;
}
