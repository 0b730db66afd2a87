#pragma once
// Validated configuration reading. Every YAML file of the project (robot.yaml, terrains, policies,
// observation layouts, suites, plans) is read through ConfigNode, which remembers the file, line
// and key path of every value, so that an error names all three. yaml-cpp stays behind this header.
//
// Validation idiom:
//   auto cfg = ConfigNode::loadFile(path);
//   cfg.allowKeys({"name", "kp", "kd"});          // unknown keys are errors
//   double kp = cfg.getDouble("kp", {}, 0.0);     // required, >= 0
//   double kd = cfg.getDouble("kd", 2.0, 0.0);    // optional with default
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gecco/core/error.hpp"

namespace gecco {

class ConfigNode {
 public:
  /// Parses a YAML (or JSON) file; a syntax error becomes a ConfigError with its line.
  static ConfigNode loadFile(const std::filesystem::path& path);
  /// Parses text; `name` stands in for the file name in messages.
  static ConfigNode loadString(const std::string& text, const std::string& name);

  // --- what kind of node ---------------------------------------------------------------------
  bool isMap() const;
  bool isSequence() const;
  bool isScalar() const;
  bool isNull() const;
  std::size_t size() const;  ///< number of elements (sequence) or keys (map)

  // --- maps ----------------------------------------------------------------------------------
  bool has(const std::string& key) const;
  /// The child under `key`; throws if missing.
  ConfigNode at(const std::string& key) const;
  /// The child under `key`, if present.
  std::optional<ConfigNode> find(const std::string& key) const;
  /// Keys of a map in file order.
  std::vector<std::string> keys() const;
  /// Throws ConfigError naming the first key not in `allowed`. Also throws if this is not a map.
  void allowKeys(std::initializer_list<const char*> allowed) const;
  void allowKeys(const std::vector<std::string>& allowed) const;

  // --- sequences -----------------------------------------------------------------------------
  ConfigNode operator[](std::size_t i) const;

  // --- scalars (this node) -------------------------------------------------------------------
  double asDouble(double min = -std::numeric_limits<double>::infinity(),
                  double max = std::numeric_limits<double>::infinity()) const;
  long long asInt(long long min = std::numeric_limits<long long>::min(),
                  long long max = std::numeric_limits<long long>::max()) const;
  bool asBool() const;
  std::string asString() const;
  /// A sequence of numbers; `expected_size` < 0 means any size.
  std::vector<double> asDoubleVector(long expected_size = -1) const;
  std::vector<std::string> asStringVector() const;

  // --- scalars under a key (required when `def` is empty) ---------------------------------------
  double getDouble(const std::string& key, std::optional<double> def = std::nullopt,
                   double min = -std::numeric_limits<double>::infinity(),
                   double max = std::numeric_limits<double>::infinity()) const;
  long long getInt(const std::string& key, std::optional<long long> def = std::nullopt,
                   long long min = std::numeric_limits<long long>::min(),
                   long long max = std::numeric_limits<long long>::max()) const;
  bool getBool(const std::string& key, std::optional<bool> def = std::nullopt) const;
  std::string getString(const std::string& key, std::optional<std::string> def = std::nullopt) const;
  /// One of `choices`; anything else is an error listing them.
  std::string getEnum(const std::string& key, std::initializer_list<const char*> choices,
                      std::optional<std::string> def = std::nullopt) const;
  std::string getEnum(const std::string& key, const std::vector<std::string>& choices,
                      std::optional<std::string> def = std::nullopt) const;
  std::vector<double> getDoubleVector(const std::string& key, long expected_size = -1) const;
  std::vector<std::string> getStringVector(const std::string& key) const;

  // --- context -------------------------------------------------------------------------------
  const std::string& file() const;
  int line() const;               ///< 1-based line of this node in its file (0 if unknown)
  const std::string& keyPath() const;  ///< e.g. "actuator.kp" or "feet[2].name"
  /// A path in the config relative to the directory of its file (absolute paths stay).
  std::filesystem::path resolvePath(const std::string& p) const;
  /// Throws a ConfigError at this node.
  [[noreturn]] void fail(const std::string& problem) const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
  explicit ConfigNode(std::shared_ptr<const Impl> impl);
};

}  // namespace gecco
