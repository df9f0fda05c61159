#include "planner/plan.h"

#include <fmt/format.h>

#include "core/error.h"

namespace mars::planner {

bool is_applicable(const sas::Task& task, const std::vector<int>& state, int op) {
  for (const sas::Fact& pre : task.operators[op].preconditions)
    if (state[pre.var] != pre.value) return false;
  return true;
}

std::vector<int> successor(const sas::Task& task, const std::vector<int>& state, int op) {
  std::vector<int> next = state;
  for (const sas::Effect& effect : task.operators[op].effects) {
    bool fires = true;
    for (const sas::Fact& cond : effect.conditions)
      if (state[cond.var] != cond.value) fires = false;
    if (fires) next[effect.var] = effect.value;
  }
  return next;
}

bool satisfies_goal(const sas::Task& task, const std::vector<int>& state) {
  for (const sas::Fact& goal : task.goal)
    if (state[goal.var] != goal.value) return false;
  return true;
}

std::vector<std::vector<int>> execute(const sas::Task& task, const std::vector<int>& state,
                                      const std::vector<int>& plan_operators) {
  std::vector<std::vector<int>> states{state};
  for (std::size_t i = 0; i < plan_operators.size(); ++i) {
    const int op = plan_operators[i];
    if (op < 0 || op >= task.num_operators())
      throw InputError::in_file("<plan>", fmt::format("step {}: no operator {}", i + 1, op));
    if (!is_applicable(task, states.back(), op))
      throw InputError::in_file(
          "<plan>", fmt::format("step {}: '{}' is not applicable", i + 1, task.operators[op].name));
    states.push_back(successor(task, states.back(), op));
  }
  return states;
}

std::string pddl_action(const std::string& operator_name) { return "(" + operator_name + ")"; }

std::string plan_to_ipc(const sas::Task& task, const Plan& plan) {
  std::string out;
  bool unit_cost = !task.use_metric;
  for (int op : plan.operators) {
    out += pddl_action(task.operators[op].name) + "\n";
    if (task.operators[op].cost != 1) unit_cost = false;
  }
  out += fmt::format("; cost = {} ({})\n", plan.cost, unit_cost ? "unit cost" : "general cost");
  return out;
}

}  // namespace mars::planner
