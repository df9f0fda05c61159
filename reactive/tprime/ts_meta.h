// The parts of T' that do not grow with its states, as JSON: how it was built (options,
// figures), the plan, its kernels, the task and the PDDL it came from, at the top level of
// ts.json. (The binary T' holds them as arrays, reactive/tprime/ts_binary.h.)
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "reactive/tprime/transition_system.h"

namespace mars {
class JsonReader;
}

namespace mars::reactive {

nlohmann::json ts_meta_to_json(const TransitionSystem& ts);
// What people and tools read of T' at a glance (options, figures, plan, sizes): ts.json has
// it at its top level, the binary T' in its "meta" section, which mars itself never reads.
nlohmann::json ts_summary_to_json(const TransitionSystem& ts);

// Fills everything but the states, the per-state fields and the transitions (and checks
// that the plan executes on the task). Throws JsonKeyError naming the key.
void ts_meta_from_json(const nlohmann::json& json, const JsonReader& in, TransitionSystem& ts);

}  // namespace mars::reactive
