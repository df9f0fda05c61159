#include "core/json_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstring>
#include <limits>

namespace mars {
namespace {

using nlohmann::json;

std::string key_message(const std::string& key, const std::string& what) {
  return key.empty() ? what : fmt::format("key '{}': {}", key, what);
}

const char* type_of(const json& value) {
  switch (value.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::object:
      return "an object";
    case json::value_t::array:
      return "an array";
    case json::value_t::string:
      return "a string";
    case json::value_t::boolean:
      return "true or false";
    case json::value_t::number_float:
      return "a number that is not an integer";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
      return "an integer";
    default:
      return "something else";
  }
}

// A scanner over JSON text that only skips: enough to find where a key path's value
// starts, used only after an error, so it aims at being simple, not fast. Iterative, so a
// deeply nested file cannot overflow the stack.
class Scanner {
 public:
  explicit Scanner(std::string_view text) : text_(text) {}
  std::size_t pos() const { return pos_; }
  bool at(char c) {
    skip_blanks();
    return pos_ < text_.size() && text_[pos_] == c;
  }
  bool eat(char c) {
    if (!at(c)) return false;
    ++pos_;
    return true;
  }
  // A string at pos_ (the opening quote), unescaped for \" and \\ (keys rarely have more).
  bool string(std::string* out) {
    if (!at('"')) return false;
    ++pos_;
    while (pos_ < text_.size() && text_[pos_] != '"') {
      char c = text_[pos_++];
      if (c == '\\' && pos_ < text_.size()) c = text_[pos_++];
      if (out) *out += c;
    }
    if (pos_ >= text_.size()) return false;
    ++pos_;
    return true;
  }
  bool skip_value() {
    skip_blanks();
    if (pos_ >= text_.size()) return false;
    const char c = text_[pos_];
    if (c == '"') return string(nullptr);
    if (c != '{' && c != '[') {
      while (pos_ < text_.size() && !std::strchr(",]} \t\r\n", text_[pos_])) ++pos_;
      return true;
    }
    long depth = 0;
    while (pos_ < text_.size()) {
      const char d = text_[pos_];
      if (d == '"') {
        if (!string(nullptr)) return false;
        continue;
      }
      ++pos_;
      if (d == '{' || d == '[') ++depth;
      if (d == '}' || d == ']') {
        if (--depth == 0) return true;
      }
    }
    return false;
  }
  // At '{': moves to the value of member `name`; false (position unchanged) without it.
  bool enter_member(std::string_view name) {
    const std::size_t start = pos_;
    if (!eat('{')) return false;
    while (!at('}')) {
      std::string key;
      if (!string(&key) || !eat(':')) break;
      skip_blanks();
      if (key == name) return true;
      if (!skip_value()) break;
      if (!eat(',')) break;
    }
    pos_ = start;
    return false;
  }
  // At '[': moves to element `index`; false (position unchanged) without it.
  bool enter_element(std::size_t index) {
    const std::size_t start = pos_;
    if (!eat('[')) return false;
    for (std::size_t i = 0; i < index; ++i) {
      if (at(']') || !skip_value() || !eat(',')) {
        pos_ = start;
        return false;
      }
    }
    skip_blanks();
    if (at(']')) {
      pos_ = start;
      return false;
    }
    return true;
  }

 private:
  void skip_blanks() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  std::string_view text_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string json_key(const std::string& parent, std::string_view name) {
  return parent.empty() ? std::string(name) : parent + "." + std::string(name);
}

std::string json_index(const std::string& parent, std::size_t index) {
  return fmt::format("{}[{}]", parent, index);
}

JsonKeyError::JsonKeyError(const std::string& file, std::string key, const std::string& what)
    : InputError(InputError::in_file(file, key_message(key, what))), key_(std::move(key)) {}

void JsonReader::fail(const std::string& key, const std::string& what) const {
  throw JsonKeyError(file_, key, what);
}

const json& JsonReader::member(const json& object, std::string_view name,
                               const std::string& key) const {
  const json* found = find(object, name, key);
  if (!found) fail(json_key(key, name), "missing");
  return *found;
}

const json* JsonReader::find(const json& object, std::string_view name,
                             const std::string& key) const {
  this->object(object, key);
  const auto it = object.find(name);
  return it == object.end() ? nullptr : &*it;
}

const json& JsonReader::object(const json& value, const std::string& key) const {
  if (!value.is_object()) fail(key, fmt::format("expected an object, found {}", type_of(value)));
  return value;
}

const json& JsonReader::array(const json& value, const std::string& key) const {
  if (!value.is_array()) fail(key, fmt::format("expected an array, found {}", type_of(value)));
  return value;
}

long long JsonReader::integer64(const json& value, const std::string& key) const {
  if (value.is_number_unsigned()) {
    if (value.get<unsigned long long>() >
        static_cast<unsigned long long>(std::numeric_limits<long long>::max()))
      fail(key, "integer too large");
    return static_cast<long long>(value.get<unsigned long long>());
  }
  if (!value.is_number_integer())
    fail(key, fmt::format("expected an integer, found {}", type_of(value)));
  return value.get<long long>();
}

int JsonReader::integer(const json& value, const std::string& key) const {
  const long long n = integer64(value, key);
  if (n < std::numeric_limits<int>::min() || n > std::numeric_limits<int>::max())
    fail(key, fmt::format("integer {} out of range", n));
  return static_cast<int>(n);
}

double JsonReader::number(const json& value, const std::string& key) const {
  if (!value.is_number()) fail(key, fmt::format("expected a number, found {}", type_of(value)));
  return value.get<double>();
}

bool JsonReader::boolean(const json& value, const std::string& key) const {
  if (!value.is_boolean())
    fail(key, fmt::format("expected true or false, found {}", type_of(value)));
  return value.get<bool>();
}

std::string JsonReader::string(const json& value, const std::string& key) const {
  if (!value.is_string()) fail(key, fmt::format("expected a string, found {}", type_of(value)));
  return value.get<std::string>();
}

void JsonReader::expect_string(const json& value, const std::string& key, std::string_view expected,
                               std::string_view hint) const {
  if (value.is_string() && value.get<std::string>() == expected) return;
  fail(key, fmt::format("expected \"{}\"{}{}", expected, hint.empty() ? "" : " ", hint));
}

std::size_t find_json_key(std::string_view text, std::string_view key) {
  Scanner in(text);
  in.at('\0');  // skip leading blanks
  std::size_t found = in.pos();
  std::size_t i = 0;
  while (i < key.size()) {
    if (key[i] == '[') {
      const std::size_t close = key.find(']', i);
      if (close == std::string_view::npos) break;
      std::size_t index = 0;
      const auto [end, ec] = std::from_chars(key.data() + i + 1, key.data() + close, index);
      if (ec != std::errc() || end != key.data() + close || !in.enter_element(index)) break;
      i = close + 1;
    } else {
      if (key[i] == '.') ++i;
      const std::size_t end = std::min(key.find('.', i), key.find('[', i));
      const std::string_view name = key.substr(i, end == std::string_view::npos ? end : end - i);
      if (!in.enter_member(name)) break;
      i = end == std::string_view::npos ? key.size() : end;
    }
    found = in.pos();
  }
  return found;
}

InputError locate_json_error(const JsonKeyError& error, std::string_view text) {
  const std::size_t offset = std::min(find_json_key(text, error.key()), text.size());
  const std::size_t line_start = offset == 0 ? 0 : text.rfind('\n', offset - 1);
  const std::size_t begin =
      line_start == std::string_view::npos || offset == 0 ? 0 : line_start + 1;
  const std::size_t end = std::min(text.find('\n', begin), text.size());
  SourceLocation where{error.where().file,
                       1 + static_cast<int>(std::count(text.begin(), text.begin() + begin, '\n')),
                       1 + static_cast<int>(offset - begin)};
  const std::string line(text.substr(begin, end - begin));
  return InputError(where, error.message(), render_diagnostic(where, error.message(), line));
}

}  // namespace mars
