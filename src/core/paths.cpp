#include "gecco/core/paths.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"

#ifndef GECCO_SOURCE_DIR
#define GECCO_SOURCE_DIR "."
#endif

namespace gecco {

extern const char* const kGitRevision;  // build/generated/gecco_revision.cpp

const std::string& gitRevision() {
  static const std::string rev = kGitRevision;
  return rev;
}

std::filesystem::path projectRoot() {
  if (const char* home = std::getenv("GECCO_HOME"); home && *home) return home;
  return GECCO_SOURCE_DIR;
}

std::filesystem::path findProjectFile(const std::filesystem::path& p) {
  if (p.is_absolute() || pathExists(p)) return p;
  const auto in_root = projectRoot() / p;
  if (pathExists(in_root)) return in_root;
  return p;
}

std::string readTextFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw Error(p.string() + ": cannot open file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace gecco
