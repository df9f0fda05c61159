#include "parser/durative.h"

#include <fmt/format.h>

#include <optional>

namespace mars::pddl {

namespace {

enum class When { Start, OverAll, End };

const char* label(When when) {
  switch (when) {
    case When::Start:
      return "at start";
    case When::OverAll:
      return "over all";
    case When::End:
      return "at end";
  }
  return "?";
}

struct Timed {
  When when;
  Condition condition;
};

bool is_numeric_effect(std::string_view s) {
  return s == "increase" || s == "decrease" || s == "assign" || s == "scale-up" ||
         s == "scale-down";
}

// At `(at start`, `(at end` or `(over all`: which one; nullopt anywhere else.
std::optional<When> timed_head(const Reader& in) {
  if (!in.at_lparen()) return std::nullopt;
  const Token a = in.peek(1), b = in.peek(2);
  if (a.kind != Token::Kind::Symbol || b.kind != Token::Kind::Symbol) return std::nullopt;
  if (a.text == "at" && b.text == "start") return When::Start;
  if (a.text == "at" && b.text == "end") return When::End;
  if (a.text == "over" && b.text == "all") return When::OverAll;
  return std::nullopt;
}

Condition and_of(std::vector<Condition> parts, Location at) {
  if (parts.size() == 1) return std::move(parts.front());
  Condition out;
  out.kind = Condition::Kind::And;
  out.location = at;
  out.children = std::move(parts);
  return out;
}

Effect and_of(std::vector<Effect> parts, Location at) {
  if (parts.size() == 1) return std::move(parts.front());
  Effect out;
  out.kind = Effect::Kind::And;
  out.location = at;
  out.children = std::move(parts);
  return out;
}

class DurativeReader {
 public:
  DurativeReader(Reader& in, std::string context) : in_(in), context_(std::move(context)) {}

  // At '(' of a list that should be `expected`: false after consuming an empty `()`.
  bool nonempty_list(std::string_view expected, std::string_view what) {
    if (!in_.at_lparen())
      in_.fail_here(
          fmt::format("expected {} in {}, {}", expected, what, Reader::describe(in_.peek())));
    if (in_.peek(1).kind != Token::Kind::RParen) return true;
    in_.next();
    in_.next();
    return false;
  }

  // A da-GD: `()`, `(and ...)`, `(forall (vars) da-GD)` or a timed condition.
  void conditions(std::string_view what, std::vector<Timed>& out) {
    const Location open = in_.location();
    if (!nonempty_list("a timed condition '(at start ...)', '(over all ...)' or '(at end ...)'",
                       what))
      return;
    if (const auto when = timed_head(in_)) {
      in_.next();
      in_.next();
      in_.next();
      Condition c = in_.condition(fmt::format("'({} ...)' of {}", label(*when), context_));
      in_.expect_rparen(fmt::format("'({} ...)' (it takes one condition)", label(*when)));
      out.push_back({*when, std::move(c)});
      return;
    }
    if (in_.at_list_of("and")) {
      in_.next();
      in_.next();
      while (!in_.at_rparen()) conditions(what, out);
      in_.next();
      return;
    }
    if (in_.at_list_of("forall")) {
      in_.next();
      in_.next();
      std::vector<TypedName> vars = in_.quantified_variables("'forall'");
      std::vector<Timed> inner;
      conditions(what, inner);
      in_.expect_rparen("'(forall ...)' (it takes one condition after its variables)");
      for (Timed& t : inner) {
        Condition f;
        f.kind = Condition::Kind::Forall;
        f.location = open;
        f.variables = vars;
        f.children.push_back(std::move(t.condition));
        out.push_back({t.when, std::move(f)});
      }
      return;
    }
    const Token head = in_.peek(1);
    in_.fail_at(head.kind == Token::Kind::Symbol ? head : in_.peek(),
                fmt::format("expected '(at start ...)', '(over all ...)' or '(at end ...)' in {} "
                            "(a durative action says when each condition must hold), {}",
                            what, Reader::describe(head)));
  }

  // A da-effect: `()`, `(and ...)`, `(forall (vars) da-effect)`, `(when da-GD timed-effect)`
  // or a timed effect; the parts go to `start` and `end`.
  void effects(std::string_view what, std::vector<Effect>& start, std::vector<Effect>& end) {
    const Location open = in_.location();
    if (!nonempty_list("a timed effect '(at start ...)' or '(at end ...)'", what)) return;
    if (const auto when = timed_head(in_)) {
      if (*when == When::OverAll)
        in_.fail_at(in_.peek(1),
                    fmt::format("'over all' is a condition, not an effect (in {})", what));
      in_.next();
      in_.next();
      in_.next();
      Effect e = in_.effect(fmt::format("'({} ...)' of {}", label(*when), context_));
      in_.expect_rparen(fmt::format("'({} ...)' (it takes one effect)", label(*when)));
      (*when == When::Start ? start : end).push_back(std::move(e));
      return;
    }
    if (in_.at_list_of("and")) {
      in_.next();
      in_.next();
      while (!in_.at_rparen()) effects(what, start, end);
      in_.next();
      return;
    }
    if (in_.at_list_of("forall")) {
      in_.next();
      in_.next();
      std::vector<TypedName> vars = in_.quantified_variables("'forall'");
      std::vector<Effect> inner_start, inner_end;
      effects(what, inner_start, inner_end);
      in_.expect_rparen("'(forall ...)' (it takes one effect after its variables)");
      for (auto [parts, into] : {std::pair{&inner_start, &start}, std::pair{&inner_end, &end}}) {
        if (parts->empty()) continue;
        Effect f;
        f.kind = Effect::Kind::Forall;
        f.location = open;
        f.variables = vars;
        f.children.push_back(and_of(std::move(*parts), open));
        into->push_back(std::move(f));
      }
      return;
    }
    if (in_.at_list_of("when")) {
      in_.next();
      const Token head = in_.next();
      std::vector<Timed> conds;
      conditions("the condition of 'when'", conds);
      std::vector<Effect> when_start, when_end;
      effects("the effect of 'when'", when_start, when_end);
      in_.expect_rparen("'(when ...)' (it takes one condition and one effect)");
      if (when_start.empty() && when_end.empty()) return;
      const When effect_time = when_start.empty() ? When::End : When::Start;
      bool same_time = when_start.empty() || when_end.empty();
      for (const Timed& c : conds) same_time = same_time && c.when == effect_time;
      if (!same_time)
        in_.source().unsupported(
            head.location(),
            fmt::format("a conditional effect whose condition and effect are not both at start "
                        "or both at end (in {}) is not supported",
                        context_));
      std::vector<Condition> parts;
      for (Timed& c : conds) parts.push_back(std::move(c.condition));
      Effect w;
      w.kind = Effect::Kind::When;
      w.location = open;
      w.condition.push_back(and_of(std::move(parts), open));
      w.children.push_back(
          and_of(std::move(effect_time == When::Start ? when_start : when_end), open));
      (effect_time == When::Start ? start : end).push_back(std::move(w));
      return;
    }
    const Token head = in_.peek(1);
    if (head.kind == Token::Kind::Symbol && is_numeric_effect(head.text)) {
      // A numeric effect outside 'at start'/'at end' is continuous when it uses #t.
      in_.next();  // past '(': scan the list to its ')'
      int depth = 1;
      do {
        const Token t = in_.next();
        if (t.kind == Token::Kind::LParen) ++depth;
        if (t.kind == Token::Kind::RParen) --depth;
        if (t.kind == Token::Kind::Symbol && t.text == "#t")
          in_.source().unsupported(
              t.location(), fmt::format("continuous effects ('{}' with #t in {}) are not supported",
                                        head.text, context_));
        if (t.kind == Token::Kind::End) break;
      } while (depth > 0);
      in_.source().unsupported(
          head.location(),
          fmt::format("numeric fluents are not supported: effect '{}' in {} (and a numeric "
                      "effect of a durative action needs 'at start' or 'at end' around it)",
                      head.text, context_));
    }
    in_.fail_at(head.kind == Token::Kind::Symbol ? head : in_.peek(),
                fmt::format("expected '(at start ...)' or '(at end ...)' in {} (a durative "
                            "action says when each effect happens), {}",
                            what, Reader::describe(head)));
  }

  // After ':duration': `(= ?duration E)`.
  void duration(DurativeAction& out) {
    out.duration_location = in_.location();
    if (in_.at_list_of("=")) {
      in_.next();
      in_.next();
      const Token v = in_.expect_symbol("'?duration' in '(= ?duration E)'");
      if (v.text != "?duration")
        in_.fail_at(v, fmt::format("expected '?duration' in '(= ?duration E)' of {}, {}", context_,
                                   Reader::describe(v)));
      out.duration = in_.duration_expr(fmt::format("the duration of {}", context_));
      in_.expect_rparen("'(= ?duration E)'");
      return;
    }
    if (in_.at_lparen() && in_.peek(1).kind == Token::Kind::Symbol) {
      const Token head = in_.peek(1);
      if (head.text == "<=" || head.text == ">=" || head.text == "<" || head.text == ">" ||
          head.text == "and")
        in_.source().unsupported(
            head.location(),
            fmt::format("duration inequalities ('{}' in the duration of {}, requirement "
                        "':duration-inequalities') are not supported: give the duration as "
                        "(= ?duration E)",
                        head.text, context_));
      if (timed_head(in_))
        in_.source().unsupported(
            head.location(),
            fmt::format("a duration constraint 'at start' or 'at end' (in {}) is not supported: "
                        "give the duration as (= ?duration E)",
                        context_));
    }
    in_.fail_here(fmt::format("expected '(= ?duration E)' after ':duration' in {}, {}", context_,
                              Reader::describe(in_.peek())));
  }

 private:
  Reader& in_;
  std::string context_;
};

}  // namespace

DurativeAction durative_action_section(Reader& in, const Token& keyword) {
  DurativeAction out;
  out.location = keyword.location();
  out.name = in.expect_name("the action name after ':durative-action'");
  const std::string context = fmt::format("durative action '{}'", out.name);
  DurativeReader reader(in, context);
  bool have_parameters = false, have_duration = false, have_condition = false, have_effect = false;
  std::vector<Timed> conditions;
  std::vector<Effect> start, end;
  Location condition_at = out.location, effect_at = out.location;
  while (!in.at_rparen()) {
    const Token key = in.expect_symbol(
        fmt::format("':parameters', ':duration', ':condition' or ':effect' in {}", context));
    auto once = [&](bool& seen) {
      if (seen) in.fail_at(key, fmt::format("'{}' given twice in {}", key.text, context));
      seen = true;
    };
    if (key.text == ":parameters") {
      once(have_parameters);
      in.expect_lparen(fmt::format("the parameter list of {}", context));
      out.parameters = in.typed_list(true, fmt::format("the parameters of {}", context));
      in.next();
    } else if (key.text == ":duration") {
      once(have_duration);
      reader.duration(out);
    } else if (key.text == ":condition") {
      once(have_condition);
      condition_at = in.location();
      reader.conditions(fmt::format("the condition of {}", context), conditions);
    } else if (key.text == ":effect") {
      once(have_effect);
      effect_at = in.location();
      reader.effects(fmt::format("the effect of {}", context), start, end);
    } else if (key.text == ":agent") {
      if (out.agent) in.fail_at(key, fmt::format("':agent' given twice in {}", context));
      out.agent = in.agent_parameter(context);
    } else if (key.text == ":precondition") {
      in.fail_at(key, fmt::format("a durative action has ':condition', not ':precondition' (in "
                                  "{})",
                                  context));
    } else {
      in.fail_at(key, fmt::format("unknown key '{}' in {} (expected ':parameters', ':duration', "
                                  "':condition' or ':effect')",
                                  key.text, context));
    }
  }
  if (!have_duration)
    in.fail_here(
        fmt::format("{} has no ':duration' (expected ':duration (= ?duration E)')", context));
  in.next();
  std::vector<Condition> at_start, over_all, at_end;
  for (Timed& t : conditions)
    (t.when == When::Start ? at_start
     : t.when == When::End ? at_end
                           : over_all)
        .push_back(std::move(t.condition));
  // Each part is an And (empty when the action has none), as the AST promises.
  auto conjunction = [&](std::vector<Condition> parts) {
    Condition c;
    c.kind = Condition::Kind::And;
    c.location = condition_at;
    c.children = std::move(parts);
    return c;
  };
  out.at_start = conjunction(std::move(at_start));
  out.over_all = conjunction(std::move(over_all));
  out.at_end = conjunction(std::move(at_end));
  auto effect_conjunction = [&](std::vector<Effect> parts) {
    Effect e;
    e.kind = Effect::Kind::And;
    e.location = effect_at;
    e.children = std::move(parts);
    return e;
  };
  out.start_effect = effect_conjunction(std::move(start));
  out.end_effect = effect_conjunction(std::move(end));
  return out;
}

}  // namespace mars::pddl
