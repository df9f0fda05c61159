#include "planner/temporal/temporal_task_json.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/json_reader.h"

namespace mars::planner::temporal {

nlohmann::json temporal_actions_to_json(const sas::TemporalTask& task) {
  nlohmann::json actions = nlohmann::json::array();
  for (const sas::DurativeAction& a : task.actions) {
    nlohmann::json over_all = nlohmann::json::array();
    for (const sas::Fact& f : a.over_all) over_all.push_back({f.var, f.value});
    actions.push_back({{"name", a.name},
                       {"start", a.start_operator},
                       {"end", a.end_operator},
                       {"over_all", std::move(over_all)},
                       {"duration", {a.min_duration, a.max_duration}}});
  }
  return {{"minimize_makespan", task.minimize_makespan}, {"actions", std::move(actions)}};
}

sas::TemporalTask temporal_task_from_json(const nlohmann::json& json, const sas::Task& task,
                                          const std::string& file, const std::string& key) {
  const JsonReader in(file);
  in.object(json, key);
  sas::TemporalTask out;
  out.task = task;
  if (const auto* m = in.find(json, "minimize_makespan", key))
    out.minimize_makespan = in.boolean(*m, json_key(key, "minimize_makespan"));
  const std::string actions_key = json_key(key, "actions");
  const auto& actions = in.array(in.member(json, "actions", key), actions_key);
  std::vector<char> used(task.num_operators(), 0);
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const std::string k = json_index(actions_key, i);
    const nlohmann::json& a = in.object(actions[i], k);
    sas::DurativeAction action;
    action.name = in.string(in.member(a, "name", k), json_key(k, "name"));
    for (const char* which : {"start", "end"}) {
      const std::string op_key = json_key(k, which);
      const int op = in.integer(in.member(a, which, k), op_key);
      if (op < 0 || op >= task.num_operators())
        in.fail(op_key, fmt::format("operator {} out of range (the task has {})", op,
                                    task.num_operators()));
      if (used[op]) in.fail(op_key, fmt::format("operator {} is a snap of two actions", op));
      used[op] = 1;
      (which[0] == 's' ? action.start_operator : action.end_operator) = op;
    }
    const std::string over_key = json_key(k, "over_all");
    const auto& over_all = in.array(in.member(a, "over_all", k), over_key);
    for (std::size_t j = 0; j < over_all.size(); ++j) {
      const std::string f_key = json_index(over_key, j);
      const auto& f = in.array(over_all[j], f_key);
      if (f.size() != 2) in.fail(f_key, "expected [var, value]");
      const sas::Fact fact{in.integer(f[0], f_key + "[0]"), in.integer(f[1], f_key + "[1]")};
      if (fact.var < 0 || fact.var >= task.num_variables() || fact.value < 0 ||
          fact.value >= task.variables[fact.var].domain_size())
        in.fail(f_key, "fact out of range");
      if (!action.over_all.empty() && action.over_all.back().var >= fact.var)
        in.fail(f_key, "facts not sorted by variable, or one variable twice");
      action.over_all.push_back(fact);
    }
    const std::string d_key = json_key(k, "duration");
    const auto& d = in.array(in.member(a, "duration", k), d_key);
    if (d.size() != 2) in.fail(d_key, "expected [min, max]");
    action.min_duration = in.number(d[0], d_key + "[0]");
    action.max_duration = in.number(d[1], d_key + "[1]");
    if (!std::isfinite(action.min_duration) || !std::isfinite(action.max_duration) ||
        action.min_duration < 0 || action.max_duration < action.min_duration)
      in.fail(d_key, "expected 0 <= min <= max");
    out.actions.push_back(std::move(action));
  }
  return out;
}

}  // namespace mars::planner::temporal
