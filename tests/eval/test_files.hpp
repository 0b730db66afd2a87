#pragma once
// Files and shell commands for the eval tests that drive gecco-bench or write suites.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "gecco/core/error.hpp"
#include "gecco/eval/suite.hpp"

namespace gecco::test {

/// Writes `text` to dir/name (creating dir) and returns the path. Through a file of this process
/// and a rename: ctest -j runs tests of one binary at once, and several write the same suite file,
/// so a reader must see the old file or the new one, never one cut short mid-write.
inline std::filesystem::path writeFile(const std::filesystem::path& dir, const std::string& name,
                                       const std::string& text) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path p = dir / name;
  const std::filesystem::path tmp = dir / (name + ".tmp" + std::to_string(::getpid()));
  std::ofstream(tmp) << text;
  std::filesystem::rename(tmp, p);
  return p;
}

inline std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

/// Runs a shell command; its exit code, or 128 + the signal that ended it.
inline int shell(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
}

/// gecco-bench with `args`, its output dropped: its exit code.
inline int runBench(const std::string& args) { return shell(std::string(GECCO_BENCH_EXE) + " " + args + " > /dev/null 2>&1"); }

/// The trial lines of a run folder's trials.jsonl (no header), in file order.
inline std::vector<std::string> trialLines(const std::filesystem::path& dir) {
  std::istringstream in(readFile(dir / "trials.jsonl"));
  std::vector<std::string> out;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line))
    if (!line.empty()) out.push_back(line);
  return out;
}

/// The first 7 lines of a suite: the shipped velocity reference on flat ground, `seeds` x `trials`
/// (an error test's line numbers count from them).
inline std::string velocityRefSuite(const std::string& name, int seeds, int trials) {
  return "name: " + name + "\nseed: 11\nseeds: " + std::to_string(seeds) + "\ntrials: " + std::to_string(trials) +
         "\nterrains: [flat]\npolicies:\n  velocity_ref: " + std::string(GECCO_SOURCE_DIR) + "/policies/velocity_ref.yaml\n";
}

/// The message of the ConfigError that loading the suite `text` (written to dir/name) raises; ""
/// when it loads.
inline std::string suiteLoadError(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  try {
    eval::loadSuite(writeFile(dir, name, text));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace gecco::test
