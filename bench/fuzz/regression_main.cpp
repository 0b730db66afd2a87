// Replays a fuzz target's regression inputs without libFuzzer: every file of the folder given on the
// command line goes through LLVMFuzzerTestOneInput once. An input that aborts, or lets anything but
// gecco::Error escape (see fuzz_common.hpp), fails the test naming that input.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <folder of regression inputs>\n", argv[0]);
    return 2;
  }
  namespace fs = std::filesystem;
  std::vector<fs::path> inputs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(argv[1], ec))
    if (e.is_regular_file() && e.path().filename() != "README.md") inputs.push_back(e.path());
  if (ec) {
    std::fprintf(stderr, "%s: %s\n", argv[1], ec.message().c_str());
    return 2;
  }
  // An empty folder would make a test that cannot fail.
  if (inputs.empty()) {
    std::fprintf(stderr, "%s: no regression inputs\n", argv[1]);
    return 2;
  }
  std::sort(inputs.begin(), inputs.end());
  for (const auto& p : inputs) {
    std::ifstream in(p, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::fprintf(stderr, "input %s (%zu bytes)\n", p.filename().c_str(), bytes.size());
    try {
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "FAILED %s: escaped the parser: %s\n", p.c_str(), e.what());
      return 1;
    } catch (...) {
      std::fprintf(stderr, "FAILED %s: a non-std exception escaped the parser\n", p.c_str());
      return 1;
    }
  }
  std::fprintf(stderr, "%zu inputs, all refused cleanly or accepted\n", inputs.size());
  return 0;
}
