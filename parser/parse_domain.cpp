// The domain file: (define (domain NAME) sections...), sections in any order.
#include <fmt/format.h>

#include <algorithm>

#include "parser/durative.h"
#include "parser/parser.h"
#include "parser/reader.h"

namespace mars::pddl {

namespace {

PredicateDecl predicate_decl(Reader& in) {
  PredicateDecl out;
  out.location = in.location();
  in.expect_lparen("a predicate declaration");
  out.name = in.expect_name("a predicate name");
  out.parameters = in.typed_list(true, fmt::format("predicate '{}'", out.name));
  in.next();
  return out;
}

void predicates_section(Reader& in, Domain& domain) {
  while (!in.at_rparen()) {
    if (in.at_list_of(":private")) {
      // MA-PDDL: (:private [?agent - type] (pred ...) ...); the predicates themselves name
      // the agent as a parameter, so only they are kept.
      in.next();
      in.next();
      // Unfactored files name the agent `?agent - type`; factored ones name none.
      if (!in.at_lparen() && !in.at_rparen()) {
        in.expect_variable("the agent variable of ':private'");
        if (in.peek().kind == Token::Kind::Symbol && in.peek().text == "-") {
          in.next();
          if (in.at_list_of("either"))
            in.skip_list();
          else
            in.expect_name("the agent type of ':private'");
        }
      }
      while (!in.at_rparen()) domain.predicates.push_back(predicate_decl(in));
      in.next();
      continue;
    }
    domain.predicates.push_back(predicate_decl(in));
  }
  in.next();
}

void functions_section(Reader& in, Domain& domain) {
  size_t untyped_from = domain.functions.size();
  while (!in.at_rparen()) {
    if (in.peek().kind == Token::Kind::Symbol && in.peek().text == "-") {
      const Token dash = in.next();
      if (untyped_from == domain.functions.size())
        in.fail_at(dash, "'-' without a function before it in ':functions'");
      const Token type = in.peek();
      const std::string result = in.at_lparen() ? std::string("(either ...)")
                                                : in.expect_name("the result type of a function");
      if (result != "number")
        in.source().unsupported(type.location(),
                                fmt::format("object fluents are not supported: function "
                                            "'{}' has result type '{}' (only 'number')",
                                            domain.functions[untyped_from].name, result));
      untyped_from = domain.functions.size();
      continue;
    }
    FunctionDecl f;
    f.location = in.location();
    in.expect_lparen("a function declaration");
    f.name = in.expect_name("a function name");
    f.parameters = in.typed_list(true, fmt::format("function '{}'", f.name));
    in.next();
    domain.functions.push_back(std::move(f));
  }
  in.next();
}

Action action_section(Reader& in, const Token& keyword) {
  Action out;
  out.location = keyword.location();
  out.name = in.expect_name("the action name after ':action'");
  bool have_parameters = false;
  while (!in.at_rparen()) {
    const Token key =
        in.expect_symbol(fmt::format("':parameters', ':precondition' or "
                                     "':effect' in action '{}'",
                                     out.name));
    const std::string context = fmt::format("action '{}'", out.name);
    auto once = [&](bool seen) {
      if (seen) in.fail_at(key, fmt::format("'{}' given twice in {}", key.text, context));
    };
    if (key.text == ":parameters") {
      once(have_parameters);
      have_parameters = true;
      in.expect_lparen(fmt::format("the parameter list of {}", context));
      out.parameters = in.typed_list(true, fmt::format("the parameters of {}", context));
      in.next();
    } else if (key.text == ":precondition") {
      once(out.precondition.has_value());
      out.precondition = in.condition(fmt::format("the precondition of {}", context));
    } else if (key.text == ":effect") {
      once(out.effect.has_value());
      out.effect = in.effect(fmt::format("the effect of {}", context));
    } else if (key.text == ":agent") {
      once(out.agent.has_value());
      out.agent = in.agent_parameter(context);
    } else {
      in.fail_at(key, fmt::format("unknown key '{}' in {} (expected ':parameters', "
                                  "':precondition' or ':effect')",
                                  key.text, context));
    }
  }
  in.next();
  return out;
}

bool same_parameters(const PredicateDecl& a, const PredicateDecl& b) {
  if (a.parameters.size() != b.parameters.size()) return false;
  for (size_t i = 0; i < a.parameters.size(); ++i)
    if (a.parameters[i].types != b.parameters[i].types) return false;
  return true;
}

// A predicate declared twice the same way is kept once, as Fast Downward does; two
// different declarations stay for the checks to refuse.
void drop_repeated_predicates(Domain& domain, Leniencies& notes) {
  std::vector<PredicateDecl> kept;
  for (PredicateDecl& p : domain.predicates) {
    const auto first = std::find_if(kept.begin(), kept.end(),
                                    [&](const PredicateDecl& k) { return k.name == p.name; });
    if (first != kept.end() && same_parameters(*first, p)) {
      notes.note("predicate-twice", p.location,
                 fmt::format("predicate '{}' declared twice the same way (first at {}:{}), "
                             "read once as Fast Downward does",
                             p.name, first->location.line, first->location.column));
      continue;
    }
    kept.push_back(std::move(p));
  }
  domain.predicates = std::move(kept);
}

}  // namespace

Domain parse_domain(std::string_view text, const std::string& file) {
  SourceFile source(file, text);
  Reader in(source);
  Domain domain;
  domain.file = file;
  domain.location = in.location();
  in.expect_lparen("the domain definition");
  in.expect_keyword("define", "the domain definition '(define (domain NAME) ...)'");
  in.expect_lparen("'(domain NAME)'");
  if (in.peek().kind == Token::Kind::Symbol && in.peek().text == "problem")
    in.fail_here(
        "expected a domain file, found a problem definition '(problem ...)' "
        "(are the domain and the problem file swapped?)");
  in.expect_keyword("domain", "'(domain NAME)'");
  domain.name = in.expect_name("the domain name");
  in.expect_rparen("'(domain NAME)'");
  while (!in.at_rparen()) {
    const Token keyword = in.section_keyword("a domain section");
    const std::string_view k = keyword.text;
    if (k == ":requirements") {
      auto reqs = in.requirements();
      domain.requirements.insert(domain.requirements.end(), reqs.begin(), reqs.end());
    } else if (k == ":types") {
      auto types = in.typed_list(false, "':types'");
      domain.types.insert(domain.types.end(), types.begin(), types.end());
      in.next();
    } else if (k == ":constants") {
      auto constants = in.typed_list(false, "':constants'");
      domain.constants.insert(domain.constants.end(), constants.begin(), constants.end());
      in.next();
    } else if (k == ":predicates") {
      predicates_section(in, domain);
    } else if (k == ":functions") {
      functions_section(in, domain);
    } else if (k == ":action") {
      domain.actions.push_back(action_section(in, keyword));
    } else if (k == ":derived") {
      source.unsupported(keyword.location(),
                         "derived predicates (':derived', requirement ':derived-predicates') "
                         "are not supported");
    } else if (k == ":durative-action") {
      domain.durative_actions.push_back(durative_action_section(in, keyword));
    } else if (k == ":constraints") {
      source.unsupported(keyword.location(),
                         "trajectory constraints (':constraints') are not supported");
    } else {
      in.fail_at(keyword, fmt::format("unknown domain section '{}'", k));
    }
  }
  in.next();
  if (!in.at_end())
    in.fail_here(
        fmt::format("unexpected text after the end of the domain definition (one ')' too "
                    "many before it?), {}",
                    Reader::describe(in.peek())));
  drop_repeated_predicates(domain, in.leniencies());
  domain.leniencies = in.rendered_leniencies();
  return domain;
}

}  // namespace mars::pddl
