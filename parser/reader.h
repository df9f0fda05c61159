// The recursive-descent reader shared by the domain and the problem parser: a cursor over
// the token stream with "expect" helpers that fail at the offending token, and the
// grammar pieces both files use (typed lists, terms, conditions, effects, numbers).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "parser/ast.h"
#include "parser/lexer.h"
#include "parser/source.h"

namespace mars::pddl {

// Tokens come from the Lexer through a small look-ahead window: a `const Token&` from
// peek() is valid only until the next call to next(), so callers copy what they keep.
class Reader {
 public:
  explicit Reader(const SourceFile& source);

  const SourceFile& source() const { return source_; }
  const Token& peek(size_t ahead = 0) const;  // ahead < kLookahead
  Token next();
  bool at_lparen() const { return peek().kind == Token::Kind::LParen; }
  bool at_rparen() const { return peek().kind == Token::Kind::RParen; }
  bool at_end() const { return peek().kind == Token::Kind::End; }
  // '(' followed by the symbol `word`, e.g. "(and": does not consume.
  bool at_list_of(std::string_view word) const;
  Location location() const { return peek().location(); }

  void expect_lparen(std::string_view what);
  void expect_rparen(std::string_view what);
  Token expect_symbol(std::string_view what);
  std::string expect_name(std::string_view what);      // not ?var, not :keyword
  std::string expect_variable(std::string_view what);  // ?var
  void expect_keyword(std::string_view keyword, std::string_view what);
  double expect_number(std::string_view what);
  void skip_list();  // at '(' : past its ')'

  // Fast Downward's leniencies met so far (parser/leniencies.h).
  Leniencies& leniencies() { return notes_; }
  std::vector<std::string> rendered_leniencies() const { return notes_.render(source_); }

  [[noreturn]] void fail_here(const std::string& message) const;
  [[noreturn]] void fail_at(const Token& token, const std::string& message) const;
  // "found ')'", "found 'xyz'", "found end of file" for messages.
  static std::string describe(const Token& token);

  // `a b - t c - (either u v) d`, up to (not consuming) the closing ')'. `variables`
  // selects ?names. Untyped names get type "object"; `typed` is set when '-' appeared.
  // With `stop_at_lparen` it also stops before a '(' (MA-PDDL `(:private ...)` blocks).
  std::vector<TypedName> typed_list(bool variables, std::string_view what, bool* typed = nullptr,
                                    bool stop_at_lparen = false);
  Term term(std::string_view what);
  // At '(': (pred t1 .. tn), consumed.
  Atom atom(std::string_view what);
  Condition condition(std::string_view what);
  Effect effect(std::string_view what);
  NumericExpr numeric_expr(std::string_view what);
  // A duration's expression: a number, a function term, or (+ - * /) over those.
  NumericExpr duration_expr(std::string_view what);
  // MA-PDDL `:agent ?a - type`, after the keyword.
  TypedName agent_parameter(std::string_view context);
  // At '(': `(?x - t ...)` of a quantifier, consumed.
  std::vector<TypedName> quantified_variables(std::string_view what);
  // After "(:requirements": the keywords up to ')', consumed. Refuses (exit 34) those mars
  // does not support, fails on unknown ones.
  std::vector<Requirement> requirements();
  // At a section's '(' : the section keyword (":action"), after consuming "(" and it.
  Token section_keyword(std::string_view what);

 private:
  Atom atom_body(Location open, std::string_view what);  // after '(' : name terms ')'
  void fill(size_t count) const;

  static constexpr size_t kLookahead = 4;
  const SourceFile& source_;
  Leniencies notes_;  // before lexer_, which writes to it
  mutable Lexer lexer_;
  mutable Token window_[kLookahead];  // ring buffer
  mutable size_t first_ = 0, filled_ = 0;
  std::vector<Term> scratch_;  // an atom's terms, so its args are allocated once, exactly
};

}  // namespace mars::pddl
