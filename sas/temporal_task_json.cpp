#include "sas/temporal_task_json.h"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <tuple>

#include "core/error.h"
#include "core/json_reader.h"
#include "sas/task_json.h"

namespace mars::sas {

using nlohmann::json;

json temporal_to_json(const TemporalTask& temporal) {
  json actions = json::array();
  for (const DurativeAction& a : temporal.actions) {
    json over_all = json::array();
    for (const Fact& f : a.over_all) over_all.push_back(json::array({f.var, f.value}));
    actions.push_back({{"name", a.name},
                       {"start", a.start_operator},
                       {"end", a.end_operator},
                       {"over_all", std::move(over_all)},
                       {"min_duration", a.min_duration},
                       {"max_duration", a.max_duration}});
  }
  return {{"minimize_makespan", temporal.minimize_makespan},
          {"durative_actions", std::move(actions)}};
}

void validate_temporal(const TemporalTask& temporal) {
  const Task& task = temporal.task;
  validate(task);
  for (std::size_t i = 0; i < temporal.actions.size(); ++i) {
    const DurativeAction& a = temporal.actions[i];
    const std::string where = fmt::format("durative action {} '{}'", i, a.name);
    auto check_operator = [&](int index, const char* snap) {
      if (index < 0 || index >= task.num_operators())
        throw InternalError(fmt::format("{}: {} operator {} out of range", where, snap, index));
      if (task.operators[index].name != fmt::format("{} [{}]", a.name, snap))
        throw InternalError(fmt::format("{}: operator {} is '{}', not its {} snap", where, index,
                                        task.operators[index].name, snap));
    };
    check_operator(a.start_operator, "start");
    check_operator(a.end_operator, "end");
    for (std::size_t k = 0; k < a.over_all.size(); ++k) {
      const Fact& f = a.over_all[k];
      if (f.var < 0 || f.var >= task.num_variables() || f.value < 0 ||
          f.value >= task.variables[f.var].domain_size())
        throw InternalError(fmt::format("{}: over-all fact out of range", where));
      if (k > 0 && a.over_all[k - 1].var >= f.var)
        throw InternalError(fmt::format("{}: over-all facts not sorted by variable", where));
    }
    if (!std::isfinite(a.min_duration) || !std::isfinite(a.max_duration) || a.min_duration < 0 ||
        a.min_duration > a.max_duration)
      throw InternalError(fmt::format("{}: durations {} .. {} are not 0 <= min <= max", where,
                                      a.min_duration, a.max_duration));
  }
}

TemporalTask temporal_from_json(const json& task_json, const json& temporal_json,
                                const std::string& file, const std::string& task_key,
                                const std::string& temporal_key) {
  TemporalTask temporal;
  temporal.task = task_from_json(task_json, file, task_key);
  const JsonReader in(file);
  in.object(temporal_json, temporal_key);
  temporal.minimize_makespan =
      in.boolean(in.member(temporal_json, "minimize_makespan", temporal_key),
                 temporal_key + ".minimize_makespan");
  const std::string list_key = temporal_key + ".durative_actions";
  const json& list = in.array(in.member(temporal_json, "durative_actions", temporal_key), list_key);
  const Task& task = temporal.task;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = fmt::format("{}[{}]", list_key, i);
    const json& item = list[i];
    DurativeAction a;
    a.name = in.string(in.member(item, "name", key), key + ".name");
    a.start_operator = in.integer(in.member(item, "start", key), key + ".start");
    a.end_operator = in.integer(in.member(item, "end", key), key + ".end");
    for (auto [index, name, snap] : {std::tuple{a.start_operator, "start", "[start]"},
                                     std::tuple{a.end_operator, "end", "[end]"}}) {
      if (index < 0 || index >= task.num_operators())
        in.fail(fmt::format("{}.{}", key, name), "operator index out of range");
      if (task.operators[index].name != a.name + " " + snap)
        in.fail(fmt::format("{}.{}", key, name),
                fmt::format("operator {} is '{}', not '{} {}'", index, task.operators[index].name,
                            a.name, snap));
    }
    const std::string over_key = key + ".over_all";
    const json& over = in.array(in.member(item, "over_all", key), over_key);
    for (std::size_t k = 0; k < over.size(); ++k) {
      const std::string fkey = fmt::format("{}[{}]", over_key, k);
      if (!over[k].is_array() || over[k].size() != 2) in.fail(fkey, "expected [var, value]");
      const Fact f{in.integer(over[k][0], fkey + "[0]"), in.integer(over[k][1], fkey + "[1]")};
      if (f.var < 0 || f.var >= task.num_variables()) in.fail(fkey, "variable out of range");
      if (f.value < 0 || f.value >= task.variables[f.var].domain_size())
        in.fail(fkey, "value out of range for its variable");
      if (!a.over_all.empty() && a.over_all.back().var >= f.var)
        in.fail(fkey, "over-all facts must be sorted by variable, one per variable");
      a.over_all.push_back(f);
    }
    a.min_duration = in.number(in.member(item, "min_duration", key), key + ".min_duration");
    a.max_duration = in.number(in.member(item, "max_duration", key), key + ".max_duration");
    if (!std::isfinite(a.min_duration) || a.min_duration < 0)
      in.fail(key + ".min_duration", "must be a number >= 0");
    if (!std::isfinite(a.max_duration) || a.max_duration < a.min_duration)
      in.fail(key + ".max_duration", "must be a number >= min_duration");
    temporal.actions.push_back(std::move(a));
  }
  return temporal;
}

}  // namespace mars::sas
