// Answers checked in the world they speak of: a plan run with the validator's semantics on
// the PDDL problem whose :init is the world as the sensors read it.
#pragma once

#include <string>
#include <vector>

#include "sas/pddl_text.h"

namespace mars::reactive {

// Whether `actions`, run from `world` (true atoms) on the domain of `pddl`, reach the
// problem's goal; false with `why_not` (the step that fails, or the goal that does not hold).
bool plan_reaches_goal(const sas::PddlText& pddl, const std::vector<std::string>& world,
                       const std::vector<std::string>& actions, std::string& why_not);

}  // namespace mars::reactive
