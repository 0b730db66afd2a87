#pragma once
// Files and shell commands for the eval tests that drive gecco-bench or write suites.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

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

/// The message of the gecco::Error `f` throws; "(no error)" when it throws none.
inline std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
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
