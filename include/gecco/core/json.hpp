#pragma once
// JSON for the files the harness writes itself and reads back (trials.jsonl, run.json, search.json,
// summary.json): JsonValue reads, JsonOut writes, both over one library (nlohmann_json, which stays
// behind this header), so that a record written is a record the reader takes.
//
// Reading is strict, with file:line:key errors: the JSON counterpart of ConfigNode. nlohmann's SAX
// parser builds a small tree that remembers the line of every value, so an error names the file,
// the line and the key path ("cells[3].seeds[0].n"), as ConfigNode's do.
//
// Stricter than nlohmann's DOM parser: a key given twice in one object is an error (nlohmann keeps
// the last silently), and nesting deeper than kMaxJsonDepth is refused (the tree is freed
// recursively, so unbounded depth would overflow the stack on hostile input).
//
// Idiom:
//   const JsonValue root = JsonValue::parse(text, "run/trials.jsonl", /*first_line=*/7);
//   std::string terrain = root.at("terrain").asString();
//   std::uint64_t seed = root.at("seed").asUInt(UINT32_MAX);
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "gecco/core/error.hpp"

namespace gecco {

/// Objects and arrays nested deeper than this are refused (ours nest 4 deep at most).
inline constexpr int kMaxJsonDepth = 64;

class JsonValue {
 public:
  enum class Kind { Null, Bool, Int, UInt, Float, String, Array, Object };

  /// Parses one JSON document. `name` stands in for the file in messages; `first_line` is the line
  /// of the text's first character in that file (a record of a JSON-lines file). A syntax error is
  /// a ConfigError at its line ("...: JSON syntax error at column 12: ...").
  static JsonValue parse(const std::string& text, const std::string& name, int first_line = 1);
  static JsonValue loadFile(const std::filesystem::path& path);

  Kind kind() const;
  bool isNull() const { return kind() == Kind::Null; }
  bool isObject() const { return kind() == Kind::Object; }
  bool isArray() const { return kind() == Kind::Array; }
  bool isString() const { return kind() == Kind::String; }
  bool isNumber() const { return kind() == Kind::Int || kind() == Kind::UInt || kind() == Kind::Float; }
  std::size_t size() const;  ///< elements of an array, members of an object, 0 otherwise

  // --- objects (a non-object is an error naming this value) ------------------------------------
  bool has(const std::string& key) const;
  /// The member `key`; missing is a ConfigError at this object's line naming "path.key".
  JsonValue at(const std::string& key) const;
  std::optional<JsonValue> find(const std::string& key) const;
  std::vector<std::string> keys() const;  ///< in file order
  /// An object whose "format" is the string `name`: a file of that kind (its other keys unchecked).
  bool hasFormat(const std::string& name) const;

  // --- arrays --------------------------------------------------------------------------------
  JsonValue operator[](std::size_t i) const;  ///< out of range is an error

  // --- scalars (a wrong kind is a ConfigError "expected ...") ------------------------------------
  std::string asString() const;
  bool asBool() const;
  /// A number; null reads as NaN (JSON has no NaN: our writers write a non-finite value as null).
  double asNumberOrNaN() const;
  /// An integer in [min, max] (a float with a fraction, or out of range, is an error).
  std::int64_t asInt(std::int64_t min, std::int64_t max) const;
  /// A non-negative integer <= max.
  std::uint64_t asUInt(std::uint64_t max) const;
  /// An array of strings.
  std::vector<std::string> asStringVector() const;

  // --- context -------------------------------------------------------------------------------
  const std::string& file() const;
  int line() const;                    ///< 1-based line of this value in its file
  const std::string& keyPath() const;  ///< "" for the root, e.g. "cells[3].n"
  [[noreturn]] void fail(const std::string& problem) const;

  struct Node;  // the parsed tree (json.cpp)

 private:
  struct Doc;
  std::shared_ptr<const Doc> doc_;
  const Node* node_ = nullptr;
  std::string path_;
  JsonValue(std::shared_ptr<const Doc> doc, const Node* node, std::string path);
};

/// A JSON value being written. Members keep the order they were set in, so the same record is the
/// same bytes (results are compared line by line). Numbers print as the library always printed
/// them: an integer as an integer, a double as the shortest text that reads back to the same bits
/// ("0.0", "0.1", "3.0016585369365405", "1e+21"); a non-finite double as null (JSON has no NaN;
/// JsonValue::asNumberOrNaN reads null back as NaN).
///
/// Idiom:
///   JsonOut j = JsonOut::object();
///   j.set("terrain", "flat").set("seed", 2u).set("distance", 3.25);
///   std::string line = j.dump();
class JsonOut {
 public:
  static JsonOut object();
  static JsonOut array();
  /// JSON text another module encoded (e.g. policy::identitiesToJson), embedded as its value; text
  /// that is not JSON is a gecco::Error (a bug in that encoder, not bad input).
  static JsonOut parsed(const std::string& json_text);

  JsonOut();  ///< null
  JsonOut(std::nullptr_t);
  JsonOut(bool v);
  JsonOut(double v);
  JsonOut(const char* v);
  JsonOut(const std::string& v);
  JsonOut(const std::vector<std::string>& v);
  JsonOut(const std::vector<double>& v);
  template <typename T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  JsonOut(T v) : JsonOut(std::is_signed_v<T> ? fromInt(static_cast<std::int64_t>(v))
                                             : fromUInt(static_cast<std::uint64_t>(v))) {}
  JsonOut(const JsonOut& o);
  JsonOut(JsonOut&& o) noexcept;
  JsonOut& operator=(JsonOut o) noexcept;
  ~JsonOut();

  /// Sets an object's member `key` (a new key goes last; a key set again keeps its place).
  JsonOut& set(const std::string& key, const JsonOut& value);
  /// Appends an array's element.
  JsonOut& push(const JsonOut& value);
  /// Compact (indent < 0: one line, no spaces) or pretty-printed with `indent` spaces.
  std::string dump(int indent = -1) const;

  struct Impl;  // the library's value (json.cpp)

 private:
  static JsonOut fromInt(std::int64_t v);
  static JsonOut fromUInt(std::uint64_t v);
  std::unique_ptr<Impl> impl_;
};

}  // namespace gecco
