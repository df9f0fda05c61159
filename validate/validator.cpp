#include "validate/validator.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <unordered_map>

#include "core/error.h"
#include "parser/atom_text.h"
#include "validate/evaluator.h"
#include "validate/execution.h"
#include "validate/step_check.h"
#include "validate/temporal.h"
#include "validate/world.h"

namespace mars::validate {
namespace {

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
    case IssueKind::BadDuration:
      return "bad-duration";
    case IssueKind::InvariantFalse:
      return "over-all-false";
    case IssueKind::Mutex:
      return "mutex";
    case IssueKind::MakespanMismatch:
      return "makespan-mismatch";
  }
  return "unknown";
}

struct Execution::Impl {
  World world;
  std::vector<CAction> actions;
  std::unordered_map<std::string, int> action_ids;
  std::vector<std::string> action_names;
  const pddl::Domain& domain;
  bool unit_cost;
  int goal_slots = 0;
  std::optional<CCondition> goal;
  Evaluator evaluator;
  State state;
  Binding binding;
  std::vector<int> objects;
  EffectOutcome outcome;  // reused: its vectors keep their capacity from step to step
  double last_cost = 0;

  Impl(const pddl::Domain& d, const pddl::Problem& problem)
      : world(d, problem), domain(d), unit_cost(!problem.metric.has_value()), evaluator(world) {
    for (const auto& action : d.actions) {
      action_ids.emplace(action.name, static_cast<int>(actions.size()));
      action_names.push_back(action.name);
      actions.push_back(compile_action(world, action, d.file));
    }
    if (problem.goal) goal = compile_goal(world, *problem.goal, problem.file, goal_slots);
    state = world.initial_state();
  }
};

Execution::Execution(const pddl::Domain& domain, const pddl::Problem& problem)
    : impl_(std::make_unique<Impl>(domain, problem)) {}
Execution::~Execution() = default;
Execution::Execution(Execution&&) noexcept = default;
double Execution::last_cost() const { return impl_->last_cost; }
bool Execution::unit_cost() const { return impl_->unit_cost; }

std::optional<ValidationIssue> Execution::apply(const PlanStep& step, int number) {
  Impl& x = *impl_;
  // Messages are built only on failure: a valid step allocates no strings.
  auto where = [&] {
    return step.line > 0 ? fmt::format("step {} (line {})", number, step.line)
                         : fmt::format("step {}", number);
  };
  auto stop = [&](IssueKind kind, std::string message, std::vector<std::string> reasons = {}) {
    ValidationIssue issue;
    issue.kind = kind;
    issue.step = number;
    issue.action = to_string(step);
    issue.line = step.line;
    issue.message = std::move(message);
    issue.reasons = std::move(reasons);
    return issue;
  };
  auto found = x.action_ids.find(step.action);
  if (found == x.action_ids.end())
    return stop(IssueKind::UnknownAction,
                fmt::format("{}: {}: the domain has no action '{}'{}", where(), to_string(step),
                            step.action, suggestion(step.action, x.action_names)));
  const CAction& action = x.actions[found->second];
  if (auto misfit = check_arguments(
          x.world, action.parameters, action.name,
          signature(action.name, pddl::all_parameters(x.domain.actions[found->second])), step,
          where, x.objects))
    return stop(misfit->first, std::move(misfit->second));
  x.binding.assign(action.num_slots, -1);
  std::copy(x.objects.begin(), x.objects.end(), x.binding.begin());
  if (action.precondition && !x.evaluator.holds(*action.precondition, x.state, x.binding)) {
    std::vector<std::string> reasons;
    x.evaluator.explain(*action.precondition, x.state, x.binding, 0, reasons);
    return stop(IssueKind::NotApplicable,
                fmt::format("{}: {} is not applicable: its precondition is false in the state "
                            "before it",
                            where(), to_string(step)),
                std::move(reasons));
  }
  x.outcome.adds.clear();
  x.outcome.deletes.clear();
  x.outcome.cost = 0;
  x.outcome.cost_errors.clear();
  if (action.effect) x.evaluator.collect(*action.effect, x.state, x.binding, x.outcome);
  if (!x.unit_cost && !x.outcome.cost_errors.empty())
    return stop(
        IssueKind::BadCost,
        fmt::format("{}: {} increases total-cost by an undefined amount", where(), to_string(step)),
        x.outcome.cost_errors);
  // PDDL semantics: all conditions were read in the old state; deletes first, then adds.
  x.state.resize(x.world.num_atoms(), 0);
  for (int atom : x.outcome.deletes) x.state[atom] = 0;
  for (int atom : x.outcome.adds) x.state[atom] = 1;
  x.last_cost = x.unit_cost ? 1.0 : x.outcome.cost;
  return std::nullopt;
}

std::optional<ValidationIssue> Execution::goal_issue(const std::string& message) {
  Impl& x = *impl_;
  x.binding.assign(x.goal_slots, -1);
  if (!x.goal || x.evaluator.holds(*x.goal, x.state, x.binding)) return std::nullopt;
  ValidationIssue issue;
  issue.kind = IssueKind::GoalNotReached;
  issue.message = message;
  x.evaluator.explain(*x.goal, x.state, x.binding, 0, issue.reasons);
  return issue;
}

void Execution::set_atom(const std::string& atom, bool value) {
  Impl& x = *impl_;
  std::size_t pos = 0;
  const pddl::AtomText parsed = pddl::read_atom(atom, pos, "atom");
  const bool known = std::any_of(
      x.domain.predicates.begin(), x.domain.predicates.end(), [&](const pddl::PredicateDecl& p) {
        return p.name == parsed.name && p.parameters.size() == parsed.args.size();
      });
  if (!known)
    throw InputError::in_file(
        "event", fmt::format("{}: the domain has no predicate {} of {} arguments", atom,
                             parsed.name, parsed.args.size()));
  std::vector<int> tuple{x.world.predicate_id(parsed.name)};
  for (const std::string& arg : parsed.args) {
    const int object = x.world.object_id(arg);
    if (object < 0)
      throw InputError::in_file("event",
                                fmt::format("'{}' in {} is no object of the problem", arg, atom));
    tuple.push_back(object);
  }
  const int id = x.world.intern_atom(tuple);
  x.state.resize(x.world.num_atoms(), 0);
  x.state[id] = value ? 1 : 0;
}

std::vector<std::string> Execution::true_atoms() const {
  std::vector<std::string> out;
  for (int atom = 0; atom < static_cast<int>(impl_->state.size()); ++atom)
    if (impl_->state[atom]) out.push_back(impl_->world.atom_text(atom));
  return out;
}

ValidationReport validate_plan(const pddl::Domain& domain, const pddl::Problem& problem,
                               const std::vector<PlanStep>& steps,
                               std::optional<double> reported_cost) {
  if (!domain.durative_actions.empty()) {
    ParsedPlan plan;
    plan.steps = steps;
    plan.reported_cost = reported_cost;
    return validate_temporal_plan(domain, problem, plan);
  }
  Execution execution(domain, problem);
  ValidationReport report;
  report.plan_length = static_cast<int>(steps.size());
  report.unit_cost = execution.unit_cost();
  report.reported_cost = reported_cost;
  const int n = report.plan_length;
  for (int i = 0; i < n; ++i) {
    if (auto issue = execution.apply(steps[i], i + 1)) {
      report.issues.push_back(std::move(*issue));
      break;
    }
    report.cost += execution.last_cost();
    ++report.steps_executed;
  }
  if (report.steps_executed == n) {
    if (auto issue = execution.goal_issue(
            n == 0 ? "the goal does not hold in the initial state (the plan is empty)"
                   : fmt::format("the goal does not hold after the last step (step {})", n)))
      report.issues.push_back(std::move(*issue));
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
                                    const std::string& plan_text, const std::string& file_name,
                                    double epsilon) {
  ParsedPlan plan = parse_plan_text(plan_text, file_name);
  if (!domain.durative_actions.empty()) {
    ValidationReport report = validate_temporal_plan(domain, problem, plan, epsilon);
    report.plan_file = file_name;
    return report;
  }
  ValidationReport report = validate_plan(domain, problem, plan.steps, plan.reported_cost);
  report.plan_file = file_name;
  return report;
}

std::string ValidationReport::to_text() const {
  if (valid && temporal)
    return fmt::format("valid, {} step{}, makespan {}", plan_length, plan_length == 1 ? "" : "s",
                       time_text(makespan));
  if (valid)
    return fmt::format("valid, {} step{}, cost {}", plan_length, plan_length == 1 ? "" : "s", cost);
  std::string out;
  for (const auto& issue : issues) {
    if (!out.empty()) out += "\n";
    out += "not valid: ";
    if (issue.time) out += "at " + time_text(*issue.time) + ": ";
    out += issue.message;
    if (!issue.reasons.empty()) out += ":";
    for (const auto& reason : issue.reasons) out += "\n  " + reason;
  }
  return out;
}

}  // namespace mars::validate
