// Checking a plan step against the action it names, for the classical and the temporal
// validator alike: the closest name for a typo, the action's signature, and whether the
// arguments fit its parameters (count, objects, types). Internal to validate/.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "parser/ast.h"
#include "validate/compiled.h"
#include "validate/plan_reader.h"
#include "validate/validator.h"
#include "validate/world.h"

namespace mars::validate {

// " (did you mean 'navigate'?)" when one name is close, else "".
std::string suggestion(const std::string& name, const std::vector<std::string>& candidates);

// "(navigate ?r - rover ?from - waypoint ?to - waypoint)"
std::string signature(const std::string& name, const std::vector<pddl::TypedName>& parameters);

// Why the arguments of `step` do not fit the parameters (count, unknown object, type), or
// nothing; fills `objects` with the argument ids. `where()` names the step in messages.
std::optional<std::pair<IssueKind, std::string>> check_arguments(
    World& world, const std::vector<CVariable>& parameters, const std::string& action_name,
    const std::string& action_signature, const PlanStep& step,
    const std::function<std::string()>& where, std::vector<int>& objects);

}  // namespace mars::validate
