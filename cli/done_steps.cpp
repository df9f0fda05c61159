#include "cli/done_steps.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "core/error.h"

namespace mars::cli {

std::vector<char> done_flags(const std::vector<int>& steps, int plan_length,
                             const std::string& where) {
  std::vector<char> done(plan_length, 0);
  for (int step : steps) {
    if (step < 1 || step > plan_length)
      throw UsageError(
          fmt::format("{}: step {} is not a step of the plan (1 .. {})", where, step, plan_length));
    done[step - 1] = 1;
  }
  return done;
}

std::vector<char> done_flags_of_key(const nlohmann::json& value, int plan_length,
                                    const std::string& file) {
  std::vector<int> steps;
  if (!value.is_array())
    throw InputError::in_file(file, "key 'done': expected a list of step numbers");
  for (const auto& k : value) {
    if (!k.is_number_integer())
      throw InputError::in_file(file, "key 'done': expected a list of step numbers");
    steps.push_back(k.get<int>());
  }
  try {
    return done_flags(steps, plan_length, "key 'done'");
  } catch (const UsageError& e) {
    throw InputError::in_file(file, e.what());
  }
}

}  // namespace mars::cli
