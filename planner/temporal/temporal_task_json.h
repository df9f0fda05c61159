// The durative actions of a temporal task as JSON, the "temporal_task" that plan.json holds
// beside "task" (whose operators are their snaps):
//   {"minimize_makespan": bool,
//    "actions": [{"name", "start": op, "end": op, "over_all": [[var, value], ..],
//                 "duration": [min, max]}]}
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "sas/temporal_task.h"

namespace mars::planner::temporal {

nlohmann::json temporal_actions_to_json(const sas::TemporalTask& task);

// The temporal task of `task` and the JSON at `key`. Throws mars::InputError naming `file`
// and the key when it does not fit (an operator out of range or named twice, a fact out of
// range, a duration that is not an interval).
sas::TemporalTask temporal_task_from_json(const nlohmann::json& json, const sas::Task& task,
                                          const std::string& file, const std::string& key);

}  // namespace mars::planner::temporal
