#pragma once
// Shared by the fuzz targets: a scratch folder for the input files (the targets go through the same
// file-based loaders the CLI uses) and the rule of what counts as a finding.
//
// The rule: a parser may refuse input only with gecco::Error (ConfigError included) carrying a
// message. Anything else escaping it (std::out_of_range from a stoi, a bad_alloc, YAML::Exception,
// nlohmann::json::exception) reaches the CLI as a message without file or key, so it is a finding:
// it propagates, libFuzzer reports it as a crash, and the regression runner fails on it.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <utility>

#include "gecco/core/error.hpp"
#include "gecco/core/log.hpp"

namespace gecco::fuzz {

/// /dev/shm (memory, not the shared disk) per process: fuzzers run side by side.
/// Removed at a normal exit (ctest's replays, a fuzz run that ends); bench/fuzz/run removes it
/// after a crash.
inline const std::filesystem::path& scratchDir() {
  struct Scratch {
    std::filesystem::path dir;
    ~Scratch() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  };
  // Built in place from the path (a Scratch is never copied, so no copy removes the folder).
  static const Scratch scratch{[] {
    std::filesystem::path base = std::filesystem::exists("/dev/shm") ? "/dev/shm" : "/tmp";
    auto d = base / ("gecco-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    // Warnings of half-valid inputs would be printed millions of times.
    log::setLevel(log::Level::Quiet);
    return d;
  }()};
  return scratch.dir;
}

/// Writes `bytes` to scratchDir()/name (sub folders created) and returns the path.
inline std::filesystem::path writeInput(const std::string& name, std::string_view bytes) {
  auto p = scratchDir() / name;
  std::filesystem::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", p.c_str());
    std::abort();
  }
  return p;
}

/// Splits an input at its first NUL byte: two files from one input (robot.yaml + URDF, a policy
/// file + its observation layout). Without a NUL the second part is empty.
inline std::pair<std::string_view, std::string_view> splitAtNul(const std::uint8_t* data, std::size_t size) {
  std::string_view all(reinterpret_cast<const char*>(data), size);
  auto nul = all.find('\0');
  if (nul == std::string_view::npos) return {all, {}};
  return {all.substr(0, nul), all.substr(nul + 1)};
}

/// Runs a parse; a gecco::Error with a message is the parser refusing the input, as it should.
template <class F>
void refusalIsFine(F&& parse) {
  try {
    parse();
  } catch (const gecco::Error& e) {
    if (std::string_view(e.what()).empty()) {
      std::fprintf(stderr, "fuzz: gecco::Error without a message\n");
      std::abort();
    }
  }
}

/// A property an accepted input must have (e.g. write -> read gives the same thing back).
inline void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz: property violated: %s\n", what);
    std::abort();
  }
}

}  // namespace gecco::fuzz
