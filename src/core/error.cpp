#include "gecco/core/error.hpp"

namespace gecco {
namespace {
std::string formatConfigError(const std::string& file, int line, const std::string& key,
                              const std::string& problem) {
  std::string s = file.empty() ? std::string("<config>") : file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  if (!key.empty()) s += "key '" + key + "': ";
  return s + problem;
}
}  // namespace

ConfigError::ConfigError(std::string file, int line, std::string key, const std::string& problem)
    : Error(formatConfigError(file, line, key, problem)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)) {}

}  // namespace gecco
