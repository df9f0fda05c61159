// The problem file: (define (problem NAME) (:domain NAME) sections...).
#include <fmt/format.h>

#include "parser/parser.h"
#include "parser/reader.h"

namespace mars::pddl {

namespace {

void objects_section(Reader& in, Problem& problem) {
  while (!in.at_rparen()) {
    if (in.at_list_of(":private")) {
      // MA-PDDL: (:private [agent] obj - type ...): objects only that agent knows about.
      in.next();
      in.next();
      // Unfactored files name the agent first; factored ones (`obj - type` at once) do not.
      const bool names_agent = in.peek().kind == Token::Kind::Symbol &&
                               !(in.peek(1).kind == Token::Kind::Symbol && in.peek(1).text == "-");
      if (names_agent) in.expect_name("the agent name of ':private'");
      auto objs = in.typed_list(false, "':private' objects");
      problem.objects.insert(problem.objects.end(), objs.begin(), objs.end());
      in.next();
      continue;
    }
    if (in.at_lparen()) in.fail_here("expected an object name in ':objects', found '('");
    auto objs = in.typed_list(false, "':objects'", nullptr, true);
    problem.objects.insert(problem.objects.end(), objs.begin(), objs.end());
  }
  in.next();
}

void init_section(Reader& in, Problem& problem) {
  while (!in.at_rparen()) {
    if (!in.at_lparen())
      in.fail_here(fmt::format("expected a fact '(predicate ...)' in ':init', {}",
                               Reader::describe(in.peek())));
    const Token head = in.peek(1);
    if (head.kind == Token::Kind::Symbol && head.text == "=" &&
        in.peek(2).kind == Token::Kind::LParen) {
      FunctionValue value;
      value.location = in.location();
      in.next();
      in.next();
      value.function = in.atom("a function value '(= (f ...) number)' in ':init'");
      value.value = in.expect_number("the value in '(= (f ...) number)'");
      in.expect_rparen("'(= (f ...) number)'");
      problem.init_values.push_back(std::move(value));
      continue;
    }
    if (head.kind == Token::Kind::Symbol && head.text == "not") {
      const Location at = in.location();
      in.next();
      in.next();
      problem.init_false.push_back(in.atom("'(not ...)' in ':init'"));
      in.expect_rparen("'(not ...)' in ':init' (it takes one atom)");
      in.leniencies().note("init-not", at,
                           "'(not ...)' in ':init' is ignored, as Fast Downward does: facts "
                           "not listed are false");
      continue;
    }
    if (head.kind == Token::Kind::Symbol && head.text == "at" &&
        in.peek(2).kind == Token::Kind::Symbol && in.peek(3).kind == Token::Kind::LParen)
      in.source().unsupported(in.location(),
                              "timed initial literals '(at TIME (...))' are "
                              "not supported");
    // `(= a b)` lands here as an atom on "=": the checks refuse it with its location.
    problem.init.push_back(in.atom("':init'"));
  }
  in.next();
}

}  // namespace

Problem parse_problem(std::string_view text, const std::string& file) {
  SourceFile source(file, text);
  Reader in(source);
  Problem problem;
  problem.file = file;
  problem.location = in.location();
  in.expect_lparen("the problem definition");
  in.expect_keyword("define", "the problem definition '(define (problem NAME) ...)'");
  in.expect_lparen("'(problem NAME)'");
  if (in.peek().kind == Token::Kind::Symbol && in.peek().text == "domain")
    in.fail_here(
        "expected a problem file, found a domain definition '(domain ...)' "
        "(are the domain and the problem file swapped?)");
  in.expect_keyword("problem", "'(problem NAME)'");
  problem.name = in.expect_name("the problem name");
  in.expect_rparen("'(problem NAME)'");
  bool have_domain = false, have_init = false;
  while (!in.at_rparen()) {
    const Token keyword = in.section_keyword("a problem section");
    const std::string_view k = keyword.text;
    auto once = [&](bool seen) {
      if (seen) in.fail_at(keyword, fmt::format("section '{}' given twice", k));
    };
    if (k == ":domain") {
      once(have_domain);
      have_domain = true;
      problem.domain_name_location = in.location();
      problem.domain_name = in.expect_name("the domain name in '(:domain NAME)'");
      in.expect_rparen("'(:domain NAME)'");
    } else if (k == ":requirements") {
      auto reqs = in.requirements();
      problem.requirements.insert(problem.requirements.end(), reqs.begin(), reqs.end());
    } else if (k == ":objects") {
      objects_section(in, problem);
    } else if (k == ":init") {
      once(have_init);
      have_init = true;
      init_section(in, problem);
    } else if (k == ":goal") {
      once(problem.goal.has_value());
      problem.goal = in.condition("':goal'");
      in.expect_rparen("'(:goal ...)'");
    } else if (k == ":metric") {
      once(problem.metric.has_value());
      Metric metric;
      metric.location = keyword.location();
      const Token direction = in.expect_symbol("'minimize' or 'maximize' in ':metric'");
      if (direction.text != "minimize" && direction.text != "maximize")
        in.fail_at(direction, fmt::format("expected 'minimize' or 'maximize' in ':metric', {}",
                                          Reader::describe(direction)));
      metric.minimize = direction.text == "minimize";
      metric.expression = in.numeric_expr("':metric'");
      in.expect_rparen("'(:metric ...)'");
      problem.metric = std::move(metric);
    } else if (k == ":constraints") {
      source.unsupported(keyword.location(),
                         "trajectory constraints (':constraints') are not supported");
    } else {
      in.fail_at(keyword, fmt::format("unknown problem section '{}'", k));
    }
  }
  in.next();
  if (!in.at_end())
    in.fail_here(
        fmt::format("unexpected text after the end of the problem definition (one ')' too "
                    "many before it?), {}",
                    Reader::describe(in.peek())));
  if (!have_domain) source.fail(problem.location, "the problem has no '(:domain NAME)' section");
  if (!problem.goal) source.fail(problem.location, "the problem has no '(:goal ...)' section");
  problem.leniencies = in.rendered_leniencies();
  return problem;
}

}  // namespace mars::pddl
