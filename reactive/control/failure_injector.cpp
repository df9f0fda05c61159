#include "reactive/control/failure_injector.h"

#include "parser/parser.h"
#include "reactive/failures/mutex_groups.h"
#include "reactive/observation/reground.h"
#include "sas/translate.h"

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
  if (!random.model) return;
  // The task of the problem (every action: its mutex groups are the domain's), on which
  // the events' results are read.
  const pddl::ParsedTask parsed =
      pddl::load_task_text(pddl.domain, pddl.domain_file, pddl.problem, pddl.problem_file);
  sas::Task task = sas::translate(parsed.domain, parsed.problem, {}, limits).task;
  model_ = std::make_unique<Model>(
      Model{GroundModel(*random.model, pddl, limits), std::move(task), nullptr, {}});
  model_->projection = std::make_unique<TaskProjection>(model_->task, model_->ground);
  model_->by_schema.resize(random.model->events.size());
  for (std::size_t k = 0; k < model_->ground.events().size(); ++k)
    model_->by_schema[model_->ground.events()[k].schema].push_back(static_cast<int>(k));
}

FailureInjector::~FailureInjector() = default;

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
  if (model_) {
    model_events(world(), set);
    return;
  }
  if (random_.event_rate > 0 && uniform() < random_.event_rate)
    random_event(world(), upcoming, set);
}

// Each event of the model, with its probability, to one instance drawn among those whose
// result the task holds: the world stays one the domain allows.
void FailureInjector::model_events(const std::vector<std::string>& world, const SetAtom& set) {
  const GroundModel& ground = model_->ground;
  AtomState state = ground.state_of(world);
  std::vector<int> values = model_->projection->values_of(state);
  std::vector<AtomChange> changes;
  struct Candidate {
    int instance, branch;
    std::vector<int> values;
  };
  for (std::size_t s = 0; s < model_->by_schema.size(); ++s) {
    const double p = random_.model->events[s].probability;
    if (p <= 0 || uniform() >= p) continue;
    std::vector<Candidate> allowed;
    for (int k : model_->by_schema[s]) {
      const int branch = ground.applicable(ground.events()[k].branches, state);
      if (branch < 0) continue;
      changes.clear();
      ground.apply(branch, state, changes);
      Projection r = model_->projection->project(values, state, changes);
      GroundModel::undo(state, changes);
      if (r.kind == Projection::Kind::Inside || r.kind == Projection::Kind::BrokenStatic)
        allowed.push_back({k, branch, std::move(r.values)});
    }
    if (allowed.empty()) continue;
    const Candidate& chosen = allowed[rng_() % allowed.size()];
    changes.clear();
    ground.apply(chosen.branch, state, changes);
    values = chosen.values;
    const std::string cause = "event " + ground.events()[chosen.instance].action;
    for (const AtomChange& c : changes) set(ground.atom_name(c.atom), c.value, cause);
  }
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
  // Only values that keep the mutex groups (with all of them allowed, the draw is the one
  // this model made before it looked at them).
  std::vector<int> consistent;
  for (int d = 0; d < static_cast<int>(values.size()); ++d)
    if (d != now.state[var] && keeps_mutex_groups(task, now.state, var, d)) consistent.push_back(d);
  if (consistent.empty()) return;
  const int value = consistent[rng_() % consistent.size()];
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
  if (random_.model) {
    const double p = random_.model->no_effect_of(schema_of(action));
    return p > 0 && uniform() < p;
  }
  return random_.no_effect > 0 && uniform() < random_.no_effect;
}

}  // namespace mars::reactive
