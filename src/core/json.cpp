#include "gecco/core/json.hpp"

#include <cmath>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>

#include "gecco/core/paths.hpp"

namespace gecco {

struct JsonValue::Node {
  Kind kind = Kind::Null;
  bool b = false;
  std::int64_t i = 0;
  std::uint64_t u = 0;
  double f = 0.0;
  std::string s;
  std::vector<std::string> keys;  // Object: keys[k] names items[k]
  std::vector<Node> items;        // Array elements or Object members, file order
  int line = 0;
};

struct JsonValue::Doc {
  std::string file;
  Node root;
};

namespace {

using Node = JsonValue::Node;
using Kind = JsonValue::Kind;

// The parser reads characters through this iterator, which counts lines as it goes: when a SAX
// event arrives, the token it reports has just been read, so the line of the last character read is
// the token's line. (After a number the lexer has read one character past it; that character is a
// '\n' at the end of the number's line at worst, so the line is still the number's.)
struct LineCount {
  int line = 1;       // line of the next character
  int last_line = 1;  // line of the last character read
};

struct CountingIterator {
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  const char* p = nullptr;
  LineCount* count = nullptr;

  reference operator*() const { return *p; }
  CountingIterator& operator++() {
    count->last_line = count->line;
    if (*p == '\n') ++count->line;
    ++p;
    return *this;
  }
  bool operator==(const CountingIterator& o) const { return p == o.p; }
  bool operator!=(const CountingIterator& o) const { return p != o.p; }
};

class TreeBuilder : public nlohmann::json_sax<nlohmann::json> {
 public:
  TreeBuilder(Node& root, const LineCount& count, const std::string& file, int line_offset)
      : root_(root), count_(count), file_(file), offset_(line_offset) {}

  bool null() override { return add(Kind::Null); }
  bool boolean(bool v) override {
    add(Kind::Null);
    last_->kind = Kind::Bool;
    last_->b = v;
    return true;
  }
  bool number_integer(number_integer_t v) override {
    add(Kind::Int);
    last_->i = v;
    return true;
  }
  bool number_unsigned(number_unsigned_t v) override {
    add(Kind::UInt);
    last_->u = v;
    return true;
  }
  bool number_float(number_float_t v, const string_t&) override {
    add(Kind::Float);
    last_->f = v;
    return true;
  }
  bool string(string_t& v) override {
    add(Kind::String);
    last_->s = std::move(v);
    return true;
  }
  bool binary(binary_t&) override { return add(Kind::Null); }  // not produced by the text parser
  bool start_object(std::size_t) override { return open(Kind::Object); }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(Kind::Array); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    Node& obj = *stack_.back();
    for (const auto& existing : obj.keys)
      if (existing == k)
        throw ConfigError(file_, line(), pathOf(stack_.size(), k), "key given twice in one object");
    pending_key_ = std::move(k);
    return true;
  }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& ex) override {
    error_position_ = position;
    error_ = ex.what();
    return false;
  }

  std::size_t errorPosition() const { return error_position_; }
  const std::string& error() const { return error_; }

 private:
  int line() const { return count_.last_line + offset_; }

  // The key path of a child of the container at stack depth `depth` (for the duplicate-key message).
  std::string pathOf(std::size_t depth, const std::string& k) const {
    std::string p;
    for (std::size_t d = 1; d < depth; ++d) {
      const Node& parent = *stack_[d - 1];
      p += parent.kind == Kind::Object ? (p.empty() ? "" : ".") + parent.keys.back()
                                       : "[" + std::to_string(parent.items.size() - 1) + "]";
    }
    return p.empty() ? k : p + "." + k;
  }

  bool add(Kind kind) {
    Node* n;
    if (stack_.empty()) {
      n = &root_;
    } else {
      Node& parent = *stack_.back();
      if (parent.kind == Kind::Object) parent.keys.push_back(std::move(pending_key_));
      parent.items.emplace_back();
      n = &parent.items.back();
    }
    n->kind = kind;
    n->line = line();
    last_ = n;
    return true;
  }
  bool open(Kind kind) {
    if (static_cast<int>(stack_.size()) >= kMaxJsonDepth)
      throw ConfigError(file_, line(), "", "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    add(kind);
    stack_.push_back(last_);
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }

  Node& root_;
  const LineCount& count_;
  const std::string& file_;
  int offset_;
  std::vector<Node*> stack_;  // open containers; a parent's items never grow while a child is open
  Node* last_ = nullptr;
  std::string pending_key_;
  std::size_t error_position_ = 0;
  std::string error_;
};

// nlohmann's message reads "[json.exception.parse_error.101] parse error at line 1, column 5: syntax
// error ..."; its line counts from the text, not the file, so keep only what follows the column.
std::string syntaxProblem(const std::string& what) {
  const auto col = what.find("column ");
  if (col != std::string::npos) {
    const auto colon = what.find(": ", col);
    if (colon != std::string::npos) return what.substr(colon + 2);
  }
  const auto bracket = what.find("] ");
  return bracket == std::string::npos ? what : what.substr(bracket + 2);
}

std::string kindName(Kind k) {
  switch (k) {
    case Kind::Null: return "null";
    case Kind::Bool: return "true/false";
    case Kind::Int:
    case Kind::UInt:
    case Kind::Float: return "a number";
    case Kind::String: return "a string";
    case Kind::Array: return "a list";
    case Kind::Object: return "an object";
  }
  return "?";
}

}  // namespace

JsonValue::JsonValue(std::shared_ptr<const Doc> doc, const Node* node, std::string path)
    : doc_(std::move(doc)), node_(node), path_(std::move(path)) {}

JsonValue JsonValue::parse(const std::string& text, const std::string& name, int first_line) {
  auto doc = std::make_shared<Doc>();
  doc->file = name;
  LineCount count;
  TreeBuilder builder(doc->root, count, name, first_line - 1);
  const CountingIterator begin{text.data(), &count}, end{text.data() + text.size(), &count};
  const bool ok = nlohmann::json::sax_parse(begin, end, &builder, nlohmann::json::input_format_t::json, true);
  if (!ok) {
    // The error's position counts the characters read, the offending one included.
    const std::size_t at = std::min(builder.errorPosition() > 0 ? builder.errorPosition() - 1 : 0, text.size());
    int line = first_line;
    std::size_t line_start = 0;
    for (std::size_t k = 0; k < at; ++k)
      if (text[k] == '\n') {
        ++line;
        line_start = k + 1;
      }
    throw ConfigError(name, line, "",
                      "JSON syntax error at column " + std::to_string(at - line_start + 1) + ": " +
                          syntaxProblem(builder.error()));
  }
  const Node* root = &doc->root;
  return JsonValue(std::move(doc), root, "");
}

JsonValue JsonValue::loadFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw ConfigError(path.string(), 0, "", "file not found");
  return parse(readTextFile(path), path.string());
}

JsonValue::Kind JsonValue::kind() const { return node_->kind; }

std::size_t JsonValue::size() const {
  return node_->kind == Kind::Array || node_->kind == Kind::Object ? node_->items.size() : 0;
}

const std::string& JsonValue::file() const { return doc_->file; }
int JsonValue::line() const { return node_->line; }
const std::string& JsonValue::keyPath() const { return path_; }

void JsonValue::fail(const std::string& problem) const { throw ConfigError(file(), line(), path_, problem); }

std::optional<JsonValue> JsonValue::find(const std::string& key) const {
  if (node_->kind != Kind::Object) fail("expected an object, found " + kindName(node_->kind));
  for (std::size_t k = 0; k < node_->keys.size(); ++k)
    if (node_->keys[k] == key) return JsonValue(doc_, &node_->items[k], path_.empty() ? key : path_ + "." + key);
  return std::nullopt;
}

bool JsonValue::has(const std::string& key) const {
  return node_->kind == Kind::Object && find(key).has_value();
}

JsonValue JsonValue::at(const std::string& key) const {
  auto v = find(key);
  if (!v) throw ConfigError(file(), line(), path_.empty() ? key : path_ + "." + key, "missing");
  return *v;
}

bool JsonValue::hasFormat(const std::string& name) const {
  if (!isObject()) return false;
  const auto f = find("format");
  return f && f->isString() && f->asString() == name;
}

std::vector<std::string> JsonValue::keys() const {
  if (node_->kind != Kind::Object) fail("expected an object, found " + kindName(node_->kind));
  return node_->keys;
}

JsonValue JsonValue::operator[](std::size_t i) const {
  if (node_->kind != Kind::Array) fail("expected a list, found " + kindName(node_->kind));
  if (i >= node_->items.size())
    fail("has " + std::to_string(node_->items.size()) + " elements, element " + std::to_string(i) + " asked for");
  return JsonValue(doc_, &node_->items[i], path_ + "[" + std::to_string(i) + "]");
}

std::string JsonValue::asString() const {
  if (node_->kind != Kind::String) fail("expected a string");
  return node_->s;
}

bool JsonValue::asBool() const {
  if (node_->kind != Kind::Bool) fail("expected true or false");
  return node_->b;
}

double JsonValue::asNumberOrNaN() const {
  switch (node_->kind) {
    case Kind::Null: return std::numeric_limits<double>::quiet_NaN();
    case Kind::Int: return static_cast<double>(node_->i);
    case Kind::UInt: return static_cast<double>(node_->u);
    case Kind::Float: return node_->f;
    default: fail("expected a number");
  }
}

std::int64_t JsonValue::asInt(std::int64_t min, std::int64_t max) const {
  const std::string range = " in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (node_->kind == Kind::Int) {
    if (node_->i < min || node_->i > max) fail("expected an integer" + range);
    return node_->i;
  }
  if (node_->kind == Kind::UInt) {
    if (max < 0 || node_->u > static_cast<std::uint64_t>(max) || (min > 0 && node_->u < static_cast<std::uint64_t>(min)))
      fail("expected an integer" + range);
    return static_cast<std::int64_t>(node_->u);
  }
  fail("expected an integer" + range);
}

std::uint64_t JsonValue::asUInt(std::uint64_t max) const {
  if (node_->kind != Kind::UInt || node_->u > max) fail("expected a non-negative integer");
  return node_->u;
}

std::vector<std::string> JsonValue::asStringVector() const {
  if (node_->kind != Kind::Array) fail("expected a list of names");
  std::vector<std::string> out;
  out.reserve(node_->items.size());
  for (std::size_t i = 0; i < node_->items.size(); ++i) {
    if (node_->items[i].kind != Kind::String) (*this)[i].fail("expected a name (a string)");
    out.push_back(node_->items[i].s);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Writing

struct JsonOut::Impl {
  nlohmann::ordered_json j;
};

JsonOut::JsonOut() : impl_(std::make_unique<Impl>()) {}
JsonOut::JsonOut(std::nullptr_t) : JsonOut() {}
JsonOut::JsonOut(bool v) : JsonOut() { impl_->j = v; }
JsonOut::JsonOut(double v) : JsonOut() {
  if (std::isfinite(v)) impl_->j = v;
}
JsonOut::JsonOut(const char* v) : JsonOut() { impl_->j = v; }
JsonOut::JsonOut(const std::string& v) : JsonOut() { impl_->j = v; }
JsonOut::JsonOut(const std::vector<std::string>& v) : JsonOut() { impl_->j = v; }
JsonOut::JsonOut(const std::vector<double>& v) : JsonOut(array()) {
  for (double x : v) push(x);
}
JsonOut::JsonOut(const JsonOut& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
JsonOut::JsonOut(JsonOut&& o) noexcept = default;
JsonOut& JsonOut::operator=(JsonOut o) noexcept {
  impl_ = std::move(o.impl_);
  return *this;
}
JsonOut::~JsonOut() = default;

JsonOut JsonOut::fromInt(std::int64_t v) {
  JsonOut out;
  out.impl_->j = v;
  return out;
}

JsonOut JsonOut::fromUInt(std::uint64_t v) {
  JsonOut out;
  out.impl_->j = v;
  return out;
}

JsonOut JsonOut::object() {
  JsonOut out;
  out.impl_->j = nlohmann::ordered_json::object();
  return out;
}

JsonOut JsonOut::array() {
  JsonOut out;
  out.impl_->j = nlohmann::ordered_json::array();
  return out;
}

JsonOut JsonOut::parsed(const std::string& json_text) {
  JsonOut out;
  try {
    out.impl_->j = nlohmann::ordered_json::parse(json_text);
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("JsonOut::parsed: not JSON: ") + e.what());
  }
  return out;
}

JsonOut& JsonOut::set(const std::string& key, const JsonOut& value) {
  impl_->j[key] = value.impl_->j;
  return *this;
}

JsonOut& JsonOut::push(const JsonOut& value) {
  impl_->j.push_back(value.impl_->j);
  return *this;
}

std::string JsonOut::dump(int indent) const { return impl_->j.dump(indent); }

}  // namespace gecco
