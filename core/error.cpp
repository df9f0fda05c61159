#include "core/error.h"

#include <fmt/format.h>

#include "core/utf8.h"

namespace mars {

std::string as_text(const std::string& text) {
  return invalid_utf8_at(text) == std::string_view::npos ? text : with_invalid_utf8_replaced(text);
}

Error::Error(ExitCode code, const std::string& message)
    : std::runtime_error(as_text(message)), code_(code) {}

InputError InputError::in_file(const std::string& file, const std::string& message) {
  SourceLocation where{file, 0, 0};
  return InputError(where, message, render_diagnostic(where, message));
}

std::string render_diagnostic(const SourceLocation& where, const std::string& message,
                              const std::string& source_line) {
  std::string out = where.file.empty() ? std::string("<input>") : where.file;
  if (where.line > 0) {
    out += fmt::format(":{}", where.line);
    if (where.column > 0) out += fmt::format(":{}", where.column);
  }
  out += fmt::format(": error: {}", message);
  if (source_line.empty() || where.column <= 0) return out;
  // A long line (a generated or minified file) is cut to a window around the column, so
  // the caret still points at the token.
  constexpr std::size_t kBefore = 60, kWidth = 120;
  const std::size_t column = static_cast<std::size_t>(where.column) - 1;
  std::string shown = source_line;
  std::size_t caret = column;
  if (source_line.size() > kWidth) {
    const std::size_t from = column > kBefore ? column - kBefore : 0;
    shown = (from > 0 ? "..." : "") + source_line.substr(from, kWidth) +
            (from + kWidth < source_line.size() ? "..." : "");
    caret = column - from + (from > 0 ? 3 : 0);
  }
  // Tabs are kept in the padding so the caret lines up under the column in a terminal.
  std::string pad;
  for (std::size_t i = 0; i < caret && i < shown.size(); ++i) pad += shown[i] == '\t' ? '\t' : ' ';
  return out + fmt::format("\n  {}\n  {}^", shown, pad);
}

}  // namespace mars
