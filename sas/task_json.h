// The SAS+ task as JSON, the form plan.json and ts.json embed so that later stages never
// re-read PDDL. Layout (documented in docs/formats.md):
//   {"use_metric": bool, "variables": [{"name", "axiom_layer", "values": [..]}],
//    "mutex_groups": [[[var, value], ..], ..], "initial_state": [..], "goal": [[var, value]],
//    "operators": [{"name", "cost", "pre": [[var, value]],
//                   "eff": [[var, value] | [var, value, [[var, value], ..]]]}],
//    "static_atoms": ["(pred a b)", ..]}
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "sas/task.h"

namespace mars::sas {

nlohmann::json task_to_json(const Task& task);

// Throws mars::InputError naming `file` and the JSON key (e.g. "task.operators[3].pre")
// when the value does not fit; the result passes sas::validate.
Task task_from_json(const nlohmann::json& json, const std::string& file,
                    const std::string& key_prefix = "task");

}  // namespace mars::sas
