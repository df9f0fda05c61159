#include "parser/lexer.h"

#include <fmt/format.h>

#include <vector>

#include "core/utf8.h"
#include "parser/parser.h"

namespace mars::pddl {

namespace {

size_t skip_bom(std::string_view text) {
  return text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
}

}  // namespace

namespace {

// Byte classes for the one pass over the raw text.
enum : unsigned char {
  kPlain,
  kUpper,
  kSpace,
  kNewline,
  kSemicolon,
  kOpen,
  kClose,
  kControl,
  kQuestion
};

struct ByteClasses {
  unsigned char of[256];
  constexpr ByteClasses() : of() {
    for (int c = 0; c < 256; ++c) {
      unsigned char k = kPlain;
      if (c >= 'A' && c <= 'Z')
        k = kUpper;
      else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v')
        k = kSpace;
      else if (c == '\n')
        k = kNewline;
      else if (c == ';')
        k = kSemicolon;
      else if (c == '(')
        k = kOpen;
      else if (c == ')')
        k = kClose;
      else if (c == '?')
        k = kQuestion;
      else if (c < 0x20 || c == 0x7f)
        k = kControl;
      of[c] = k;
    }
  }
};
constexpr ByteClasses kClasses;

[[noreturn]] void fail_control(const SourceFile& source, Location at, unsigned char c) {
  if (c == 0) source.fail(at, "not a text file: NUL byte (binary data?)");
  source.fail(at, fmt::format("not a text file: control byte 0x{:02x} (binary data?)", c));
}

}  // namespace

Lexer::Lexer(const SourceFile& source, Leniencies* notes)
    : source_(source),
      notes_(notes),
      text_(source.text()),
      lowered_(new char[source.text().size() + 1]) {
  // A NUL byte anywhere means binary data: say so before any syntax error it would cause.
  if (const size_t nul = text_.find('\0'); nul != std::string_view::npos) {
    int line = 1;
    size_t start = 0;
    for (size_t k = 0; k < nul; ++k)
      if (text_[k] == '\n') ++line, start = k + 1;
    fail_control(source, {line, static_cast<int>(nul - start) + 1}, 0);
  }
  // Names, comments and all: the PDDL text goes into plan.json (JSON: UTF-8) and its names
  // into every output, so a byte that is not UTF-8 is refused here, at its place.
  if (const auto bad = find_invalid_utf8(text_))
    source.fail({bad->line, bad->column}, bad->message);
  pos_ = line_start_ = skip_bom(text_);
}

Token Lexer::next() {
  // Locals, not members, in the loops: the stores into lowered_ could alias the members
  // and would force a reload of each on every byte.
  const char* s = text_.data();
  const size_t n = text_.size();
  size_t pos = pos_, line_start = line_start_;
  int line = line_;
  auto at = [&](size_t p) { return Location{line, static_cast<int>(p - line_start) + 1}; };
  unsigned char k = kSpace;
  for (;;) {
    while (pos < n) {
      k = kClasses.of[static_cast<unsigned char>(s[pos])];
      if (k == kNewline) {
        ++line;
        line_start = pos + 1;
      } else if (k != kSpace) {
        break;
      }
      ++pos;
    }
    if (pos < n && k == kSemicolon) {
      for (; pos < n && s[pos] != '\n'; ++pos)
        if (kClasses.of[static_cast<unsigned char>(s[pos])] == kControl)
          fail_control(source_, at(pos), static_cast<unsigned char>(s[pos]));
      continue;
    }
    break;
  }
  Token t;
  t.line = line;
  t.column = static_cast<int>(pos - line_start) + 1;
  line_ = line;
  line_start_ = line_start;
  if (pos >= n) {
    pos_ = pos;
    if (!open_.empty())
      source_.fail(open_.back(),
                   fmt::format("unterminated list: this '(' is not closed before the end of "
                               "the file ({} list{} open at the end)",
                               open_.size(), open_.size() == 1 ? "" : "s"));
    return t;  // End
  }
  if (k == kOpen) {
    if (open_.size() >= static_cast<size_t>(kMaxNestingDepth))
      source_.fail(t.location(),
                   fmt::format("lists nested deeper than {} levels", kMaxNestingDepth));
    open_.push_back(t.location());
    t.kind = Token::Kind::LParen;
    t.text = "(";
    pos_ = pos + 1;
    return t;
  }
  if (k == kClose) {
    if (open_.empty()) source_.fail(t.location(), "unexpected ')' without a matching '('");
    open_.pop_back();
    t.kind = Token::Kind::RParen;
    t.text = ")";
    pos_ = pos + 1;
    return t;
  }
  const size_t begin = pos;
  char* low = lowered_.get();
  for (; pos < n; ++pos) {
    const unsigned char c = static_cast<unsigned char>(s[pos]);
    const unsigned char ck = kClasses.of[c];
    if (ck == kPlain) {
      low[pos] = static_cast<char>(c);
    } else if (ck == kUpper) {
      low[pos] = static_cast<char>(c - 'A' + 'a');
    } else if (ck == kQuestion) {
      if (pos > begin) {  // `name?var`: Fast Downward's tokenizer splits before '?'
        note_split(begin, pos);
        break;
      }
      low[pos] = static_cast<char>(c);
    } else if (ck == kControl) {
      fail_control(source_, at(pos), c);
    } else {
      break;
    }
  }
  pos_ = pos;
  t.kind = Token::Kind::Symbol;
  t.text = std::string_view(low + begin, pos - begin);
  return t;
}

void Lexer::note_split(size_t begin, size_t pos) {
  if (!notes_) return;
  size_t end = pos + 1;
  while (end < text_.size() && kClasses.of[static_cast<unsigned char>(text_[end])] <= kUpper) ++end;
  const Location at{line_, static_cast<int>(pos - line_start_) + 1};
  notes_->note("split-name", at,
               fmt::format("'{}' directly followed by '{}' is read as two names, as Fast "
                           "Downward reads it",
                           text_.substr(begin, pos - begin), text_.substr(pos, end - pos)));
}

}  // namespace mars::pddl
