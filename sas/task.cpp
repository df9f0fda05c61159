#include "sas/task.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.h"
#include "parser/atom_text.h"

namespace mars::sas {
namespace {

void check_fact(const Task& task, const Fact& fact, const std::string& where) {
  if (fact.var < 0 || fact.var >= task.num_variables())
    throw InternalError(fmt::format("{}: variable {} out of range", where, fact.var));
  if (fact.value < 0 || fact.value >= task.variables[fact.var].domain_size())
    throw InternalError(
        fmt::format("{}: value {} out of range for var{}", where, fact.value, fact.var));
}

void check_sorted_unique_vars(const std::vector<Fact>& facts, const std::string& where) {
  for (std::size_t i = 1; i < facts.size(); ++i)
    if (facts[i - 1].var >= facts[i].var)
      throw InternalError(fmt::format("{}: facts not sorted by variable or repeated", where));
}

}  // namespace

void validate(const Task& task) {
  if (static_cast<int>(task.initial_state.size()) != task.num_variables())
    throw InternalError("initial state does not give one value per variable");
  for (int var = 0; var < task.num_variables(); ++var) {
    if (task.variables[var].domain_size() < 1)
      throw InternalError(fmt::format("variable {} has an empty domain", var));
    check_fact(task, {var, task.initial_state[var]}, "initial state");
  }
  for (const Fact& fact : task.goal) check_fact(task, fact, "goal");
  check_sorted_unique_vars(task.goal, "goal");
  for (const MutexGroup& group : task.mutex_groups)
    for (const Fact& fact : group.facts) check_fact(task, fact, "mutex group");
  for (const Operator& op : task.operators) {
    const std::string where = fmt::format("operator '{}'", op.name);
    if (op.cost < 0) throw InternalError(where + ": negative cost");
    for (const Fact& fact : op.preconditions) check_fact(task, fact, where);
    check_sorted_unique_vars(op.preconditions, where);
    for (const Effect& effect : op.effects) {
      check_fact(task, {effect.var, effect.value}, where);
      for (const Fact& fact : effect.conditions) check_fact(task, fact, where);
    }
    for (int atom : op.static_true)
      if (atom < 0 || atom >= static_cast<int>(task.static_atoms.size()))
        throw InternalError(where + ": static atom out of range");
    for (int atom : op.static_false)
      if (atom < 0 || atom >= static_cast<int>(task.static_false_atoms.size()))
        throw InternalError(where + ": static false atom out of range");
  }
}

std::string value_name_to_pddl(const std::string& value_name) {
  auto convert = [](const std::string& body) {
    // "at(rover0, waypoint1)" -> "(at rover0 waypoint1)"
    const auto open = body.find('(');
    if (open == std::string::npos || body.empty() || body.back() != ')') return body;
    std::string out = "(" + body.substr(0, open);
    std::string args = body.substr(open + 1, body.size() - open - 2);
    std::size_t start = 0;
    while (start < args.size()) {
      std::size_t comma = args.find(',', start);
      if (comma == std::string::npos) comma = args.size();
      std::string arg = args.substr(start, comma - start);
      const auto first = arg.find_first_not_of(' ');
      if (first != std::string::npos) out += " " + arg.substr(first);
      start = comma + 1;
    }
    return out + ")";
  };
  if (value_name.rfind("Atom ", 0) == 0) return convert(value_name.substr(5));
  if (value_name.rfind("NegatedAtom ", 0) == 0)
    return "(not " + convert(value_name.substr(12)) + ")";
  return value_name;
}

std::string bad_atom_text(const std::string& atom) {
  if (pddl::normalize_atom(atom) == atom) return {};
  return fmt::format(
      "'{}' is not an atom like \"(at rover-a w3)\" (lower case, one space between "
      "names)",
      atom);
}

std::string bad_value_name(const std::string& value_name) {
  if (value_name == "<none of those>") return {};
  const bool positive = value_name.rfind("Atom ", 0) == 0;
  if (!positive && value_name.rfind("NegatedAtom ", 0) != 0)
    return fmt::format(
        "'{}' is no value name: expected \"Atom p(a, b)\", \"NegatedAtom p(a, b)\" "
        "or \"<none of those>\"",
        value_name);
  const std::string body = value_name.substr(positive ? 5 : 12);
  if (body.empty() || body.back() != ')' || body.find('(') == std::string::npos ||
      pddl::normalize_atom(value_name_to_pddl("Atom " + body)).empty())
    return fmt::format("'{}': the atom is not of the form p(a, b)", value_name);
  return {};
}

}  // namespace mars::sas
