#include "parser/lexer.h"

#include <fmt/format.h>

#include "parser/parser.h"

namespace mars::pddl {

namespace {

bool is_space(unsigned char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

bool ends_symbol(unsigned char c) { return is_space(c) || c == '(' || c == ')' || c == ';'; }

}  // namespace

TokenStream lex(const SourceFile& source) {
  const std::string_view text = source.text();
  TokenStream out;
  out.lowered.resize(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    out.lowered[i] = (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : text[i];
  }
  // A NUL byte anywhere means binary data: say so before any syntax error it would cause.
  if (const size_t nul = text.find('\0'); nul != std::string_view::npos) {
    int nul_line = 1;
    size_t nul_start = 0;
    for (size_t k = 0; k < nul; ++k)
      if (text[k] == '\n') ++nul_line, nul_start = k + 1;
    source.fail({nul_line, static_cast<int>(nul - nul_start) + 1},
                "not a text file: NUL byte (binary data?)");
  }
  out.tokens.reserve(text.size() / 4 + 2);
  std::vector<std::uint32_t> open;  // indices of unclosed '('
  const char* low = out.lowered.data();
  size_t i = 0;
  int line = 1;
  size_t line_start = 0;
  // A UTF-8 byte order mark is not content.
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") i = 3, line_start = 3;
  auto column = [&](size_t at) { return static_cast<int>(at - line_start) + 1; };
  auto check_text_byte = [&](size_t at) {
    const unsigned char c = static_cast<unsigned char>(text[at]);
    if ((c < 0x20 && !is_space(c)) || c == 0x7f)
      source.fail({line, column(at)},
                  fmt::format("not a text file: control byte 0x{:02x} (binary data?)", c));
  };
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++i;
      ++line;
      line_start = i;
    } else if (is_space(c)) {
      ++i;
    } else if (c == ';') {
      while (i < text.size() && text[i] != '\n') {
        check_text_byte(i);
        ++i;
      }
    } else if (c == '(') {
      if (open.size() >= static_cast<size_t>(kMaxNestingDepth))
        source.fail({line, column(i)},
                    fmt::format("lists nested deeper than {} levels", kMaxNestingDepth));
      open.push_back(static_cast<std::uint32_t>(out.tokens.size()));
      out.tokens.push_back({Token::Kind::LParen, line, column(i), {low + i, 1}, 0});
      ++i;
    } else if (c == ')') {
      if (open.empty()) source.fail({line, column(i)}, "unexpected ')' without a matching '('");
      out.tokens[open.back()].close = static_cast<std::uint32_t>(out.tokens.size());
      open.pop_back();
      out.tokens.push_back({Token::Kind::RParen, line, column(i), {low + i, 1}, 0});
      ++i;
    } else {
      const size_t begin = i;
      while (i < text.size() && !ends_symbol(static_cast<unsigned char>(text[i]))) {
        check_text_byte(i);
        ++i;
      }
      out.tokens.push_back(
          {Token::Kind::Symbol, line, column(begin), {low + begin, i - begin}, 0});
    }
  }
  if (!open.empty()) {
    const Token& t = out.tokens[open.back()];
    source.fail(t.location(),
                fmt::format("unterminated list: this '(' is not closed before the end of the "
                            "file ({} list{} open at the end)",
                            open.size(), open.size() == 1 ? "" : "s"));
  }
  if (out.tokens.empty())
    source.fail({1, 1}, text.empty() ? "empty file: expected '(define ...)'"
                                     : "no PDDL in the file (only blanks and comments): "
                                       "expected '(define ...)'");
  out.tokens.push_back({Token::Kind::End, line, column(i), {}, 0});
  return out;
}

}  // namespace mars::pddl
