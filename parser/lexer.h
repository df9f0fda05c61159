// PDDL tokens: '(' ')' and symbols, lower-cased, with their line and column, handed out
// one at a time in a single pass over the text (no token array: a large problem file
// costs no memory per token). The lexer also refuses what no parser should see: binary
// data, a stray ')', nesting deeper than kMaxNestingDepth, and the end of the file inside
// a list (reported at the '(' left open), so the parser's recursion depth is bounded and
// it never meets the end of the file inside a list. As Fast Downward's tokenizer, it ends a
// name at a '?' (`(aircraft?a)` is `(aircraft ?a)`), noting that leniency.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "parser/leniencies.h"
#include "parser/source.h"

namespace mars::pddl {

struct Token {
  enum class Kind : std::uint8_t { LParen, RParen, Symbol, End };
  Kind kind = Kind::End;
  int line = 0;
  int column = 0;
  std::string_view text;  // lower-cased; stays valid as long as the Lexer lives
  Location location() const { return {line, column}; }
};

class Lexer {
 public:
  // Throws InputError for a file with a NUL byte. Leniencies go to `notes` when given.
  explicit Lexer(const SourceFile& source, Leniencies* notes = nullptr);
  // End at the end, again and again. Throws InputError for a control byte, a stray ')',
  // too deep a nesting, or the end of the file with lists open.
  Token next();

 private:
  void note_split(size_t begin, size_t pos);

  const SourceFile& source_;
  Leniencies* notes_;
  std::string_view text_;            // the original text
  std::unique_ptr<char[]> lowered_;  // lower-cased symbol bytes, at the same offsets
  size_t pos_ = 0;
  int line_ = 1;
  size_t line_start_ = 0;
  std::vector<Location> open_;  // the '(' not closed yet
};

}  // namespace mars::pddl
