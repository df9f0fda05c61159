// PDDL tokens: '(' ')' and symbols, lower-cased, with their line and column. The lexer
// also proves the parentheses balanced and the nesting bounded, so the parser after it
// never meets end of file inside a list and its recursion depth is limited.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "parser/source.h"

namespace mars::pddl {

struct Token {
  enum class Kind : std::uint8_t { LParen, RParen, Symbol, End };
  Kind kind = Kind::End;
  int line = 0;
  int column = 0;
  std::string_view text;  // lower-cased; points into TokenStream::lowered
  std::uint32_t close = 0;  // LParen: index of its matching RParen
  Location location() const { return {line, column}; }
};

struct TokenStream {
  std::vector<char> lowered;  // the whole text lower-cased once (no per-token copies)
  std::vector<Token> tokens;  // ends with one End token
};

// Throws InputError for an empty or binary file, a stray ')', an unterminated list or
// nesting deeper than kMaxNestingDepth.
TokenStream lex(const SourceFile& source);

}  // namespace mars::pddl
