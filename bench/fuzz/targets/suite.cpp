// Suite files (bench/*.yaml): loaded as `gecco-bench run` does, with its digest (which reads every
// file the suite names). Names resolve against the project's terrains/, policies/ and robots/.
#include "fuzz_common.hpp"
#include "gecco/eval/suite.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gecco;
  const auto file = fuzz::writeInput("suite/suite.yaml", {reinterpret_cast<const char*>(data), size});
  fuzz::refusalIsFine([&] {
    eval::Suite s = eval::loadSuite(file);
    (void)s.digest();
  });
  return 0;
}
