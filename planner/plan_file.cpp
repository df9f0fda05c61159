#include "planner/plan_file.h"

#include <fmt/format.h>

#include "core/error.h"
#include "core/file_io.h"
#include "core/file_kind.h"
#include "core/json_reader.h"
#include "sas/task_json.h"

namespace mars::planner {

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
  expect_file_format(in, json, "mars-plan", "a plan.json written by `mars plan`");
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

}  // namespace mars::planner
