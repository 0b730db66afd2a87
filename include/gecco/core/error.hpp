#pragma once
// Errors are exceptions with context at the boundaries (files, configs, checkpoints); the CLI
// turns each into one clear message and a non-zero exit code.
#include <stdexcept>
#include <string>

namespace gecco {

/// Any error the harness reports to a user: the message is complete and names its source.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// A configuration file (YAML/JSON) that does not parse or does not validate. The message has the
/// form "file:line: key 'a.b': problem".
class ConfigError : public Error {
 public:
  ConfigError(std::string file, int line, std::string key, const std::string& problem);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

}  // namespace gecco
