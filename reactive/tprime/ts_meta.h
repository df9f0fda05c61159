// The parts of T' that do not grow with its states: how it was built (options, figures),
// the plan, its kernels, the task and the PDDL it came from. Both stored forms carry them
// as the same JSON object: ts.json at its top level, the binary T' in its "meta" section.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/json_reader.h"
#include "reactive/tprime/transition_system.h"

namespace mars::reactive {

nlohmann::json ts_meta_to_json(const TransitionSystem& ts);

// Fills everything but the states, the per-state fields and the transitions (and checks
// that the plan executes on the task). Throws JsonKeyError naming the key.
void ts_meta_from_json(const nlohmann::json& json, const JsonReader& in, TransitionSystem& ts);

}  // namespace mars::reactive
