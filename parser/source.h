// A PDDL source file kept for messages: every parser and check error points at a token
// with file:line:column, the offending line and a caret (core/error.h render_diagnostic).
#pragma once

#include <string>
#include <string_view>

#include "core/error.h"
#include "parser/ast.h"

namespace mars::pddl {

class SourceFile {
 public:
  // `text` may be empty when the source is not at hand: messages then omit the line.
  SourceFile(std::string file, std::string_view text) : file_(std::move(file)), text_(text) {}
  const std::string& file() const { return file_; }
  std::string_view text() const { return text_; }
  std::string line_text(int line) const;  // without the newline; "" when out of range

  // "file:line:col: message", the form of a warning.
  std::string locate(Location where, const std::string& message) const;
  [[noreturn]] void fail(Location where, const std::string& message) const;
  // Exit 34: a construct mars refuses on purpose, located like an input error.
  [[noreturn]] void unsupported(Location where, const std::string& message) const;
  InputError error(Location where, const std::string& message) const;

 private:
  std::string file_;
  std::string_view text_;
};

}  // namespace mars::pddl
