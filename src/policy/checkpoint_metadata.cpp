#include "gecco/policy/checkpoint_metadata.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>

#include "gecco/core/error.hpp"
#include "gecco/policy/onnx_policy.hpp"

namespace gecco::policy {

namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

[[noreturn]] void bad(const std::filesystem::path& file, const std::string& key, const std::string& problem,
                      const std::string& text) {
  std::string shown = text.size() > 200 ? text.substr(0, 200) + "..." : text;
  throw Error(fmt::format("{}: ONNX metadata '{}': {} (value '{}')", file.string(), key, problem, shown));
}

/// Comma-separated tokens; a Python list's brackets around them are tolerated, since an exporter
/// that wrote str(list) instead of joining means the same list.
std::vector<std::string> tokens(const std::filesystem::path& file, const std::string& key, const std::string& text) {
  std::string t = trim(text);
  if (t.size() >= 2 && t.front() == '[' && t.back() == ']') t = trim(t.substr(1, t.size() - 2));
  std::vector<std::string> out;
  if (t.empty()) bad(file, key, "empty list", text);
  std::size_t i = 0;
  while (true) {
    const std::size_t c = t.find(',', i);
    std::string tok = trim(t.substr(i, c == std::string::npos ? std::string::npos : c - i));
    if (tok.size() >= 2 && (tok.front() == '\'' || tok.front() == '"') && tok.back() == tok.front())
      tok = tok.substr(1, tok.size() - 2);
    if (tok.empty()) bad(file, key, fmt::format("entry {} is empty", out.size() + 1), text);
    out.push_back(tok);
    if (c == std::string::npos) break;
    i = c + 1;
  }
  return out;
}

std::vector<MetadataNumber> numbers(const std::filesystem::path& file, const std::string& key, const std::string& text) {
  std::vector<MetadataNumber> out;
  for (const auto& tok : tokens(file, key, text)) {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0')
      bad(file, key, fmt::format("entry {} '{}' is not a number", out.size() + 1, tok), text);
    if (!std::isfinite(v) || errno == ERANGE)
      bad(file, key, fmt::format("entry {} '{}' is not a finite number", out.size() + 1, tok), text);
    MetadataNumber n;
    n.value = v;
    n.text = tok;
    // The exponent counts with or without a dot: "5e-1" and Python's "1e-05" are written to 1 and 5
    // decimals, not to the units digit (a tolerance of +-0.5 would let contradictory metadata pass).
    const auto e = tok.find_first_of("eE");
    const std::size_t stop = e == std::string::npos ? tok.size() : e;
    const auto dot = tok.find('.');
    const long mantissa_decimals = dot != std::string::npos && dot < stop ? static_cast<long>(stop - dot - 1) : 0L;
    // "1.5e-3" has 1 written decimal of the mantissa, 4 of the number. The exponent is text of
    // any length ("0.0e-2147483648" is a finite 0): strtol saturates where atoi overflowed, and
    // beyond kMaxDecimals the precision means "exactly" anyway (a double has < 800 digits).
    constexpr long kMaxDecimals = 1000;
    long exp = 0;
    if (e != std::string::npos) exp = std::clamp(std::strtol(tok.c_str() + e + 1, nullptr, 10), -kMaxDecimals, kMaxDecimals);
    n.decimals = static_cast<int>(std::clamp(mantissa_decimals - exp, 0L, kMaxDecimals));
    out.push_back(n);
  }
  return out;
}

}  // namespace

bool MetadataNumber::agrees(double v) const {
  const double half_unit = 0.5 * std::pow(10.0, -decimals);
  const double tol = half_unit * (1.0 + 1e-9) + 1e-12 * std::max(std::abs(v), std::abs(value));
  return std::abs(v - value) <= tol;
}

const std::string* CheckpointMetadata::raw(const std::string& key) const {
  for (const auto& kv : props)
    if (kv.first == key) return &kv.second;
  return nullptr;
}

const std::vector<std::string>& interpretedMetadataKeys() {
  static const std::vector<std::string> keys = {"joint_names",     "default_joint_pos", "action_scale",
                                                "joint_stiffness", "joint_damping",     "observation_names",
                                                "command_names",   "run_path"};
  return keys;
}

CheckpointMetadata parseCheckpointMetadata(const std::filesystem::path& file,
                                           std::vector<std::pair<std::string, std::string>> props) {
  CheckpointMetadata m;
  m.file = file;
  std::set<std::string> seen;
  for (const auto& kv : props)
    if (!seen.insert(kv.first).second)
      bad(file, kv.first, "the key is given twice; the checkpoint does not say which value holds", kv.second);
  m.props = std::move(props);
  for (const auto& kv : m.props) {
    const std::string& k = kv.first;
    const std::string& v = kv.second;
    if (k == "joint_names") {
      m.joint_names = tokens(file, k, v);
      std::set<std::string> names;
      for (const auto& n : m.joint_names)
        if (!names.insert(n).second) bad(file, k, "joint '" + n + "' is named twice", v);
    } else if (k == "default_joint_pos") {
      m.default_joint_pos = numbers(file, k, v);
    } else if (k == "action_scale") {
      m.action_scale = numbers(file, k, v);
    } else if (k == "joint_stiffness") {
      m.joint_stiffness = numbers(file, k, v);
    } else if (k == "joint_damping") {
      m.joint_damping = numbers(file, k, v);
    } else if (k == "observation_names") {
      m.observation_names = tokens(file, k, v);
    } else if (k == "command_names") {
      // An env without commands exports an empty list: that is a statement, not a malformed value.
      if (!trim(v).empty()) m.command_names = tokens(file, k, v);
    } else if (k == "run_path") {
      m.run_path = v;
    }
  }
  if (!m.joint_names.empty()) {
    const std::size_t n = m.joint_names.size();
    auto perJoint = [&](const char* key, const std::vector<MetadataNumber>& v) {
      if (!v.empty() && v.size() != n)
        bad(file, key, fmt::format("{} values for the {} joints of joint_names", v.size(), n), *m.raw(key));
    };
    perJoint("default_joint_pos", m.default_joint_pos);
    perJoint("joint_stiffness", m.joint_stiffness);
    perJoint("joint_damping", m.joint_damping);
    if (m.action_scale.size() > 1 && m.action_scale.size() != n)
      bad(file, "action_scale", fmt::format("{} values: expected 1 or one per joint of joint_names ({})",
                                            m.action_scale.size(), n),
          *m.raw("action_scale"));
  }
  return m;
}

CheckpointMetadata readCheckpointMetadata(const std::filesystem::path& onnx_file) {
  return parseCheckpointMetadata(onnx_file, inspectOnnx(onnx_file).metadata);
}

std::string metadataText(const std::vector<MetadataNumber>& v) {
  if (v.size() == 1) return v[0].text;
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i].text;
  return s + "]";
}

}  // namespace gecco::policy
