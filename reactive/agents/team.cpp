#include "reactive/agents/team.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <optional>
#include <set>
#include <sstream>

#include "core/error.h"
#include "parser/parser.h"
#include "parser/types.h"

namespace mars::reactive {
namespace {

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

void add_unique(std::vector<std::string>& out, const std::string& name) {
  if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
}

// Without PDDL (a task read from output.sas) the operators' arguments are all we know.
bool is_some_argument(const sas::Task& task, const std::string& name) {
  return std::any_of(task.operators.begin(), task.operators.end(),
                     [&](const sas::Operator& op) { return operator_owner(op.name, {name}) >= 0; });
}

// Untyped STRIPS domains (logistics, depot, satellite) name their types by predicates:
// the objects o with (type o) in the initial state; nullopt when `type` is no one-argument
// predicate of the domain.
std::optional<std::vector<std::string>> type_predicate_objects(const pddl::ParsedTask& parsed,
                                                               const std::string& type) {
  const auto& predicates = parsed.domain.predicates;
  const bool unary = std::any_of(predicates.begin(), predicates.end(), [&](const auto& p) {
    return p.name == type && p.parameters.size() == 1;
  });
  if (!unary) return std::nullopt;
  std::vector<std::string> out;
  for (const pddl::Atom& atom : parsed.problem.init)
    if (atom.predicate == type && atom.args.size() == 1) add_unique(out, atom.args[0].name);
  return out;
}

}  // namespace

bool domain_names_agents(const sas::PddlText& pddl) {
  if (!pddl.present()) return false;
  const pddl::ParsedTask parsed =
      pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file);
  return std::any_of(parsed.domain.actions.begin(), parsed.domain.actions.end(),
                     [](const pddl::Action& action) { return action.agent.has_value(); });
}

std::vector<std::string> resolve_agents(const AgentSpec& spec, const sas::PddlText& pddl,
                                        const sas::Task& task) {
  std::vector<std::string> out;
  if (!pddl.present()) {
    if (!spec.types.empty())
      throw UsageError("--agent-type needs the PDDL: this task was read from a .sas file");
    for (const std::string& raw : spec.names) {
      const std::string name = lower(raw);
      if (!is_some_argument(task, name))
        throw UsageError(fmt::format("agent '{}' is no argument of any operator", raw));
      add_unique(out, name);
    }
    if (out.empty()) throw UsageError("name the agents: --agents NAME,... (a .sas task)");
    return out;
  }
  const pddl::ParsedTask parsed =
      pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file);
  const pddl::TypeTable types(parsed.domain, &parsed.problem);
  std::vector<std::string> wanted_types = spec.types;
  if (spec.empty()) {  // MA-PDDL: the types of the actions' :agent parameters
    for (const pddl::Action& action : parsed.domain.actions)
      if (action.agent)
        for (const std::string& type : action.agent->types) add_unique(wanted_types, type);
    if (wanted_types.empty())
      throw UsageError(
          "name the agents: --agents NAME,... or --agent-type TYPE (the domain has no "
          "MA-PDDL :agent to take them from)");
  }
  for (const std::string& raw : spec.names) {
    const std::string name = lower(raw);
    if (!types.has_object(name))
      throw UsageError(fmt::format("agent '{}' is no object of {}", raw, pddl.problem_file));
    add_unique(out, name);
  }
  for (const std::string& raw : wanted_types) {
    const std::string type = lower(raw);
    std::vector<std::string> objects;
    if (types.has_type(type)) {
      objects = types.objects_of(type);
    } else if (const auto unary = type_predicate_objects(parsed, type)) {
      objects = *unary;  // an untyped domain's type predicate: (truck ?t) in :init
    } else {
      throw UsageError(
          fmt::format("agent type '{}' is neither a type nor a one-argument predicate of {}", raw,
                      pddl.domain_file));
    }
    if (objects.empty())
      throw UsageError(fmt::format("agent type '{}' has no objects in {}", raw, pddl.problem_file));
    for (const std::string& object : objects) add_unique(out, object);
  }
  return out;
}

int operator_owner(const std::string& operator_name, const std::vector<std::string>& agents) {
  std::istringstream words(lower(operator_name));
  std::string word;
  words >> word;  // the action's name is not an argument
  while (words >> word) {
    const auto it = std::find(agents.begin(), agents.end(), word);
    if (it != agents.end()) return static_cast<int>(it - agents.begin());
  }
  return -1;
}

int Team::agent_index(const std::string& name) const {
  const auto it = std::find(agents.begin(), agents.end(), lower(name));
  return it == agents.end() ? -1 : static_cast<int>(it - agents.begin());
}

std::vector<int> Team::operators_of(int agent) const {
  std::vector<int> out;
  for (int op = 0; op < static_cast<int>(owner.size()); ++op)
    if (owner[op] == agent) out.push_back(op);
  return out;
}

std::vector<int> Team::unowned_operators() const { return operators_of(-1); }

std::vector<int> Team::shared_variables() const {
  std::vector<int> out;
  for (int var = 0; var < static_cast<int>(touched_by.size()); ++var)
    if (is_shared(var)) out.push_back(var);
  return out;
}

Team make_team(const sas::Task& task, std::vector<std::string> agents) {
  Team team;
  for (std::string& name : agents) name = lower(name);
  team.agents = std::move(agents);
  team.owner.resize(task.num_operators());
  std::vector<std::set<int>> touched(task.num_variables());
  std::vector<std::set<int>> achieving(task.goal.size());
  for (int op = 0; op < task.num_operators(); ++op) {
    const sas::Operator& o = task.operators[op];
    const int agent = team.owner[op] = operator_owner(o.name, team.agents);
    if (agent < 0) continue;
    for (const sas::Fact& f : o.preconditions) touched[f.var].insert(agent);
    for (const sas::Effect& e : o.effects) {
      touched[e.var].insert(agent);
      for (const sas::Fact& f : e.conditions) touched[f.var].insert(agent);
      for (std::size_t g = 0; g < task.goal.size(); ++g)
        if (task.goal[g].var == e.var && task.goal[g].value == e.value) achieving[g].insert(agent);
    }
  }
  for (const auto& set : touched) team.touched_by.emplace_back(set.begin(), set.end());
  for (const auto& set : achieving) team.achievers.emplace_back(set.begin(), set.end());
  return team;
}

std::vector<std::string> variable_atoms(const sas::Task& task, int var) {
  std::vector<std::string> out;
  for (const std::string& value : task.variables[var].values) {
    const std::string atom = sas::value_name_to_pddl(value);
    if (atom.rfind("(not ", 0) == 0 || atom.front() != '(') continue;
    out.push_back(atom);
  }
  return out;
}

}  // namespace mars::reactive
