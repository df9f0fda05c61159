// One error hierarchy for all of mars: every error knows its exit code, and `main` catches
// `mars::Error` once, so destructors run and no half-written file is left behind.
#pragma once

#include <stdexcept>
#include <string>

#include "core/exit_code.h"

namespace mars {

// `text` with each byte that is not UTF-8 replaced by '?' (core/utf8.h).
std::string as_text(const std::string& text);

class Error : public std::runtime_error {
 public:
  // The message is made text: a byte that is not UTF-8 (quoted from bad input) becomes '?',
  // so a message can go into JSON (an answer's "error", a help answer's "reason").
  Error(ExitCode code, const std::string& message);
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

// Where in a text file something went wrong; line and column are 1-based, 0 = unknown.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
};

// Bad input (exit 31). what() is the full message, already formatted for the user as
// "file:line:column: error: message" plus, where the source is known, the offending line
// and a caret under the column.
class InputError : public Error {
 public:
  InputError(SourceLocation where, std::string message, std::string rendered)
      : Error(ExitCode::BadInput, rendered), where_(std::move(where)), message_(as_text(message)) {}
  // A JSON or state error: `key` names the offending key or atom.
  static InputError in_file(const std::string& file, const std::string& message);

  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }  // without location prefix

 private:
  SourceLocation where_;
  std::string message_;
};

// A feature mars refuses on purpose (exit 34), e.g. numeric fluents.
class UnsupportedError : public Error {
 public:
  explicit UnsupportedError(std::string message)
      : Error(ExitCode::Unsupported, std::move(message)) {}
};

// A broker or a peer that could not be reached (exit 35): the input was fine, the network
// was not, so a retry later may succeed.
class UnavailableError : public Error {
 public:
  explicit UnavailableError(std::string message)
      : Error(ExitCode::Unavailable, std::move(message)) {}
};

// The broker did not accept this party's credentials, or another party of the same name is
// alive in the team (exit 37): trying again will not help until someone changes something.
class RefusedError : public Error {
 public:
  explicit RefusedError(std::string message) : Error(ExitCode::Refused, std::move(message)) {}
};

class UsageError : public Error {
 public:
  explicit UsageError(std::string message) : Error(ExitCode::BadUsage, std::move(message)) {}
};

class InternalError : public Error {
 public:
  explicit InternalError(std::string message)
      : Error(ExitCode::InternalError, std::move(message)) {}
};

// Formats "file:line:column: error: message" and, when `source_line` is not empty, that
// line (a window of it around `column` when it is long) and a caret under `column`.
std::string render_diagnostic(const SourceLocation& where, const std::string& message,
                              const std::string& source_line = {});

}  // namespace mars
