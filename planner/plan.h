// A plan for a SAS+ task: executing it, and its IPC text. plan.json, the file that carries a
// plan with its task, is planner/plan_file.h.
#pragma once

#include <string>
#include <vector>

#include "sas/task.h"

namespace mars::planner {

struct Plan {
  std::vector<int> operators;  // indices into task.operators, in order
  long long cost = 0;          // sum of operator costs
};

// Applies `plan` from `state`; returns the states s_0 .. s_n it passes through, or throws
// mars::InputError naming the first step whose operator is not applicable.
std::vector<std::vector<int>> execute(const sas::Task& task, const std::vector<int>& state,
                                      const std::vector<int>& plan_operators);
bool is_applicable(const sas::Task& task, const std::vector<int>& state, int op);
std::vector<int> successor(const sas::Task& task, const std::vector<int>& state, int op);
bool satisfies_goal(const sas::Task& task, const std::vector<int>& state);

// "navigate rover0 w1 w2" -> "(navigate rover0 w1 w2)"
std::string pddl_action(const std::string& operator_name);

// IPC plan format: "(action arg ...)" lines and "; cost = N (unit cost)" or "(general cost)".
std::string plan_to_ipc(const sas::Task& task, const Plan& plan);

}  // namespace mars::planner
