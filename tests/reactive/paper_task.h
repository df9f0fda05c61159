// A hand-built SAS+ version of the paper's Mars example (section 4), laid out as the
// translator lays out domains/mars + problems/mars/paper.pddl, so the reactive planner can
// be tested without the PDDL front end; the PDDL flow is tested in pddl_flow_test.cpp.
#pragma once

#include <string>
#include <vector>

#include "planner/plan.h"
#include "sas/task.h"

namespace mars::test {

sas::Task paper_task();
// The paper's plan: (navigate rover-a w2 w1) (sample-rock ...) (communicate-rock-data ...).
planner::Plan paper_plan(const sas::Task& task);
int operator_index(const sas::Task& task, const std::string& name);
// The state with the atoms of `true_atoms` set (others of their variables unset), starting
// from `state`.
std::vector<int> with_atoms(const sas::Task& task, std::vector<int> state,
                            const std::vector<std::string>& true_atoms);

}  // namespace mars::test
