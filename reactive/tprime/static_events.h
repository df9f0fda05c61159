// Static atoms as state variables of T'. The translator compiles away the atoms no action
// changes ("(can_traverse rover0 w1 w2)"), so a T' over the task could not hold the state
// "that traverse is gone" — the paper's own failure on the IPC rovers domain. For the
// static preconditions of the plan's actions, mars extend adds one binary variable each
// (true in every plan state, no operator changes it) and makes it a precondition of every
// operator that relied on the atom; the second situation then seeds it false like any
// other precondition fluent, and recoveries that avoid it are found by the same searches.
#pragma once

#include <string>
#include <vector>

#include "sas/task.h"

namespace mars::reactive {

// The static atoms (indices into task.static_atoms) that the plan's operators relied on, in
// order of first use: of `predicates` when it is not empty; otherwise of static predicates
// with two or more arguments, or of all of them when `unary_too`.
std::vector<int> plan_static_atoms(const sas::Task& task, const std::vector<int>& plan_operators,
                                   const std::vector<std::string>& predicates, bool unary_too);

// The task with one variable per atom of `atoms` (appended after the task's variables).
sas::Task with_static_variables(const sas::Task& task, const std::vector<int>& atoms);

// "(pred a b)" -> "pred(a, b)", Fast Downward's value-name form.
std::string fd_atom_name(const std::string& pddl_atom);

}  // namespace mars::reactive
