// Terrain files (terrains/<name>.yaml): parsed and validated as loadTerrainSpec does.
#include "fuzz_common.hpp"
#include "gecco/terrain/terrain.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gecco;
  const auto file = fuzz::writeInput("terrain/fuzz.yaml", {reinterpret_cast<const char*>(data), size});
  fuzz::refusalIsFine([&] { (void)terrain::loadTerrainSpec(file.string()); });
  return 0;
}
