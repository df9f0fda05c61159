#include "reactive/control/failure_injector.h"

#include "reactive/repair/reground.h"

namespace mars::reactive {

FailureInjector::FailureInjector(const sas::PddlText& pddl, const std::vector<std::string>& team,
                                 const std::vector<ScenarioEvent>& scenario,
                                 const RandomFailures& random, ResourceLimits& limits)
    : pddl_(pddl),
      team_(team),
      scenario_(scenario),
      random_(random),
      limits_(limits),
      rng_(random.seed),
      pending_no_effect_(scenario.size(), 0) {
  for (std::size_t k = 0; k < scenario.size(); ++k) pending_no_effect_[k] = scenario[k].times;
}

void FailureInjector::new_plan(const NewPlanBody& plan) {
  view_.reset();
  if (random_.event_rate <= 0) return;
  // The random model changes variables the rest of the plan reads: it grounds the plan's
  // task as well.
  sas::PddlText now = pddl_;
  if (plan.state) {
    now.problem = problem_from_state(pddl_, *plan.state);
    now.problem_file = "the simulated world";
  }
  std::string why_not;
  view_ = AgentPlan::translate(now, team_, limits_, why_not);
}

void FailureInjector::at_tick(int tick, const std::function<std::vector<std::string>()>& world,
                              const std::deque<std::string>& upcoming, const SetAtom& set) {
  for (const ScenarioEvent& e : scenario_)
    if (e.tick == tick && e.kind == ScenarioEvent::Kind::SetAtom) set(e.atom, e.value, e.key);
  if (random_.event_rate > 0 && uniform() < random_.event_rate)
    random_event(world(), upcoming, set);
}

// A variable the rest of the plan reads takes another value.
void FailureInjector::random_event(const std::vector<std::string>& world,
                                   const std::deque<std::string>& upcoming, const SetAtom& set) {
  if (!view_) return;
  const sas::Task& task = view_->task();
  std::vector<int> vars;
  for (const std::string& a : upcoming)
    if (const auto op = view_->operator_of(a))
      for (const sas::Fact& f : task.operators[*op].preconditions) vars.push_back(f.var);
  if (vars.empty()) return;
  const int var = vars[rng_() % vars.size()];
  const auto& values = task.variables[var].values;
  if (values.size() < 2) return;
  const Observation now = view_->sense(world);
  if (now.outside()) return;
  int value = static_cast<int>(rng_() % (values.size() - 1));
  if (value >= now.state[var]) ++value;
  const std::string old_atom = sas::value_name_to_pddl(values[now.state[var]]);
  const std::string new_atom = sas::value_name_to_pddl(values[value]);
  if (old_atom.front() == '(' && old_atom.rfind("(not ", 0) != 0) set(old_atom, false, "random");
  if (new_atom.front() == '(' && new_atom.rfind("(not ", 0) != 0) set(new_atom, true, "random");
}

bool FailureInjector::no_effect(int tick, const std::string& action) {
  for (std::size_t k = 0; k < scenario_.size(); ++k) {
    const ScenarioEvent& e = scenario_[k];
    if (e.kind == ScenarioEvent::Kind::NoEffect && pending_no_effect_[k] > 0 && e.tick <= tick &&
        e.action == action) {
      --pending_no_effect_[k];
      return true;
    }
  }
  return random_.no_effect > 0 && uniform() < random_.no_effect;
}

}  // namespace mars::reactive
