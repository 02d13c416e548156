// Json: a small JSON value (null, bool, integer, number, string, array, object with keys kept
// in insertion order) and its serialiser. It is how the CLI's --json output and the summary
// files are written, with stable key order. Non-finite numbers serialise as null.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace concord::io {

class Json {
 public:
  using Array = std::vector<Json>;
  using Object = std::vector<std::pair<std::string, Json>>;

  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b) : value_(b) {}
  Json(int v) : value_(static_cast<std::int64_t>(v)) {}
  Json(long v) : value_(static_cast<std::int64_t>(v)) {}
  Json(long long v) : value_(static_cast<std::int64_t>(v)) {}
  Json(unsigned v) : value_(static_cast<std::int64_t>(v)) {}
  Json(unsigned long v) : value_(static_cast<std::int64_t>(v)) {}
  Json(unsigned long long v) : value_(static_cast<std::int64_t>(v)) {}
  Json(double v) : value_(v) {}
  Json(const char* s) : value_(std::string(s)) {}
  Json(std::string s) : value_(std::move(s)) {}
  Json(std::string_view s) : value_(std::string(s)) {}
  Json(Array a) : value_(std::move(a)) {}
  Json(Object o) : value_(std::move(o)) {}

  static Json object() { return Json(Object{}); }
  static Json array() { return Json(Array{}); }
  template <class Container>
  static Json array_of(const Container& values) {
    Array a;
    for (const auto& v : values) a.emplace_back(v);
    return Json(std::move(a));
  }

  // Object access: finds `key` or appends it (a null value becomes an object first).
  Json& operator[](const std::string& key);
  // Array append (a null value becomes an array first).
  void push_back(Json value);

  // Parses one JSON document (RFC 8259; \u escapes outside ASCII are kept as UTF-8). On failure
  // returns nullopt and, if `error` is given, a message with the byte offset.
  static std::optional<Json> parse(std::string_view text, std::string* error = nullptr);

  bool is_null() const { return std::holds_alternative<std::monostate>(value_); }
  bool is_bool() const { return std::holds_alternative<bool>(value_); }
  bool is_number() const {
    return std::holds_alternative<std::int64_t>(value_) || std::holds_alternative<double>(value_);
  }
  bool is_string() const { return std::holds_alternative<std::string>(value_); }
  bool is_object() const { return std::holds_alternative<Object>(value_); }
  bool is_array() const { return std::holds_alternative<Array>(value_); }

  // Typed access; the fallback is returned when the value has another type.
  bool as_bool(bool fallback = false) const;
  double as_number(double fallback = 0.0) const;
  std::string as_string(const std::string& fallback = "") const;
  const Array& as_array() const;    // empty array for non-arrays
  const Object& as_object() const;  // empty object for non-objects
  // Object member or nullptr.
  const Json* find(std::string_view key) const;
  bool contains(std::string_view key) const { return find(key) != nullptr; }

  // Compact one-line text when indent < 0, else pretty-printed with `indent` spaces.
  std::string dump(int indent = -1) const;

 private:
  void write(std::string& out, int indent, int depth) const;
  std::variant<std::monostate, bool, std::int64_t, double, std::string, Array, Object> value_;
};

// JSON string literal with escapes, including the quotes.
std::string json_quote(std::string_view text);

}  // namespace concord::io
