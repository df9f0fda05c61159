#include "parser/reader.h"

#include <fmt/format.h>

#include <charconv>
#include <iterator>

namespace mars::pddl {

namespace {

bool is_comparison(std::string_view s) { return s == "<" || s == ">" || s == "<=" || s == ">="; }
bool is_numeric_effect(std::string_view s) {
  return s == "decrease" || s == "assign" || s == "scale-up" || s == "scale-down";
}
bool is_arithmetic(std::string_view s) { return s == "+" || s == "-" || s == "*" || s == "/"; }
bool is_name(std::string_view s) { return !s.empty() && s[0] != '?' && s[0] != ':' && s != "-"; }
bool is_variable(std::string_view s) { return s.size() >= 2 && s[0] == '?'; }

constexpr std::string_view kSupported[] = {
    ":strips", ":typing", ":negative-preconditions",
    ":negation",  // Fast Downward's name for it
    ":disjunctive-preconditions", ":equality", ":existential-preconditions",
    ":universal-preconditions", ":quantified-preconditions", ":conditional-effects", ":adl",
    ":action-costs",
    // PDDL 2.1: read; what mars cannot do is refused
    // where it is used (parser/durative.cpp), as FD
    // reads requirements a domain does not use
    ":durative-actions", ":duration-inequalities", ":continuous-effects", ":timed-initial-literals",
    ":numeric-fluents", ":fluents", ":multi-agent", ":unfactored-privacy", ":factored-privacy"};

// Refused on purpose, with the reason shown to the user.
struct Refused {
  std::string_view name;
  std::string_view what;
};
constexpr Refused kRefused[] = {
    {":derived-predicates", "derived predicates"},
    {":object-fluents", "object fluents"},
    {":time", "continuous time"},
    {":preferences", "preferences"},
    {":constraints", "trajectory constraints"},
};

}  // namespace

Reader::Reader(const SourceFile& source) : source_(source), lexer_(source, &notes_) {
  if (at_end())
    source_.fail({1, 1}, source.text().empty()
                             ? "empty file: expected '(define ...)'"
                             : "no PDDL in the file (only blanks and comments): expected "
                               "'(define ...)'");
}

void Reader::fill(size_t count) const {
  while (filled_ < count) {
    window_[(first_ + filled_) % kLookahead] = lexer_.next();
    ++filled_;
  }
}

const Token& Reader::peek(size_t ahead) const {
  fill(ahead + 1);
  return window_[(first_ + ahead) % kLookahead];
}

Token Reader::next() {
  fill(1);
  Token t = window_[first_];
  if (t.kind != Token::Kind::End) {  // End stays in front for ever
    first_ = (first_ + 1) % kLookahead;
    --filled_;
  }
  return t;
}

bool Reader::at_list_of(std::string_view word) const {
  return at_lparen() && peek(1).kind == Token::Kind::Symbol && peek(1).text == word;
}

std::string Reader::describe(const Token& token) {
  switch (token.kind) {
    case Token::Kind::LParen:
      return "found '('";
    case Token::Kind::RParen:
      return "found ')'";
    case Token::Kind::End:
      return "found the end of the file";
    case Token::Kind::Symbol:
      break;
  }
  return fmt::format("found '{}'", token.text);
}

void Reader::fail_here(const std::string& message) const { fail_at(peek(), message); }

void Reader::fail_at(const Token& token, const std::string& message) const {
  source_.fail(token.location(), message);
}

void Reader::expect_lparen(std::string_view what) {
  if (!at_lparen()) fail_here(fmt::format("expected '(' to open {}, {}", what, describe(peek())));
  next();
}

void Reader::expect_rparen(std::string_view what) {
  if (!at_rparen()) fail_here(fmt::format("expected ')' to close {}, {}", what, describe(peek())));
  next();
}

Token Reader::expect_symbol(std::string_view what) {
  if (peek().kind != Token::Kind::Symbol)
    fail_here(fmt::format("expected {}, {}", what, describe(peek())));
  return next();
}

std::string Reader::expect_name(std::string_view what) {
  const Token t = expect_symbol(what);
  if (!is_name(t.text)) fail_at(t, fmt::format("expected {} (a name), {}", what, describe(t)));
  return std::string(t.text);
}

std::string Reader::expect_variable(std::string_view what) {
  const Token t = expect_symbol(what);
  if (!is_variable(t.text))
    fail_at(t, fmt::format("expected {} (a ?variable), {}", what, describe(t)));
  return std::string(t.text);
}

void Reader::expect_keyword(std::string_view keyword, std::string_view what) {
  if (peek().kind != Token::Kind::Symbol || peek().text != keyword)
    fail_here(fmt::format("expected '{}' in {}, {}", keyword, what, describe(peek())));
  next();
}

double Reader::expect_number(std::string_view what) {
  const Token t = expect_symbol(what);
  double value = 0;
  const char* begin = t.text.data();
  const char* end = begin + t.text.size();
  auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end)
    fail_at(t, fmt::format("expected {} (a number), {}", what, describe(t)));
  return value;
}

void Reader::skip_list() {
  if (!at_lparen()) return;
  int depth = 0;
  do {  // the lexer fails at the end of the file inside a list
    const Token t = next();
    if (t.kind == Token::Kind::LParen) ++depth;
    if (t.kind == Token::Kind::RParen) --depth;
    if (t.kind == Token::Kind::End) return;
  } while (depth > 0);
}

std::vector<TypedName> Reader::typed_list(bool variables, std::string_view what, bool* typed,
                                          bool stop_at_lparen) {
  std::vector<TypedName> out;
  size_t untyped_from = 0;  // names since the last '-' still waiting for their type
  while (!at_rparen() && !(stop_at_lparen && at_lparen())) {
    if (at_end()) fail_here(fmt::format("unexpected end of file in {}", what));
    if (peek().kind == Token::Kind::Symbol && peek().text == "-") {
      const Token dash = next();
      if (untyped_from == out.size())  // Fast Downward reads `- type` alone as no names
        notes_.note("dash-alone", dash.location(),
                    fmt::format("'-' without a name before it in {} is ignored, as Fast "
                                "Downward does",
                                what));
      if (typed) *typed = true;
      std::vector<std::string> types;
      if (at_list_of("either")) {
        next();
        next();
        while (!at_rparen()) types.push_back(expect_name("a type in (either ...)"));
        if (types.empty()) fail_here("'(either)' names no type");
        next();
      } else if (at_rparen() || at_end()) {
        fail_here(fmt::format("expected a type after '-' in {}, {}", what, describe(peek())));
      } else {
        types.push_back(expect_name(fmt::format("a type after '-' in {}", what)));
      }
      for (size_t k = untyped_from; k < out.size(); ++k) out[k].types = types;
      untyped_from = out.size();
      continue;
    }
    const Token& t = peek();
    const bool fits =
        t.kind == Token::Kind::Symbol && (variables ? is_variable(t.text) : is_name(t.text));
    if (!fits) {  // fails with the precise message
      if (variables) expect_variable(fmt::format("a parameter in {}", what));
      expect_name(fmt::format("a name in {}", what));
    }
    TypedName& item = out.emplace_back();
    item.location = t.location();
    item.name = std::string(t.text);
    next();
  }
  for (size_t k = untyped_from; k < out.size(); ++k) out[k].types = {"object"};
  return out;
}

Term Reader::term(std::string_view what) {
  const Token t = peek();
  Term out;
  out.location = t.location();
  if (t.kind != Token::Kind::Symbol)
    fail_here(fmt::format("expected a term (a name or ?variable) in {}, {}", what, describe(t)));
  if (t.text[0] == '?') {
    out.kind = Term::Kind::Variable;
    out.name = expect_variable(fmt::format("a term in {}", what));
  } else {
    out.kind = Term::Kind::Constant;
    out.name = expect_name(fmt::format("a term in {}", what));
  }
  return out;
}

Atom Reader::atom_body(Location open, std::string_view what) {
  Atom out;
  out.location = open;
  const Token name = peek();
  if (name.kind != Token::Kind::Symbol)
    fail_here(fmt::format("expected a predicate name in {}, {}", what, describe(name)));
  if (!is_name(name.text)) expect_name(fmt::format("a predicate name in {}", what));  // fails
  out.predicate = std::string(next().text);
  // The hot path of large problem files: no message is formatted unless a term is bad.
  scratch_.clear();
  while (!at_rparen()) {
    const Token& t = peek();
    if (t.kind == Token::Kind::Symbol && (is_name(t.text) || is_variable(t.text))) {
      Term& term = scratch_.emplace_back();
      term.kind = t.text[0] == '?' ? Term::Kind::Variable : Term::Kind::Constant;
      term.name = std::string(t.text);
      term.location = t.location();
      next();
    } else {
      term(fmt::format("'({} ...)'", out.predicate));  // fails with the precise message
    }
  }
  out.args.assign(std::make_move_iterator(scratch_.begin()),
                  std::make_move_iterator(scratch_.end()));
  next();
  return out;
}

Atom Reader::atom(std::string_view what) {
  if (!at_lparen())
    fail_here(fmt::format("expected an atom '(predicate ...)' in {}, {}", what, describe(peek())));
  const Token open = next();
  return atom_body(open.location(), what);
}

std::vector<TypedName> Reader::quantified_variables(std::string_view what) {
  expect_lparen(fmt::format("the variable list of {}", what));
  auto vars = typed_list(true, fmt::format("the variables of {}", what));
  next();
  return vars;
}

Condition Reader::condition(std::string_view what) {
  Condition out;
  out.location = location();
  if (!at_lparen())
    fail_here(fmt::format("expected a condition '(...)' in {}, {}", what, describe(peek())));
  const Token open = next();
  if (at_rparen()) {  // () is "true"
    next();
    out.kind = Condition::Kind::And;
    return out;
  }
  const Token head = peek();
  if (head.kind != Token::Kind::Symbol)
    fail_here(fmt::format("expected a predicate or a connective after '(' in {}, {}", what,
                          describe(head)));
  const std::string_view word = head.text;
  auto children_until_close = [&](std::string_view connective) {
    const std::string_view inside = connective == "and"   ? "'(and ...)'"
                                    : connective == "or"  ? "'(or ...)'"
                                    : connective == "not" ? "'(not ...)'"
                                                          : "'(imply ...)'";
    while (!at_rparen()) out.children.push_back(condition(inside));
    next();
  };
  if (word == "and" || word == "or") {
    next();
    out.kind = word == "and" ? Condition::Kind::And : Condition::Kind::Or;
    children_until_close(word);
  } else if (word == "not" || word == "imply") {
    next();
    out.kind = word == "not" ? Condition::Kind::Not : Condition::Kind::Imply;
    children_until_close(word);
    const size_t want = word == "not" ? 1 : 2;
    if (out.children.size() != want)
      fail_at(head, fmt::format("'{}' takes exactly {} condition{}, found {}", word, want,
                                want == 1 ? "" : "s", out.children.size()));
  } else if (word == "exists" || word == "forall") {
    next();
    out.kind = word == "exists" ? Condition::Kind::Exists : Condition::Kind::Forall;
    const bool exists = out.kind == Condition::Kind::Exists;
    out.variables = quantified_variables(exists ? "'exists'" : "'forall'");
    out.children.push_back(condition(exists ? "'(exists ...)'" : "'(forall ...)'"));
    if (!at_rparen())
      fail_here(
          fmt::format("'{}' takes one condition after its variables, {}", word, describe(peek())));
    next();
  } else if (word == "=") {
    next();
    out.kind = Condition::Kind::Equals;
    out.atom.predicate = "=";
    out.atom.location = open.location();
    while (!at_rparen()) {
      if (at_lparen())
        source_.unsupported(location(),
                            "numeric fluents are not supported: '=' compares a function term "
                            "(only :action-costs is supported)");
      out.atom.args.push_back(term("'(= ...)'"));
    }
    if (out.atom.args.size() != 2)
      fail_at(head, fmt::format("'=' takes exactly 2 terms, found {}", out.atom.args.size()));
    next();
  } else if (is_comparison(word)) {
    source_.unsupported(head.location(),
                        fmt::format("numeric fluents are not supported: comparison '{}' (only "
                                    ":action-costs is supported)",
                                    word));
  } else if (word == "when" || word == "increase" || is_numeric_effect(word)) {
    fail_at(head, fmt::format("'{}' is an effect, not a condition (in {})", word, what));
  } else {
    out.kind = Condition::Kind::Atom;
    out.atom = atom_body(open.location(), what);
  }
  return out;
}

NumericExpr Reader::numeric_expr(std::string_view what) {
  NumericExpr out;
  out.location = location();
  if (peek().kind == Token::Kind::Symbol && peek().text == "#t")
    source_.unsupported(location(),
                        fmt::format("continuous effects ('#t' in {}) are not supported", what));
  if (at_lparen()) {
    if (peek(1).kind == Token::Kind::Symbol && is_arithmetic(peek(1).text))
      source_.unsupported(peek(1).location(),
                          fmt::format("numeric fluents are not supported: arithmetic '{}' in "
                                      "{} (only :action-costs is supported)",
                                      peek(1).text, what));
    out.kind = NumericExpr::Kind::Function;
    out.function = atom(what);
    return out;
  }
  out.kind = NumericExpr::Kind::Number;
  out.number = expect_number(fmt::format("a number or a function term in {}", what));
  return out;
}

NumericExpr Reader::duration_expr(std::string_view what) {
  NumericExpr out;
  out.location = location();
  const Token& first = peek();
  if (first.kind == Token::Kind::Symbol) {
    if (first.text == "#t")
      source_.unsupported(first.location(),
                          fmt::format("continuous effects ('#t' in {}) are not supported", what));
    if (first.text == "?duration") fail_here(fmt::format("'?duration' cannot be part of {}", what));
    if (is_variable(first.text))
      fail_here(
          fmt::format("expected a number, a function term or arithmetic in {}, found the "
                      "variable '{}' (only function terms take variables)",
                      what, first.text));
    out.kind = NumericExpr::Kind::Number;
    out.number = expect_number(fmt::format("a number, a function term or arithmetic in {}", what));
    return out;
  }
  if (!at_lparen())
    fail_here(fmt::format("expected a number, a function term or arithmetic in {}, {}", what,
                          describe(first)));
  const Token head = peek(1);
  if (head.kind == Token::Kind::Symbol && is_arithmetic(head.text)) {
    next();
    next();
    out.kind = NumericExpr::Kind::Arithmetic;
    out.op = head.text[0];
    while (!at_rparen()) out.operands.push_back(duration_expr(what));
    next();
    const std::size_t n = out.operands.size();
    const bool fits = out.op == '-' ? n == 1 || n == 2 : out.op == '/' ? n == 2 : n >= 2;
    if (!fits)
      fail_at(head, fmt::format("'{}' takes {} operands, found {}", out.op,
                                out.op == '-'   ? "one or two"
                                : out.op == '/' ? "two"
                                                : "two or more",
                                n));
    return out;
  }
  out.kind = NumericExpr::Kind::Function;
  out.function = atom(what);
  return out;
}

TypedName Reader::agent_parameter(std::string_view context) {
  TypedName agent;
  agent.location = location();
  agent.name = expect_variable(fmt::format("the agent of {}", context));
  agent.types = {"object"};
  if (peek().kind == Token::Kind::Symbol && peek().text == "-") {
    next();
    agent.types.clear();
    if (at_list_of("either")) {
      next();
      next();
      while (!at_rparen()) agent.types.push_back(expect_name("a type in (either ...)"));
      next();
    } else {
      agent.types.push_back(expect_name(fmt::format("the agent type of {}", context)));
    }
  }
  return agent;
}

Effect Reader::effect(std::string_view what) {
  Effect out;
  out.location = location();
  if (!at_lparen())
    fail_here(fmt::format("expected an effect '(...)' in {}, {}", what, describe(peek())));
  const Token open = next();
  if (at_rparen()) {
    next();
    out.kind = Effect::Kind::And;
    return out;
  }
  const Token head = peek();
  if (head.kind != Token::Kind::Symbol)
    fail_here(
        fmt::format("expected a predicate or 'and', 'not', 'forall', 'when', 'increase' "
                    "after '(' in {}, {}",
                    what, describe(head)));
  const std::string_view word = head.text;
  if (word == "and") {
    next();
    out.kind = Effect::Kind::And;
    while (!at_rparen()) out.children.push_back(effect("'(and ...)'"));
    next();
  } else if (word == "not") {
    next();
    out.kind = Effect::Kind::Delete;
    if (!at_lparen())
      fail_here(fmt::format("'not' in an effect takes an atom, {}", describe(peek())));
    if (peek(1).kind == Token::Kind::Symbol) {
      const std::string_view inner = peek(1).text;
      if (inner == "and" || inner == "or" || inner == "not" || inner == "forall" ||
          inner == "when" || inner == "exists" || inner == "imply" || inner == "=")
        fail_at(peek(1), fmt::format("'not' in an effect takes an atom, found '({}'", inner));
    }
    out.atom = atom("'(not ...)'");
    if (!at_rparen()) fail_here(fmt::format("'not' takes exactly one atom, {}", describe(peek())));
    next();
  } else if (word == "forall") {
    next();
    out.kind = Effect::Kind::Forall;
    out.variables = quantified_variables("'forall'");
    out.children.push_back(effect("'(forall ...)'"));
    if (!at_rparen())
      fail_here(fmt::format("'forall' takes one effect after its variables, {}", describe(peek())));
    next();
  } else if (word == "when") {
    next();
    out.kind = Effect::Kind::When;
    out.condition.push_back(condition("'(when ...)'"));
    out.children.push_back(effect("'(when ...)'"));
    if (!at_rparen())
      fail_here(fmt::format("'when' takes one condition and one effect, {}", describe(peek())));
    next();
  } else if (word == "increase") {
    next();
    out.kind = Effect::Kind::Increase;
    if (!at_lparen())
      fail_here(fmt::format("expected '(total-cost)' after 'increase', {}", describe(peek())));
    out.target = atom("'increase'");
    if (out.target.predicate != "total-cost" || !out.target.args.empty())
      source_.unsupported(out.target.location,
                          fmt::format("numeric fluents are not supported: 'increase' of '{}' "
                                      "(only (increase (total-cost) ...) from :action-costs)",
                                      out.target.predicate));
    out.amount = numeric_expr("'increase'");
    if (!at_rparen())
      fail_here(fmt::format("'increase' takes a function and an amount, {}", describe(peek())));
    next();
  } else if (is_numeric_effect(word)) {
    source_.unsupported(head.location(),
                        fmt::format("numeric fluents are not supported: effect '{}' (only "
                                    "(increase (total-cost) ...) from :action-costs)",
                                    word));
  } else if (word == "or" || word == "exists" || word == "imply" || word == "=" ||
             is_comparison(word)) {
    fail_at(head, fmt::format("'{}' is a condition, not an effect (in {})", word, what));
  } else {
    out.kind = Effect::Kind::Add;
    out.atom = atom_body(open.location(), what);
  }
  return out;
}

std::vector<Requirement> Reader::requirements() {
  std::vector<Requirement> out;
  while (!at_rparen()) {
    const Token t = expect_symbol("a requirement such as ':strips'");
    bool known = false;
    for (std::string_view s : kSupported) known = known || s == t.text;
    if (!known) {
      for (const Refused& r : kRefused)
        if (r.name == t.text)
          source_.unsupported(t.location(),
                              fmt::format("requirement '{}' is not supported: mars does not "
                                          "plan with {}",
                                          t.text, r.what));
      fail_at(t, fmt::format("unknown requirement '{}'", t.text));
    }
    out.push_back({std::string(t.text), t.location()});
  }
  next();
  return out;
}

Token Reader::section_keyword(std::string_view what) {
  expect_lparen(what);
  const Token t = peek();
  if (t.kind != Token::Kind::Symbol || t.text[0] != ':')
    fail_here(
        fmt::format("expected a section keyword such as ':action' in {}, {}", what, describe(t)));
  return next();
}

}  // namespace mars::pddl
