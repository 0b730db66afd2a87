// Results files (trials.jsonl): read as `report`, `merge` and `run --resume` read them. An accepted
// file must come back the same after write -> read, and a resumed writer must accept its own header
// and keep every trial the reader found.
#include "fuzz_common.hpp"
#include "gecco/eval/results_file.hpp"
#include "gecco/eval/results_writer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gecco;
  namespace fs = std::filesystem;
  const auto file = fuzz::writeInput("results/run/trials.jsonl", {reinterpret_cast<const char*>(data), size});
  fuzz::refusalIsFine([&] {
    eval::ResultsFile r = eval::readResults(file);
    const fs::path again = fuzz::scratchDir() / "results/again/trials.jsonl";
    fs::create_directories(again.parent_path());
    eval::writeResultsFile(again, r.header, r.trials);
    eval::ResultsFile back = eval::readResults(again);
    fuzz::require(back.trials.size() == r.trials.size(), "results write -> read lost trials");
    for (std::size_t i = 0; i < r.trials.size(); ++i)
      fuzz::require(eval::trialToJson(back.trials[i]) == eval::trialToJson(r.trials[i]),
                    "results write -> read changed a trial");
    fuzz::require(eval::headerToJson(back.header) == eval::headerToJson(r.header),
                  "results write -> read changed the header");
    // Resume on the original bytes: the writer cuts a torn tail and must keep every record.
    {
      eval::ResultsWriter w(file.parent_path(), r.header, /*resume=*/true);
      fuzz::require(w.resumed().size() == r.trials.size(), "resume kept a different number of trials");
    }
  });
  return 0;
}
