#include "gecco/core/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "gecco/core/fs_query.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/core/suggest.hpp"

namespace gecco {

struct ConfigNode::Impl {
  YAML::Node node;
  std::shared_ptr<const std::string> file;
  std::string key_path;
  int line = 0;  // 1-based; falls back to the parent's line for nodes without a mark
};

namespace {

int markLine(const YAML::Node& n, int fallback) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? m.line + 1 : fallback;
}

std::string joinKey(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string typeName(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    case YAML::NodeType::Null: return "empty";
    default: return "undefined";
  }
}

/// A map key as text. YAML allows a list or a map as a key (`[a]: 1`, `? {b: 2}`), which
/// yaml-cpp's as<std::string>() refuses with an exception that names neither the file nor the key.
std::string keyText(const YAML::Node& key, const std::string& file, int fallback_line,
                    const std::string& parent_path) {
  if (!key.IsScalar())
    throw ConfigError(file, markLine(key, fallback_line), parent_path,
                      "a key must be a name, found " + typeName(key) + " as a key");
  return key.Scalar();
}

}  // namespace

ConfigNode::ConfigNode(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

ConfigNode ConfigNode::loadString(const std::string& text, const std::string& name) {
  auto impl = std::make_shared<Impl>();
  impl->file = std::make_shared<const std::string>(name);
  try {
    impl->node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                      "YAML syntax error: " + e.msg);
  }
  impl->line = 1;
  return ConfigNode(impl);
}

ConfigNode ConfigNode::loadFile(const std::filesystem::path& path) {
  if (!pathExists(path)) throw ConfigError(path.string(), 0, "", "file not found");
  if (isDirectory(path))
    throw ConfigError(path.string(), 0, "", "is a directory, not a file");
  return loadString(readTextFile(path), path.string());
}

bool ConfigNode::isMap() const { return impl_->node.IsMap(); }
bool ConfigNode::isSequence() const { return impl_->node.IsSequence(); }
bool ConfigNode::isScalar() const { return impl_->node.IsScalar(); }
bool ConfigNode::isNull() const { return impl_->node.IsNull() || !impl_->node.IsDefined(); }
std::size_t ConfigNode::size() const { return impl_->node.size(); }

const std::string& ConfigNode::file() const { return *impl_->file; }
int ConfigNode::line() const { return impl_->line; }
const std::string& ConfigNode::keyPath() const { return impl_->key_path; }

void ConfigNode::fail(const std::string& problem) const {
  throw ConfigError(file(), line(), keyPath(), problem);
}

bool ConfigNode::has(const std::string& key) const {
  return impl_->node.IsMap() && impl_->node[key].IsDefined();
}

std::optional<ConfigNode> ConfigNode::find(const std::string& key) const {
  if (!impl_->node.IsMap()) {
    if (impl_->node.IsNull()) return std::nullopt;
    fail("expected a map, found " + typeName(impl_->node));
  }
  const YAML::Node child = impl_->node[key];
  if (!child.IsDefined()) return std::nullopt;
  auto impl = std::make_shared<Impl>();
  impl->node = child;
  impl->file = impl_->file;
  impl->key_path = joinKey(impl_->key_path, key);
  impl->line = markLine(child, impl_->line);
  return ConfigNode(impl);
}

ConfigNode ConfigNode::at(const std::string& key) const {
  auto c = find(key);
  if (!c) {
    throw ConfigError(file(), line(), joinKey(keyPath(), key), "required key is missing");
  }
  return *c;
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  if (!impl_->node.IsMap()) return out;
  for (const auto& kv : impl_->node) out.push_back(keyText(kv.first, file(), line(), keyPath()));
  return out;
}

void ConfigNode::allowKeys(const std::vector<std::string>& allowed) const {
  if (!impl_->node.IsMap()) {
    if (impl_->node.IsNull()) return;
    fail("expected a map, found " + typeName(impl_->node));
  }
  for (const auto& kv : impl_->node) {
    const std::string k = keyText(kv.first, file(), line(), keyPath());
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw ConfigError(file(), markLine(kv.first, line()), joinKey(keyPath(), k),
                        "unknown key" + didYouMean(k, allowed) + " (allowed here: " + list + ")");
    }
  }
}

void ConfigNode::allowKeys(std::initializer_list<const char*> allowed) const {
  allowKeys(std::vector<std::string>(allowed.begin(), allowed.end()));
}

ConfigNode ConfigNode::operator[](std::size_t i) const {
  if (!impl_->node.IsSequence()) fail("expected a list, found " + typeName(impl_->node));
  if (i >= impl_->node.size()) fail("index " + std::to_string(i) + " out of range");
  auto impl = std::make_shared<Impl>();
  impl->node = impl_->node[i];
  impl->file = impl_->file;
  impl->key_path = impl_->key_path + "[" + std::to_string(i) + "]";
  impl->line = markLine(impl->node, impl_->line);
  return ConfigNode(impl);
}

double ConfigNode::asDouble(double min, double max) const {
  if (!impl_->node.IsScalar()) fail("expected a number, found " + typeName(impl_->node));
  double v;
  const std::string& s = impl_->node.Scalar();
  try {
    std::size_t used = 0;
    v = std::stod(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
  } catch (const std::exception&) {
    // YAML spellings of special values.
    if (s == ".inf" || s == ".Inf") v = INFINITY;
    else if (s == "-.inf" || s == "-.Inf") v = -INFINITY;
    else fail("expected a number, found '" + s + "'");
  }
  if (std::isnan(v)) fail("NaN is not allowed");
  if (v < min || v > max) {
    fail("value " + s + " is out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return v;
}

long long ConfigNode::asInt(long long min, long long max) const {
  if (!impl_->node.IsScalar()) fail("expected an integer, found " + typeName(impl_->node));
  const std::string& s = impl_->node.Scalar();
  long long v;
  try {
    std::size_t used = 0;
    v = std::stoll(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
  } catch (const std::exception&) {
    fail("expected an integer, found '" + s + "'");
  }
  if (v < min || v > max) {
    fail("value " + s + " is out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return v;
}

bool ConfigNode::asBool() const {
  if (!impl_->node.IsScalar()) fail("expected true or false, found " + typeName(impl_->node));
  const std::string& s = impl_->node.Scalar();
  if (s == "true" || s == "True" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "False" || s == "no" || s == "off") return false;
  fail("expected true or false, found '" + s + "'");
}

std::string ConfigNode::asString() const {
  if (!impl_->node.IsScalar()) fail("expected a string, found " + typeName(impl_->node));
  return impl_->node.Scalar();
}

std::vector<double> ConfigNode::asDoubleVector(long expected_size) const {
  if (!impl_->node.IsSequence()) fail("expected a list of numbers, found " + typeName(impl_->node));
  if (expected_size >= 0 && static_cast<long>(size()) != expected_size) {
    fail("expected " + std::to_string(expected_size) + " numbers, found " + std::to_string(size()));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < size(); ++i) out.push_back((*this)[i].asDouble());
  return out;
}

std::vector<std::string> ConfigNode::asStringVector() const {
  if (!impl_->node.IsSequence()) fail("expected a list of strings, found " + typeName(impl_->node));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < size(); ++i) out.push_back((*this)[i].asString());
  return out;
}

double ConfigNode::getDouble(const std::string& key, std::optional<double> def, double min,
                             double max) const {
  auto c = find(key);
  if (!c) {
    if (def) return *def;
    at(key);  // throws "missing"
  }
  return c->asDouble(min, max);
}

long long ConfigNode::getInt(const std::string& key, std::optional<long long> def, long long min,
                             long long max) const {
  auto c = find(key);
  if (!c) {
    if (def) return *def;
    at(key);
  }
  return c->asInt(min, max);
}

bool ConfigNode::getBool(const std::string& key, std::optional<bool> def) const {
  auto c = find(key);
  if (!c) {
    if (def) return *def;
    at(key);
  }
  return c->asBool();
}

std::string ConfigNode::getString(const std::string& key, std::optional<std::string> def) const {
  auto c = find(key);
  if (!c) {
    if (def) return *def;
    at(key);
  }
  return c->asString();
}

std::string ConfigNode::getEnum(const std::string& key, std::initializer_list<const char*> choices,
                                std::optional<std::string> def) const {
  return getEnum(key, std::vector<std::string>(choices.begin(), choices.end()), def);
}

std::string ConfigNode::getEnum(const std::string& key, const std::vector<std::string>& choices,
                                std::optional<std::string> def) const {
  const std::string v = getString(key, def);
  std::string list;
  for (const std::string& c : choices) {
    if (v == c) return v;
    list += (list.empty() ? "" : ", ") + c;
  }
  auto node = find(key);
  (node ? *node : *this).fail("'" + v + "' is not one of: " + list + didYouMean(v, choices));
}

std::vector<double> ConfigNode::getDoubleVector(const std::string& key, long expected_size) const {
  return at(key).asDoubleVector(expected_size);
}

std::vector<std::string> ConfigNode::getStringVector(const std::string& key) const {
  return at(key).asStringVector();
}

std::filesystem::path ConfigNode::resolvePath(const std::string& p) const {
  std::filesystem::path path(p);
  if (path.is_absolute()) return path;
  return std::filesystem::path(file()).parent_path() / path;
}

}  // namespace gecco
