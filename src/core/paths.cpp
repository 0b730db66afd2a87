#include "gecco/core/paths.hpp"

#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>

#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"
#include "gecco/core/log.hpp"

#ifndef GECCO_SOURCE_DIR
#define GECCO_SOURCE_DIR "."
#endif
// The installed data folder relative to the installed binary's folder (GNUInstallDirs: "../share/gecco-bench").
#ifndef GECCO_INSTALL_DATA_REL
#define GECCO_INSTALL_DATA_REL "../share/gecco-bench"
#endif

namespace gecco {

extern const char* const kGitRevision;  // build/generated/gecco_revision.cpp

const std::string& gitRevision() {
  static const std::string rev = kGitRevision;
  return rev;
}

namespace {

// `cmake --install` writes kInstallMarker into the data folder: a binary beside such a folder is an
// installed one, and never reads the checkout it was built from (which the installing machine may not
// have, and which may have moved on since). A build-tree binary has no such folder beside it.
constexpr const char* kInstallMarker = ".gecco-bench-install";

std::optional<std::filesystem::path> findInstalledData() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return std::nullopt;
  const std::filesystem::path data = (exe.parent_path() / GECCO_INSTALL_DATA_REL).lexically_normal();
  if (!pathExists(data / kInstallMarker)) return std::nullopt;
  return data;
}

const std::optional<std::filesystem::path>& installedData() {
  static const std::optional<std::filesystem::path> dir = findInstalledData();
  return dir;
}

}  // namespace

std::filesystem::path projectRoot() {
  if (const char* home = std::getenv("GECCO_HOME"); home && *home) return home;
  if (const auto& data = installedData()) return *data;
  return GECCO_SOURCE_DIR;
}

bool isInstalledBinary() { return installedData().has_value(); }

std::filesystem::path runsRoot() {
  // An installed binary's project folder is a read-only share/ (often /usr/share): runs go where the
  // user works, as a build-tree binary's go into its checkout's results/runs (ignored by git).
  const bool home_set = [] {
    const char* home = std::getenv("GECCO_HOME");
    return home && *home;
  }();
  if (isInstalledBinary() && !home_set) {
    std::error_code ec;
    const std::filesystem::path cwd = std::filesystem::current_path(ec);
    return (ec ? std::filesystem::path(".") : cwd) / "results" / "runs";
  }
  return projectRoot() / "results" / "runs";
}

std::filesystem::path findProjectFile(const std::filesystem::path& p) {
  if (p.is_absolute() || pathExists(p)) return p;
  const auto in_root = projectRoot() / p;
  if (pathExists(in_root)) {
    // -v: where a name given relative to the project was found (the checkout, $GECCO_HOME or an install).
    log::debug("{} is {}", p.string(), in_root.lexically_normal().string());
    return in_root;
  }
  return p;
}

std::string readTextFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw Error(p.string() + ": cannot open file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

namespace {

std::string& invocation() {
  static std::string s;
  return s;
}

}  // namespace

void setInvocation(const std::string& argv0) {
  if (argv0.find('/') == std::string::npos) {
    invocation().clear();
    return;
  }
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::absolute(argv0, ec);
  invocation() = ec ? argv0 : abs.lexically_normal().string();
}

std::string selfCommand() { return invocation().empty() ? "gecco-bench" : shellWord(invocation()); }

std::string shellWord(const std::string& s) {
  const bool plain = !s.empty() && s.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                                       "0123456789_-+=.,/:@%") == std::string::npos;
  if (plain) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace gecco
