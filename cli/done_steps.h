// The plan steps done, as `mars repair` and `mars assist` take them: `--done 1,2,5` or a
// stream line's "done": [1, 2, 5] (1-based step numbers), one flag per plan step inside.
// A team ahead of the plan's order (docs/ts-format.md, "Kernels of the steps still to run").
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace mars::cli {

// The steps (1-based numbers) as one flag per plan step. Throws UsageError naming `where`
// (the option or key) for a number outside 1 .. plan_length.
std::vector<char> done_flags(const std::vector<int>& steps, int plan_length,
                             const std::string& where);

// The "done" key of a stream line read from `file`: a list of step numbers. Throws
// InputError naming the file and the key.
std::vector<char> done_flags_of_key(const nlohmann::json& value, int plan_length,
                                    const std::string& file);

}  // namespace mars::cli
