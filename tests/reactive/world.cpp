#include "tests/reactive/world.h"

#include <algorithm>

#include "core/error.h"
#include "parser/checks.h"
#include "parser/parser.h"
#include "reactive/observation/reground.h"
#include "sas/load.h"

namespace mars::test {

std::optional<Planned> plan_pddl(const std::filesystem::path& domain,
                                 const std::filesystem::path& problem, double seconds) {
  ResourceLimits limits(seconds, std::nullopt);
  sas::LoadedTask loaded = sas::load_task_inputs({domain.string(), problem.string()}, {}, limits);
  if (loaded.proven_unsolvable) return std::nullopt;
  ResourceLimits search_limits(seconds, std::nullopt);
  planner::SearchResult result =
      planner::solve(loaded.task, planner::SearchConfig{}, search_limits);
  if (!result.plan) return std::nullopt;
  return Planned{std::move(loaded.task), *result.plan, sas::pddl_text_from_source(loaded.source)};
}

std::vector<std::string> fluent_atoms(const sas::Task& task, const std::vector<int>& state) {
  std::vector<std::string> out;
  for (int var = 0; var < task.num_variables(); ++var) {
    const std::string& name = task.variables[var].values[state[var]];
    if (name.rfind("Atom ", 0) != 0) continue;
    const std::string atom = sas::value_name_to_pddl(name);
    const std::string predicate = atom.substr(1, atom.find_first_of(" )") - 1);
    const auto& statics = task.static_predicates;
    if (std::find(statics.begin(), statics.end(), predicate) == statics.end()) out.push_back(atom);
  }
  // Fluent atoms whose variable turned out constant are true in every state.
  for (const std::string& atom : task.static_atoms) {
    const std::string predicate = atom.substr(1, atom.find_first_of(" )") - 1);
    const auto& statics = task.static_predicates;
    if (std::find(statics.begin(), statics.end(), predicate) == statics.end()) out.push_back(atom);
  }
  return out;
}

reactive::ObservedAtoms observed(const std::vector<std::string>& true_atoms,
                                 const std::vector<std::string>& false_atoms) {
  reactive::ObservedAtoms out;
  for (const std::string& a : true_atoms) out.true_atoms.push_back({a, "facts", 0, 0, {}});
  for (const std::string& a : false_atoms) out.false_atoms.push_back({a, "false", 0, 0, {}});
  return out;
}

std::vector<std::string> recovery_actions(const reactive::TransitionSystem& ts,
                                          const reactive::RepairAnswer& answer) {
  std::vector<std::string> out;
  for (int op : answer.recovery) out.push_back(planner::pddl_action(ts.task.operators[op].name));
  for (const std::string& a : answer.replan_actions) out.push_back(a);
  return out;
}

validate::ValidationReport check_in_world(const reactive::TransitionSystem& ts,
                                          const reactive::Observation& observation,
                                          const reactive::RepairAnswer& answer) {
  if (!ts.pddl.present()) throw InternalError("check_in_world needs the PDDL text");
  const std::string problem_text = reactive::problem_from_state(ts.pddl, observation.true_atoms);
  const pddl::ParsedTask task =
      pddl::load_task_text(ts.pddl.domain, ts.pddl.domain_file, problem_text, "observed.pddl");
  std::string plan;
  for (const std::string& a : recovery_actions(ts, answer)) plan += a + "\n";
  if (answer.replan_actions.empty() && answer.resume_step >= 0)
    for (int i : answer.rest_steps)
      plan += planner::pddl_action(ts.task.operators[ts.plan.operators[i]].name) + "\n";
  return validate::validate_plan_text(task.domain, task.problem, plan, "answer.plan");
}

}  // namespace mars::test
