#include "reactive/repair/answer_json.h"

#include <nlohmann/json.hpp>

namespace mars::reactive {
namespace {

using nlohmann::json;

json observation_to_json(const Observation& o) {
  json out = json::object();
  auto list = [&](const char* key, const std::vector<std::string>& values) {
    if (!values.empty()) out[key] = values;
  };
  list("assumed_static", o.assumed_predicates);
  list("static_false", o.false_static);
  list("static_new", o.new_static);
  list("ignored", o.ignored);
  list("outside_task", o.inexpressible);
  return out;
}

}  // namespace

json answer_to_json(const TransitionSystem& ts, const RepairQuery& query,
                    const RepairAnswer& answer) {
  auto action = [&](int op) { return planner::pddl_action(ts.task.operators[op].name); };
  json located = {{"in_ts", answer.state_id >= 0},
                  {"on_plan_step", answer.on_plan_step >= 0 ? json(answer.on_plan_step) : json()}};
  if (answer.state_id >= 0) {
    const int id = answer.state_id;
    located["state"] = id;
    located["kind"] = kind_name(static_cast<StateKind>(ts.kind[id]));
    located["step"] = ts.step[id];
    if (ts.changed_var[id] >= 0) {
      const int var = ts.changed_var[id];
      const auto& values = ts.task.variables[var].values;
      const int plan_value = ts.state(ts.plan_state_ids[ts.step[id]])[var];
      located["changed"] = {
          {"expected", sas::value_name_to_pddl(values[plan_value])},
          {"observed", sas::value_name_to_pddl(values[query.observation.state[var]])}};
    }
  }
  if (!answer.done_inferred.empty()) {
    json numbers = json::array();
    for (int i : answer.done_inferred) numbers.push_back(i + 1);
    located["done_inferred"] = numbers;
  }
  if (answer.adapted_from >= 0) {
    located["adapted_from"] = {
        {"state", answer.adapted_from},
        {"kind", kind_name(static_cast<StateKind>(ts.kind[answer.adapted_from]))},
        {"step", ts.step[answer.adapted_from]}};
  }
  if (answer.event)
    located["event"] = {{"actions", answer.event->events},
                        {"at_steps", answer.event->at_steps},
                        {"shows_at_step", answer.event->step},
                        {"probability", answer.event->probability}};
  json out = {{"status", status_name(answer.status)},
              {"located", located},
              {"observation", observation_to_json(query.observation)}};
  if (!ts.options.agent.empty()) out["agent"] = ts.options.agent;  // who asks, for `mars assist`
  json recovery = json::array();
  for (int op : answer.recovery) recovery.push_back(action(op));
  for (const std::string& a : answer.replan_actions) recovery.push_back(a);
  out["recovery"] = recovery;
  out["recovery_cost"] = answer.recovery_cost;
  if (answer.resume_step >= 0) {
    json rest = json::array();
    for (int i : answer.rest_steps) rest.push_back(action(ts.plan.operators[i]));
    out["resume_step"] = answer.resume_step;
    out["rest_of_plan"] = rest;
    out["rest_cost"] = answer.rest_cost;
    out["total_cost"] = answer.recovery_cost + answer.rest_cost;
    if (!query.done.empty() || !answer.done_inferred.empty()) {
      // Ahead of the plan's order the rest is not a suffix: its steps by number (1-based).
      json numbers = json::array();
      for (int i : answer.rest_steps) numbers.push_back(i + 1);
      out["rest_steps"] = numbers;
    }
    if (!answer.skipped_steps.empty()) {
      json skipped = json::array();
      for (int i : answer.skipped_steps) skipped.push_back(i + 1);
      out["skipped_steps"] = skipped;
    }
  } else {
    out["resume_step"] = nullptr;
    out["rest_of_plan"] = json::array();
  }
  // What simply going on with the plan would cost, beside the answer.
  out["continue_cost"] = answer.continue_cost >= 0 ? json(answer.continue_cost) : json();
  if (!answer.disabled_actions.empty()) {
    out["disabled_actions"] = answer.disabled_actions.size();
    out["disabled_examples"] = std::vector<std::string>(
        answer.disabled_actions.begin(),
        answer.disabled_actions.begin() + std::min<std::size_t>(5, answer.disabled_actions.size()));
  }
  if (!answer.help.empty()) {
    json help = json::array();
    for (const HelpNeeded& h : answer.help) help.push_back({{"fluent", h.atom}, {"by", h.action}});
    out["help"] = help;
  }
  out["search"] = {{"expanded", answer.expanded},
                   {"online_budget", query.online_budget},
                   {"budget_hit", answer.budget_hit}};
  if (!answer.reason.empty()) out["reason"] = answer.reason;
  if (answer.replan_search) out["replan"] = answer.replan_search->to_json();
  return out;
}

}  // namespace mars::reactive
