// The JSON form of a validation report ("format": "mars-validation", "version": 1), what
// `mars validate --json` prints; kept apart so that only writers see nlohmann-json.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "validate/validator.h"

namespace mars::validate {

//   {"format": "mars-validation", "version": 1, "valid": false, "plan": "p01.plan",
//    "length": 11, "steps_executed": 2, "cost": 2, "unit_cost": true, "reported_cost": 11,
//    "issues": [{"kind": "not-applicable", "step": 3, "action": "(navigate rover-a w2 w1)",
//                "line": 3, "message": "...", "reasons": ["(at rover-a w2) is false"]}]}
// "reported_cost" is null when the plan file states none; "step" is 0 and "action" empty
// for goal and cost issues; nested reasons keep their two-space indentation. A temporal plan's
// report adds "temporal": true, "makespan", "epsilon", "reported_makespan", "failure_time"
// (the first issue's time, or null) and each issue's "time".
nlohmann::json report_to_json(const ValidationReport& report);

}  // namespace mars::validate
