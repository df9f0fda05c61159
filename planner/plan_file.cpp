#include "planner/plan_file.h"

#include <fmt/format.h>

#include "core/error.h"
#include "core/file_io.h"
#include "core/file_kind.h"
#include "core/json_reader.h"
#include "planner/temporal/ipc_text.h"
#include "planner/temporal/plan_check.h"
#include "planner/temporal/snap_actions.h"
#include "sas/task_json.h"
#include "sas/temporal_task_json.h"

namespace mars::planner {
namespace {

// The steps of a temporal plan.json, sorted by start.
nlohmann::json temporal_steps_to_json(const PlanFile& file, const sas::TemporalTask& temporal) {
  const temporal::SnapActions snaps(temporal);
  const temporal::TemporalPlan& plan = *file.temporal_plan;
  nlohmann::json steps = nlohmann::json::array();
  for (int i = 0; i < plan.num_actions(); ++i) {
    const temporal::TemporalStep& s = plan.steps[i];
    nlohmann::json step = {{"step", i + 1},
                           {"operator", s.op},
                           {"action", temporal::step_action(snaps, s)},
                           {"start", temporal::written_time(s.start, plan.epsilon)},
                           {"duration", s.duration}};
    if (i < static_cast<int>(file.step_agents.size())) step["agent"] = file.step_agents[i];
    steps.push_back(std::move(step));
  }
  return steps;
}

// Reads the steps of a temporal plan.json and checks the plan against its temporal task.
void temporal_plan_from_json(const JsonReader& in, const nlohmann::json& json, PlanFile& out) {
  const sas::TemporalTask temporal = sas::temporal_from_json(
      in.member(json, "task", ""), in.member(json, "temporal_task", ""), in.file());
  out.durative_actions = temporal.actions;
  out.minimize_makespan = temporal.minimize_makespan;
  const temporal::SnapActions snaps(temporal);
  temporal::TemporalPlan plan;
  plan.epsilon = in.number(in.member(json, "epsilon", ""), "epsilon");
  if (!(plan.epsilon > 0)) in.fail("epsilon", "expected a positive number");
  const auto& steps = in.array(in.member(json, "plan", ""), "plan");
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const std::string key = json_index("plan", i);
    temporal::TemporalStep step;
    step.op = in.integer(in.member(steps[i], "operator", key), key + ".operator");
    if (step.op < 0 || step.op >= out.task.num_operators() ||
        snaps.kind(step.op) == temporal::SnapKind::End)
      in.fail(key + ".operator",
              fmt::format("operator {} is not the start of an action of the task", step.op));
    step.action = snaps.action_of(step.op);
    step.start = in.number(in.member(steps[i], "start", key), key + ".start");
    step.duration = in.number(in.member(steps[i], "duration", key), key + ".duration");
    if (const auto* agent = in.find(steps[i], "agent", key))
      out.step_agents.push_back(in.string(*agent, key + ".agent"));
    plan.makespan = std::max(plan.makespan, step.end());
    plan.steps.push_back(step);
  }
  const temporal::PlanCheck check = temporal::check_plan(snaps, plan);
  if (!check.valid)
    in.fail("plan",
            fmt::format("the temporal plan is not valid at time {}: {}", check.time, check.reason));
  plan.snaps = temporal::happenings_in_time_order(snaps, plan);
  out.plan.operators = plan.snaps;
  for (const int op : plan.snaps) out.plan.cost += out.task.operators[op].cost;
  out.temporal_plan = std::move(plan);
}

// Reads the steps of a classical plan.json and checks that they run on the task.
void classical_plan_from_json(const JsonReader& in, const nlohmann::json& json, PlanFile& out) {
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
}

}  // namespace

sas::TemporalTask PlanFile::temporal_task() const {
  sas::TemporalTask temporal;
  temporal.task = task;
  temporal.actions = durative_actions;
  temporal.minimize_makespan = minimize_makespan;
  return temporal;
}

nlohmann::json plan_to_json(const PlanFile& file) {
  if (file.temporal()) {
    const sas::TemporalTask temporal = file.temporal_task();
    const temporal::TemporalPlan& plan = *file.temporal_plan;
    nlohmann::json out = {{"format", "mars-plan"},
                          {"version", 1},
                          {"temporal", true},
                          {"plan", temporal_steps_to_json(file, temporal)},
                          {"length", plan.num_actions()},
                          {"makespan", temporal::written_time(plan.makespan, plan.epsilon)},
                          {"epsilon", plan.epsilon},
                          {"cost", file.plan.cost},
                          {"unit_cost", !file.task.use_metric},
                          {"search", file.search},
                          {"source", file.source}};
    if (!file.team.is_null()) out["team"] = file.team;
    out["task"] = sas::task_to_json(file.task);
    out["temporal_task"] = sas::temporal_to_json(temporal);
    return out;
  }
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
  const auto* temporal = in.find(json, "temporal", "");
  if (temporal != nullptr && in.boolean(*temporal, "temporal"))
    temporal_plan_from_json(in, json, out);
  else
    classical_plan_from_json(in, json, out);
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
