#include "reactive/observation/vocabulary.h"

#include <fmt/format.h>

#include <sstream>
#include <vector>

#include "parser/parser.h"

namespace mars::reactive {

Vocabulary::Vocabulary(const sas::PddlText& text) {
  const pddl::Domain domain = pddl::parse_domain(text.domain, text.domain_file);
  const pddl::Problem problem = pddl::parse_problem(text.problem, text.problem_file);
  for (const pddl::PredicateDecl& p : domain.predicates)
    arity_[p.name] = static_cast<int>(p.parameters.size());
  for (const pddl::TypedName& c : domain.constants) objects_.insert(c.name);
  for (const pddl::TypedName& o : problem.objects) objects_.insert(o.name);
}

std::string Vocabulary::why_unknown(const std::string& normalized_atom) const {
  std::istringstream in(normalized_atom.substr(1, normalized_atom.size() - 2));
  std::string predicate;
  in >> predicate;
  std::vector<std::string> args;
  for (std::string word; in >> word;) args.push_back(word);
  auto it = arity_.find(predicate);
  if (it == arity_.end()) return fmt::format("unknown predicate '{}'", predicate);
  if (it->second != static_cast<int>(args.size()))
    return fmt::format("'{}' takes {} arguments, not {}", predicate, it->second, args.size());
  for (const std::string& a : args)
    if (!objects_.count(a)) return fmt::format("unknown object '{}'", a);
  return {};
}

}  // namespace mars::reactive
