// The cheap test of who could help: whether facts can be made true from a state with some
// operators when deletes are ignored. Unreachable relaxed means unreachable for real, so
// "nobody can help" is proved before anyone searches.
#pragma once

#include <vector>

#include "sas/task.h"

namespace mars::reactive {

// Per fact of `facts`: whether the operators marked in `allowed` reach it from `state`,
// ignoring deletes.
std::vector<char> relaxed_reachable(const sas::Task& task, const std::vector<char>& allowed,
                                    const std::vector<int>& state,
                                    const std::vector<sas::Fact>& facts);

}  // namespace mars::reactive
