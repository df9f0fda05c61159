#include "planner/plan.h"

#include <fmt/format.h>

#include "core/error.h"
#include "core/file_io.h"
#include "core/json_reader.h"
#include "sas/task_json.h"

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

nlohmann::json plan_to_json(const PlanFile& file) {
  nlohmann::json steps = nlohmann::json::array();
  bool unit_cost = true;
  for (std::size_t i = 0; i < file.plan.operators.size(); ++i) {
    const sas::Operator& op = file.task.operators[file.plan.operators[i]];
    if (op.cost != 1) unit_cost = false;
    steps.push_back({{"step", i + 1},
                     {"operator", file.plan.operators[i]},
                     {"action", pddl_action(op.name)},
                     {"cost", op.cost}});
  }
  nlohmann::json out = {
      {"format", "mars-plan"},    {"version", 1},
      {"plan", std::move(steps)}, {"length", file.plan.operators.size()},
      {"cost", file.plan.cost},   {"unit_cost", unit_cost && !file.task.use_metric},
      {"search", file.search},    {"source", file.source}};
  if (!file.team.is_null()) out["team"] = file.team;
  out["task"] = sas::task_to_json(file.task);
  return out;
}

PlanFile plan_from_json(const nlohmann::json& json, const std::string& file) {
  const JsonReader in(file);
  in.object(json, "");
  in.expect_string(in.member(json, "format", ""), "format", "mars-plan",
                   "(is this a plan.json written by `mars plan`?)");
  if (in.integer(in.member(json, "version", ""), "version") != 1)
    in.fail("version", "expected 1, the only plan.json version this mars reads");
  PlanFile out;
  out.task = sas::task_from_json(in.member(json, "task", ""), file, "task");
  const auto& steps = in.array(in.member(json, "plan", ""), "plan");
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const std::string key = json_index("plan", i);
    const int op = in.integer(in.member(steps[i], "operator", key), key + ".operator");
    if (op < 0 || op >= out.task.num_operators())
      in.fail(key + ".operator", fmt::format("operator index {} out of range (the task has {})", op,
                                             out.task.num_operators()));
    out.plan.operators.push_back(op);
    out.plan.cost += out.task.operators[op].cost;
  }
  try {
    execute(out.task, out.task.initial_state, out.plan.operators);
  } catch (const InputError& e) {
    in.fail("plan", e.message());
  }
  if (const auto* search = in.find(json, "search", "")) out.search = *search;
  if (const auto* source = in.find(json, "source", "")) out.source = *source;
  if (const auto* team = in.find(json, "team", "")) out.team = in.object(*team, "team");
  return out;
}

PlanFile read_plan_file(const std::string& path) {
  return read_json_text(read_file(path), path,
                        [&](const nlohmann::json& json) { return plan_from_json(json, path); });
}

void write_plan_file(const std::string& path, const PlanFile& file) {
  write_file_atomically(path, plan_to_json(file).dump(1) + "\n");
}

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
