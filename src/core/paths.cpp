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
