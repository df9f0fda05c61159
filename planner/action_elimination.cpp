#include "planner/action_elimination.h"

namespace mars::planner {

namespace {

// Applies `op` to `state` in place when it is applicable; returns whether it was.
bool apply_if_applicable(const sas::Task& task, std::vector<int>& state, int op,
                         std::vector<int>& scratch) {
  const sas::Operator& o = task.operators[op];
  for (const sas::Fact& pre : o.preconditions)
    if (state[pre.var] != pre.value) return false;
  // Effect conditions read the state before the step: fire them all first, then write.
  scratch.clear();
  for (std::size_t e = 0; e < o.effects.size(); ++e) {
    bool fires = true;
    for (const sas::Fact& c : o.effects[e].conditions)
      if (state[c.var] != c.value) {
        fires = false;
        break;
      }
    if (fires) scratch.push_back(static_cast<int>(e));
  }
  for (int e : scratch) state[o.effects[e].var] = o.effects[e].value;
  return true;
}

struct Removal {
  long long saved = -1;  // cost of the removed steps; -1: removing the step breaks the plan
  int steps = 0;
};

// What removing step `first` (and every later step that then is not applicable) saves,
// starting from `before`, the state the plan reaches before that step.
Removal try_removal(const sas::Task& task, const std::vector<int>& ops, std::size_t first,
                    const std::vector<int>& before, std::vector<int>& state,
                    std::vector<int>& scratch) {
  state = before;
  Removal r{task.operators[ops[first]].cost, 1};
  for (std::size_t j = first + 1; j < ops.size(); ++j)
    if (!apply_if_applicable(task, state, ops[j], scratch)) {
      r.saved += task.operators[ops[j]].cost;
      ++r.steps;
    }
  if (!satisfies_goal(task, state)) r.saved = -1;
  return r;
}

}  // namespace

Plan eliminate_actions(const sas::Task& task, const Plan& plan, ResourceLimits& limits) {
  std::vector<int> ops = plan.operators;
  std::vector<int> before, state, scratch;
  bool stopped = false;
  Timer since_check;
  while (!ops.empty() && !stopped) {
    // The best removal of this round: most cost saved, then most steps, then earliest.
    Removal best;
    std::size_t best_first = 0;
    before = task.initial_state;
    for (std::size_t i = 0; i < ops.size(); ++i) {
      // A round can take long on a long plan: read the clock every 20 ms.
      if (since_check.seconds() >= 0.02 &&
          (since_check.reset(), limits.check_now()) != LimitHit::None) {
        stopped = true;
        break;
      }
      const Removal r = try_removal(task, ops, i, before, state, scratch);
      if (r.saved > best.saved || (r.saved == best.saved && r.steps > best.steps)) {
        best = r;
        best_first = i;
      }
      apply_if_applicable(task, before, ops[i], scratch);
    }
    if (stopped || best.saved < 0) break;
    // Remove the chosen set: replay from the initial state, skipping what no longer applies.
    std::vector<int> kept(ops.begin(), ops.begin() + static_cast<std::ptrdiff_t>(best_first));
    state = task.initial_state;
    for (int op : kept) apply_if_applicable(task, state, op, scratch);
    for (std::size_t j = best_first + 1; j < ops.size(); ++j)
      if (apply_if_applicable(task, state, ops[j], scratch)) kept.push_back(ops[j]);
    ops = std::move(kept);
  }
  Plan out;
  out.operators = std::move(ops);
  for (int op : out.operators) out.cost += task.operators[op].cost;
  return out;
}

}  // namespace mars::planner
