#include "parser/source.h"

#include <fmt/format.h>

#include <algorithm>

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
  // Control bytes would garble the terminal (binary input): show them as '?'.
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 && c != '\t') c = '?';
  return out;
}

std::string SourceFile::locate(Location where, const std::string& message) const {
  std::string out = file_.empty() ? std::string("<input>") : file_;
  if (where.line > 0) {
    out += fmt::format(":{}", where.line);
    if (where.column > 0) out += fmt::format(":{}", where.column);
  }
  return out + ": " + message;
}

namespace {

// The diagnostic with the source line; a long line (a generated or minified file) is cut
// to a window around the column, so the caret still points at the token.
std::string render(const SourceLocation& loc, const std::string& message, std::string line) {
  constexpr int kBefore = 60, kWidth = 120;
  if (loc.column <= 0 || static_cast<int>(line.size()) <= kWidth)
    return render_diagnostic(loc, message, line);
  const int from = std::max(0, loc.column - 1 - kBefore);
  std::string window = (from > 0 ? "..." : "") + line.substr(from, kWidth) +
                       (from + kWidth < static_cast<int>(line.size()) ? "..." : "");
  const int caret = loc.column - 1 - from + (from > 0 ? 3 : 0);
  std::string pad;
  for (int i = 0; i < caret && i < static_cast<int>(window.size()); ++i)
    pad += window[i] == '\t' ? '\t' : ' ';
  return render_diagnostic(loc, message) + fmt::format("\n  {}\n  {}^", window, pad);
}

}  // namespace

InputError SourceFile::error(Location where, const std::string& message) const {
  SourceLocation loc{file_, where.line, where.column};
  return InputError(loc, message, render(loc, message, line_text(where.line)));
}

void SourceFile::fail(Location where, const std::string& message) const {
  throw error(where, message);
}

void SourceFile::unsupported(Location where, const std::string& message) const {
  SourceLocation loc{file_, where.line, where.column};
  throw UnsupportedError(render(loc, message, line_text(where.line)));
}

}  // namespace mars::pddl
