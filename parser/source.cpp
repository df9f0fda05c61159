#include "parser/source.h"

#include <fmt/format.h>

#include "core/utf8.h"

namespace mars::pddl {

std::string SourceFile::line_text(int line) const {
  if (line <= 0) return {};
  size_t begin = 0;
  for (int l = 1; l < line; ++l) {
    const size_t nl = text_.find('\n', begin);
    if (nl == std::string_view::npos) return {};
    begin = nl + 1;
  }
  size_t end = text_.find('\n', begin);
  if (end == std::string_view::npos) end = text_.size();
  std::string out(text_.substr(begin, end - begin));
  if (!out.empty() && out.back() == '\r') out.pop_back();
  // Control bytes would garble the terminal (binary input), bytes that are not UTF-8 would
  // make the message no text: show them as '?'.
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 && c != '\t') c = '?';
  return with_invalid_utf8_replaced(out);
}

std::string SourceFile::locate(Location where, const std::string& message) const {
  std::string out = file_.empty() ? std::string("<input>") : file_;
  if (where.line > 0) {
    out += fmt::format(":{}", where.line);
    if (where.column > 0) out += fmt::format(":{}", where.column);
  }
  return out + ": " + message;
}

InputError SourceFile::error(Location where, const std::string& message) const {
  SourceLocation loc{file_, where.line, where.column};
  return InputError(loc, message, render_diagnostic(loc, message, line_text(where.line)));
}

void SourceFile::fail(Location where, const std::string& message) const {
  throw error(where, message);
}

void SourceFile::unsupported(Location where, const std::string& message) const {
  SourceLocation loc{file_, where.line, where.column};
  throw UnsupportedError(render_diagnostic(loc, message, line_text(where.line)));
}

}  // namespace mars::pddl
