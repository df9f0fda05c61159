// Reading the JSON files mars reads (plan.json, ts.json, observed states, the SAS+ task in
// plan.json) with every error saying where: the key path ("task.operators[3].cost") and,
// when the text is at hand, its line and column, the line and a caret.
//
// A reader deep in the stack knows only the file name and the key path: JsonReader throws a
// JsonKeyError naming both. The function that read the text wraps the whole reading in
// read_json_text(), which parses (malformed JSON is located as well) and turns a
// JsonKeyError into an error at the line and column of that key:
//
//   PlanFile read_plan_file(const std::string& path) {
//     return read_json_text(read_file(path), path, [&](const nlohmann::json& root) {
//       JsonReader in(path);
//       int n = in.integer(in.member(root, "length", ""), "length");  // "key 'length': ..."
//       ...
//     });
//   }
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "core/error.h"
#include "core/json_file.h"

namespace mars {

// Key paths: "" is the root; json_key("task", "goal") = "task.goal";
// json_index("task.goal", 2) = "task.goal[2]".
std::string json_key(const std::string& parent, std::string_view name);
std::string json_index(const std::string& parent, std::size_t index);

// Bad input at a key (exit 31): "file: error: key 'task.goal[2]': expected [var, value]".
class JsonKeyError : public InputError {
 public:
  JsonKeyError(const std::string& file, std::string key, const std::string& what);
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

class JsonReader {
 public:
  explicit JsonReader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

  // `object` (at `key`) must be an object with member `name`; returns it.
  const nlohmann::json& member(const nlohmann::json& object, std::string_view name,
                               const std::string& key) const;
  // The member, or nullptr when `object` has none.
  const nlohmann::json* find(const nlohmann::json& object, std::string_view name,
                             const std::string& key) const;
  const nlohmann::json& object(const nlohmann::json& value, const std::string& key) const;
  const nlohmann::json& array(const nlohmann::json& value, const std::string& key) const;
  int integer(const nlohmann::json& value, const std::string& key) const;
  long long integer64(const nlohmann::json& value, const std::string& key) const;
  double number(const nlohmann::json& value, const std::string& key) const;
  bool boolean(const nlohmann::json& value, const std::string& key) const;
  std::string string(const nlohmann::json& value, const std::string& key) const;
  // `value` must be the string `expected` ("format": "mars-plan"); `hint` ends the message.
  void expect_string(const nlohmann::json& value, const std::string& key, std::string_view expected,
                     std::string_view hint = {}) const;

 private:
  std::string file_;
};

// Where the value at `key` starts in `text` (a byte offset); for a key that is missing,
// where its deepest existing parent starts. 0 when the text is not JSON.
std::size_t find_json_key(std::string_view text, std::string_view key);

// The same error, located at the line and column of its key in `text`.
InputError locate_json_error(const JsonKeyError& error, std::string_view text);

// Parses `text` (errors located as parse_json_text) and returns read(json); a JsonKeyError
// thrown by `read` comes out located at its key's line and column.
template <typename Read>
auto read_json_text(const std::string& text, const std::string& file, Read&& read) {
  const nlohmann::json json = parse_json_text(text, file);
  try {
    return read(json);
  } catch (const JsonKeyError& e) {
    throw locate_json_error(e, text);
  } catch (const nlohmann::json::exception& e) {
    // A value a reader took without checking its type: still bad input, in this file (the
    // readers check each key; this is the net under one that does not).
    throw InputError::in_file(file, std::string("a value of the wrong type: ") + e.what());
  }
}

}  // namespace mars
