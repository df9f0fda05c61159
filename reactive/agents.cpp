#include "reactive/agents.h"

#include <fmt/format.h>

#include <cctype>
#include <sstream>

#include "core/error.h"

namespace mars::reactive {
namespace {

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

bool has_argument(const std::string& operator_name, const std::string& agent) {
  std::istringstream words(lower(operator_name));
  std::string word;
  words >> word;  // the action's name is not an argument
  while (words >> word)
    if (word == agent) return true;
  return false;
}

}  // namespace

std::vector<int> agent_operators(const sas::Task& task, const std::string& agent) {
  std::vector<int> out;
  const std::string wanted = lower(agent);
  for (int op = 0; op < task.num_operators(); ++op)
    if (wanted.empty() || has_argument(task.operators[op].name, wanted)) out.push_back(op);
  if (!wanted.empty() && out.empty())
    throw UsageError(fmt::format("no operator has the agent '{}' among its arguments", agent));
  return out;
}

}  // namespace mars::reactive
