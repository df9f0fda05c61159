#include "reactive/tprime/static_events.h"

#include <algorithm>
#include <sstream>
#include <unordered_set>

#include "parser/atom_text.h"

namespace mars::reactive {

std::string fd_atom_name(const std::string& pddl_atom) {
  std::istringstream in(pddl::normalize_atom(pddl_atom).substr(1));
  std::string word, out;
  in >> word;
  if (!word.empty() && word.back() == ')') word.pop_back();
  out = word + "(";
  bool first = true;
  while (in >> word) {
    if (word.back() == ')') word.pop_back();
    if (word.empty()) continue;
    out += (first ? "" : ", ") + word;
    first = false;
  }
  return out + ")";
}

std::vector<int> plan_static_atoms(const sas::Task& task, const std::vector<int>& plan_operators,
                                   const std::vector<std::string>& predicates, bool unary_too) {
  std::unordered_set<std::string> wanted(predicates.begin(), predicates.end());
  std::vector<int> out;
  std::unordered_set<int> seen;
  for (int op : plan_operators) {
    for (int atom : task.operators[op].static_true) {
      const std::string& text = task.static_atoms[atom];
      if (!wanted.empty()) {
        const std::string predicate = text.substr(1, text.find_first_of(" )") - 1);
        if (!wanted.count(predicate)) continue;
      } else if (!unary_too && std::count(text.begin(), text.end(), ' ') < 2) {
        continue;  // "(truck t1)": a type, in an untyped domain, more often than an event
      }
      if (seen.insert(atom).second) out.push_back(atom);
    }
  }
  return out;
}

sas::Task with_static_variables(const sas::Task& task, const std::vector<int>& atoms) {
  sas::Task out = task;
  std::vector<int> var_of(task.static_atoms.size(), -1);
  for (int atom : atoms) {
    var_of[atom] = out.num_variables();
    const std::string name = fd_atom_name(task.static_atoms[atom]);
    out.variables.push_back(sas::Variable{
        "var" + std::to_string(out.num_variables()), -1, {"Atom " + name, "NegatedAtom " + name}});
    out.initial_state.push_back(0);
  }
  for (sas::Operator& op : out.operators) {
    std::vector<int> still_static;
    for (int atom : op.static_true) {
      if (var_of[atom] >= 0)
        op.preconditions.push_back(sas::Fact{var_of[atom], 0});
      else
        still_static.push_back(atom);
    }
    op.static_true = std::move(still_static);
    std::sort(op.preconditions.begin(), op.preconditions.end());
  }
  sas::validate(out);
  return out;
}

}  // namespace mars::reactive
