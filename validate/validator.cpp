#include "validate/validator.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <unordered_map>

#include "core/error.h"
#include "validate/evaluator.h"
#include "validate/world.h"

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

std::string signature(const pddl::Action& action) {
  std::string out = "(" + action.name;
  for (const auto& p : pddl::all_parameters(action)) {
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

std::string type_list(const std::vector<std::string>& types) {
  if (types.empty()) return "object";
  if (types.size() == 1) return types.front();
  std::string out = "one of";
  for (std::size_t i = 0; i < types.size(); ++i) out += (i ? ", " : " ") + types[i];
  return out;
}

// Why the arguments of `step` do not fit `action` (count, unknown object, type), or nothing;
// fills `objects` with the argument ids.
std::optional<std::pair<IssueKind, std::string>> check_arguments(
    World& world, const CAction& action, const pddl::Action& source, const PlanStep& step,
    const std::function<std::string()>& where, std::vector<int>& objects) {
  if (step.args.size() != action.parameters.size()) {
    return std::pair{
        IssueKind::WrongArity,
        fmt::format("{}: {} has {} argument{}, but {} takes {}: {}", where(), to_string(step),
                    step.args.size(), step.args.size() == 1 ? "" : "s", action.name,
                    action.parameters.size(), signature(source))};
  }
  objects.clear();
  for (std::size_t a = 0; a < step.args.size(); ++a) {
    const CVariable& parameter = action.parameters[a];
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
                      parameter.name, action.name, type_list(parameter.types))};
    }
    objects.push_back(object);
  }
  return std::nullopt;
}

bool same_cost(double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(1.0, std::abs(b)); }

}  // namespace

const char* to_string(IssueKind kind) {
  switch (kind) {
    case IssueKind::UnknownAction:
      return "unknown-action";
    case IssueKind::WrongArity:
      return "wrong-arity";
    case IssueKind::UnknownObject:
      return "unknown-object";
    case IssueKind::WrongType:
      return "wrong-type";
    case IssueKind::NotApplicable:
      return "not-applicable";
    case IssueKind::BadCost:
      return "undefined-cost";
    case IssueKind::GoalNotReached:
      return "goal-not-reached";
    case IssueKind::CostMismatch:
      return "cost-mismatch";
  }
  return "unknown";
}

ValidationReport validate_plan(const pddl::Domain& domain, const pddl::Problem& problem,
                               const std::vector<PlanStep>& steps,
                               std::optional<double> reported_cost) {
  World world(domain, problem);
  std::vector<CAction> actions;
  std::unordered_map<std::string, int> action_ids;
  std::vector<std::string> action_names;
  for (const auto& action : domain.actions) {
    action_ids.emplace(action.name, static_cast<int>(actions.size()));
    action_names.push_back(action.name);
    actions.push_back(compile_action(world, action, domain.file));
  }
  int goal_slots = 0;
  std::optional<CCondition> goal;
  if (problem.goal) goal = compile_goal(world, *problem.goal, problem.file, goal_slots);

  ValidationReport report;
  report.plan_length = static_cast<int>(steps.size());
  report.unit_cost = !problem.metric.has_value();
  report.reported_cost = reported_cost;

  Evaluator evaluator(world);
  State state = world.initial_state();
  Binding binding;
  std::vector<int> objects;
  EffectOutcome outcome;  // reused: its vectors keep their capacity from step to step
  const int n = report.plan_length;

  for (int i = 0; i < n; ++i) {
    const PlanStep& step = steps[i];
    // Messages are built only on failure: a valid step allocates no strings.
    auto where = [&] {
      return step.line > 0 ? fmt::format("step {} (line {})", i + 1, step.line)
                           : fmt::format("step {}", i + 1);
    };
    auto stop = [&](IssueKind kind, std::string message, std::vector<std::string> reasons = {}) {
      ValidationIssue issue;
      issue.kind = kind;
      issue.step = i + 1;
      issue.action = to_string(step);
      issue.line = step.line;
      issue.message = std::move(message);
      issue.reasons = std::move(reasons);
      report.issues.push_back(std::move(issue));
    };

    auto found = action_ids.find(step.action);
    if (found == action_ids.end()) {
      stop(IssueKind::UnknownAction,
           fmt::format("{}: {}: the domain has no action '{}'{}", where(), to_string(step),
                       step.action, suggestion(step.action, action_names)));
      break;
    }
    const CAction& action = actions[found->second];
    if (auto misfit =
            check_arguments(world, action, domain.actions[found->second], step, where, objects)) {
      stop(misfit->first, std::move(misfit->second));
      break;
    }

    binding.assign(action.num_slots, -1);
    std::copy(objects.begin(), objects.end(), binding.begin());
    if (action.precondition && !evaluator.holds(*action.precondition, state, binding)) {
      std::vector<std::string> reasons;
      evaluator.explain(*action.precondition, state, binding, 0, reasons);
      stop(IssueKind::NotApplicable,
           fmt::format("{}: {} is not applicable: its precondition is false in the state before it",
                       where(), to_string(step)),
           std::move(reasons));
      break;
    }
    outcome.adds.clear();
    outcome.deletes.clear();
    outcome.cost = 0;
    outcome.cost_errors.clear();
    if (action.effect) evaluator.collect(*action.effect, state, binding, outcome);
    if (!report.unit_cost && !outcome.cost_errors.empty()) {
      stop(IssueKind::BadCost,
           fmt::format("{}: {} increases total-cost by an undefined amount", where(),
                       to_string(step)),
           outcome.cost_errors);
      break;
    }
    // PDDL semantics: all conditions were read in the old state; deletes first, then adds.
    state.resize(world.num_atoms(), 0);
    for (int atom : outcome.deletes) state[atom] = 0;
    for (int atom : outcome.adds) state[atom] = 1;
    report.cost += report.unit_cost ? 1.0 : outcome.cost;
    ++report.steps_executed;
  }

  if (report.steps_executed == n) {
    binding.assign(goal_slots, -1);
    if (goal && !evaluator.holds(*goal, state, binding)) {
      ValidationIssue issue;
      issue.kind = IssueKind::GoalNotReached;
      issue.message = n == 0
                          ? "the goal does not hold in the initial state (the plan is empty)"
                          : fmt::format("the goal does not hold after the last step (step {})", n);
      evaluator.explain(*goal, state, binding, 0, issue.reasons);
      report.issues.push_back(std::move(issue));
    }
    if (reported_cost && !same_cost(*reported_cost, report.cost)) {
      ValidationIssue issue;
      issue.kind = IssueKind::CostMismatch;
      issue.message = fmt::format(
          "the plan file states cost {}, but the plan costs {}{}", *reported_cost, report.cost,
          report.unit_cost ? " (the problem has no :metric, so each step costs 1)"
                           : " (the sum of its total-cost increases)");
      report.issues.push_back(std::move(issue));
    }
  }
  report.valid = report.issues.empty();
  return report;
}

ValidationReport validate_plan_text(const pddl::Domain& domain, const pddl::Problem& problem,
                                    const std::string& plan_text, const std::string& file_name) {
  ParsedPlan plan = parse_plan_text(plan_text, file_name);
  ValidationReport report = validate_plan(domain, problem, plan.steps, plan.reported_cost);
  report.plan_file = file_name;
  return report;
}

std::string ValidationReport::to_text() const {
  if (valid)
    return fmt::format("valid, {} step{}, cost {}", plan_length, plan_length == 1 ? "" : "s", cost);
  std::string out;
  for (const auto& issue : issues) {
    if (!out.empty()) out += "\n";
    out += "not valid: " + issue.message;
    if (!issue.reasons.empty()) out += ":";
    for (const auto& reason : issue.reasons) out += "\n  " + reason;
  }
  return out;
}

}  // namespace mars::validate
