// What the reactive tests that speak of the world share: planning a PDDL problem in
// process (keeping the PDDL text, as plan.json does), writing an observed state as PDDL
// atoms, and checking an answer where it matters: executed on the PDDL itself by the
// validator, from a problem whose :init is the observed state.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "reactive/repair/repair.h"
#include "validate/validator.h"

namespace mars::test {

struct Planned {
  sas::Task task;
  planner::Plan plan;
  sas::PddlText pddl;
};
// Translates and plans (default configuration) within `seconds`; nullopt when no plan.
std::optional<Planned> plan_pddl(const std::filesystem::path& domain,
                                 const std::filesystem::path& problem, double seconds = 20);

// The true fluent atoms of a SAS+ state of `task` ("(at rover0 waypoint1)"), as a user
// lists them: the constant ones too ("(available rover0)"), the static atoms T' keeps as
// variables not (listing some atoms of a static predicate would make the others false).
std::vector<std::string> fluent_atoms(const sas::Task& task, const std::vector<int>& state);

// Observed atoms as a test writes them (no file behind them).
reactive::ObservedAtoms observed(const std::vector<std::string>& true_atoms,
                                 const std::vector<std::string>& false_atoms = {});

// The answer's actions (recovery then the rest of the plan, or the new plan) validated
// on the PDDL from the observed state.
validate::ValidationReport check_in_world(const reactive::TransitionSystem& ts,
                                          const reactive::Observation& observation,
                                          const reactive::RepairAnswer& answer);

// The PDDL action names of an answer's recovery.
std::vector<std::string> recovery_actions(const reactive::TransitionSystem& ts,
                                          const reactive::RepairAnswer& answer);

}  // namespace mars::test
