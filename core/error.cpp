#include "core/error.h"

#include <fmt/format.h>

namespace mars {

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
  if (!source_line.empty() && where.column > 0) {
    // Tabs are kept in the padding so the caret lines up under the column in a terminal.
    std::string pad;
    for (int i = 0; i + 1 < where.column && i < static_cast<int>(source_line.size()); ++i)
      pad += source_line[i] == '\t' ? '\t' : ' ';
    out += fmt::format("\n  {}\n  {}^", source_line, pad);
  }
  return out;
}

}  // namespace mars
