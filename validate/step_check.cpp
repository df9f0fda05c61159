#include "validate/step_check.h"

#include <fmt/format.h>

#include <algorithm>

namespace mars::validate {
namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string type_list(const std::vector<std::string>& types) {
  if (types.empty()) return "object";
  if (types.size() == 1) return types.front();
  std::string out = "one of";
  for (std::size_t i = 0; i < types.size(); ++i) out += (i ? ", " : " ") + types[i];
  return out;
}

}  // namespace

// " (did you mean 'navigate'?)" when one name is close, else "".
std::string suggestion(const std::string& name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, name.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(name, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best.empty() ? "" : fmt::format(" (did you mean '{}'?)", best);
}

std::string signature(const std::string& name, const std::vector<pddl::TypedName>& parameters) {
  std::string out = "(" + name;
  for (const auto& p : parameters) {
    out += " " + p.name + " - ";
    if (p.types.size() == 1) {
      out += p.types.front();
    } else if (p.types.empty()) {
      out += "object";
    } else {
      out += "(either";
      for (const auto& t : p.types) out += " " + t;
      out += ")";
    }
  }
  return out + ")";
}

std::optional<std::pair<IssueKind, std::string>> check_arguments(
    World& world, const std::vector<CVariable>& parameters, const std::string& action_name,
    const std::string& action_signature, const PlanStep& step,
    const std::function<std::string()>& where, std::vector<int>& objects) {
  if (step.args.size() != parameters.size()) {
    return std::pair{
        IssueKind::WrongArity,
        fmt::format("{}: {} has {} argument{}, but {} takes {}: {}", where(), to_string(step),
                    step.args.size(), step.args.size() == 1 ? "" : "s", action_name,
                    parameters.size(), action_signature)};
  }
  objects.clear();
  for (std::size_t a = 0; a < step.args.size(); ++a) {
    const CVariable& parameter = parameters[a];
    const int object = world.object_id(step.args[a]);
    if (object < 0) {
      std::vector<std::string> fitting;  // the objects the parameter accepts
      for (int o : *parameter.objects) fitting.push_back(world.object_name(o));
      return std::pair{
          IssueKind::UnknownObject,
          fmt::format("{}: {}: argument {} ({}) is '{}', which is neither an object of the "
                      "problem nor a constant of the domain{}",
                      where(), to_string(step), a + 1, parameter.name, step.args[a],
                      suggestion(step.args[a], fitting))};
    }
    if (!world.has_type(object, parameter.types)) {
      return std::pair{
          IssueKind::WrongType,
          fmt::format("{}: {}: argument {} is {}, of type {}, but parameter {} of {} needs type {}",
                      where(), to_string(step), a + 1, step.args[a], world.object_type_text(object),
                      parameter.name, action_name, type_list(parameter.types))};
    }
    objects.push_back(object);
  }
  return std::nullopt;
}

}  // namespace mars::validate
