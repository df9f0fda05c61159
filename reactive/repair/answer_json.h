// A repair answer as the JSON `mars repair` prints (docs/ts-format.md, "Repair answers"):
// status, where the state was found, what the observation was read as, the recovery and
// the rest of the plan as PDDL actions, costs, and why nothing cheaper or nearer exists.
#pragma once

#include <nlohmann/json.hpp>

#include "reactive/repair/repair.h"

namespace mars::reactive {

nlohmann::json answer_to_json(const TransitionSystem& ts, const RepairQuery& query,
                              const RepairAnswer& answer);

}  // namespace mars::reactive
