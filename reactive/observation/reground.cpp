#include "reactive/observation/reground.h"

#include <fmt/format.h>

#include <cctype>
#include <sstream>

#include "core/error.h"
#include "parser/checks.h"
#include "parser/parser.h"
#include "reactive/agents/agents.h"
#include "reactive/agents/team.h"
#include "sas/translate.h"

namespace mars::reactive {
namespace {

pddl::Atom parse_atom(const std::string& text) {
  std::istringstream in(text.substr(1, text.size() - 2));
  pddl::Atom atom;
  in >> atom.predicate;
  for (std::string word; in >> word;) atom.args.push_back({pddl::Term::Kind::Constant, word, {}});
  return atom;
}

}  // namespace

std::string problem_from_state(const sas::PddlText& pddl,
                               const std::vector<std::string>& true_atoms) {
  const pddl::Problem problem = pddl::parse_problem(pddl.problem, pddl.problem_file);
  std::string init;
  for (const std::string& atom : true_atoms) init += "    " + atom + "\n";
  for (const pddl::FunctionValue& v : problem.init_values) {
    std::string f = "(" + v.function.predicate;
    for (const pddl::Term& t : v.function.args) f += " " + t.name;
    init += fmt::format("    (= {}) {})\n", f, v.value);
  }
  // Cut the problem's (:init ...) out of its text and put the observed one in its place.
  const std::string& text = pddl.problem;
  std::string lower = text;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::size_t start = lower.find(":init");
  if (start == std::string::npos) throw InternalError("the carried problem has no :init");
  start = lower.rfind('(', start);
  int depth = 0;
  std::size_t end = start;
  for (; end < text.size(); ++end) {
    if (text[end] == ';') {
      end = text.find('\n', end);
      if (end == std::string::npos) break;
      continue;
    }
    if (text[end] == '(') ++depth;
    if (text[end] == ')' && --depth == 0) break;
  }
  if (end >= text.size()) throw InternalError("the carried problem's :init is not closed");
  return text.substr(0, start) + "(:init ; the observed state\n" + init + "  )" +
         text.substr(end + 1);
}

RegroundTask reground(const sas::PddlText& pddl, const std::vector<std::string>& true_atoms,
                      const std::string& agent, const std::vector<std::string>& team,
                      ResourceLimits& limits) {
  RegroundTask out;
  pddl::Domain domain = pddl::parse_domain(pddl.domain, pddl.domain_file);
  pddl::Problem problem = pddl::parse_problem(pddl.problem, pddl.problem_file);
  problem.init.clear();
  for (const std::string& atom : true_atoms) problem.init.push_back(parse_atom(atom));
  check_domain(domain);
  try {
    check_problem(domain, problem);
  } catch (const InputError& e) {  // an atom of the observation names no object
    throw InputError::in_file("the observed state", e.message());
  }
  sas::TranslationResult translated = sas::translate(domain, problem, {}, limits);
  if (translated.proven_unsolvable) {
    out.reason =
        "the goal is not reachable from the observed state (" + translated.unsolvable_reason + ")";
    return out;
  }
  sas::Task task = std::move(translated.task);
  if (!agent.empty() || !team.empty()) {
    std::vector<sas::Operator> kept;
    if (!agent.empty()) {
      for (int op : agent_operators(task, agent, team)) kept.push_back(task.operators[op]);
    } else {
      for (sas::Operator& op : task.operators)
        if (operator_owner(op.name, team) >= 0) kept.push_back(std::move(op));
    }
    task.operators = std::move(kept);
  }
  out.task = std::move(task);
  return out;
}

}  // namespace mars::reactive
