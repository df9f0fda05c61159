// A TemporalTask as JSON and its consistency check. The JSON sits beside the SAS+ task (as
// in plan.json and `mars translate -o task.json`):
//   "task": {...sas/task_json.h...},
//   "temporal_task": {"minimize_makespan": true,
//                     "durative_actions": [{"name": "navigate r w1 w2", "start": 3, "end": 4,
//                                           "over_all": [[var, value], ..],
//                                           "min_duration": 5, "max_duration": 5}]}
// "start" and "end" index task.operators.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "sas/temporal_task.h"

namespace mars::sas {

// The "temporal_task" object (the task itself goes under "task" through task_to_json).
nlohmann::json temporal_to_json(const TemporalTask& temporal);

// Reads both objects; throws InputError naming `file` and the key
// ("temporal_task.durative_actions[2].end") when they do not fit together.
TemporalTask temporal_from_json(const nlohmann::json& task, const nlohmann::json& temporal,
                                const std::string& file, const std::string& task_key = "task",
                                const std::string& temporal_key = "temporal_task");

// What every stage relies on: sas::validate of the task, and each durative action names two
// different operators "NAME [start]" and "NAME [end]" of it, over-all facts in range and
// sorted by var (one per var), 0 <= min_duration <= max_duration, finite. Throws
// InternalError naming the first violation.
void validate_temporal(const TemporalTask& temporal);

}  // namespace mars::sas
