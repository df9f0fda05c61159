#include "reactive/tprime/recovery_index.h"

#include <algorithm>

#include "planner/successor_generator.h"

namespace mars::reactive {
namespace {

// R before `op` is applied in `before`, from R after it: the operator's preconditions, the
// facts needed after that it does not make, and the conditions of its effects on those
// variables fixed to their values in `before`, so that any state satisfying the result fires
// the same effects there (compute_kernels' step, on the flat task).
void regress(const TaskView& task, int op, std::span<const int> before,
             std::span<const sas::Fact> after, std::vector<int>& value, std::vector<int>& touched,
             std::vector<sas::Fact>& out) {
  auto set = [&](int var, int v) {
    if (value[var] < 0) touched.push_back(var);
    value[var] = v;
  };
  for (const sas::Fact& pre : task.preconditions(op)) set(pre.var, pre.value);
  for (const sas::Fact& needed : after) {
    bool achieved = false;
    for (const EffectRecord& effect : task.effects(op)) {
      if (effect.var != needed.var) continue;
      bool fires = true;
      for (const sas::Fact& cond : task.conditions(effect)) {
        set(cond.var, before[cond.var]);
        fires = fires && before[cond.var] == cond.value;
      }
      achieved = achieved || fires;
    }
    if (!achieved) set(needed.var, needed.value);
  }
  std::sort(touched.begin(), touched.end());
  out.clear();
  for (int var : touched) {
    out.push_back({var, value[var]});
    value[var] = -1;
  }
  touched.clear();
}

// Indexed first when the facts run short: the seeds of the second situation, then the
// states of the first situation's recoveries, then the rest.
int priority(StateKind kind) {
  switch (kind) {
    case StateKind::Exogenous:
      return 0;
    case StateKind::NoEffect:
      return 1;
    default:
      return 2;
  }
}

}  // namespace

std::shared_ptr<const MatchTree> build_recovery_index(const TransitionSystem& ts) {
  const int count = ts.num_states();
  if (ts.options.match == Match::Exact) return std::make_shared<MatchTree>();
  const TaskView& task = ts.view();
  std::vector<int> wanted;
  for (int id = 0; id < count; ++id)
    if (ts.kind_of(id) != StateKind::Plan && ts.next_op[id] >= 0 && ts.cost_to_go[id] != kNoPath)
      wanted.push_back(id);
  std::stable_sort(wanted.begin(), wanted.end(),
                   [&](int a, int b) { return priority(ts.kind_of(a)) < priority(ts.kind_of(b)); });

  // R of every state on the wanted states' recoveries, each once (recoveries share their
  // ends): facts [begin[id], begin[id] + size[id]) of `flat`.
  std::vector<long long> begin(static_cast<std::size_t>(count), -1);
  std::vector<int> size(static_cast<std::size_t>(count), 0);
  std::vector<sas::Fact> flat, regressed;
  std::vector<int> value(static_cast<std::size_t>(ts.num_variables()), -1), touched, chain;
  std::vector<int> before, indexed;
  std::size_t facts = 0;
  for (int id : wanted) {
    chain.clear();
    int s = id;
    // Down the recovery to a state whose R is known or to its end (at most every state: a
    // stored recovery never comes back to a state).
    for (int steps = 0; begin[s] < 0 && ts.next_op[s] >= 0 && steps <= count; ++steps) {
      chain.push_back(s);
      s = ts.next_state[s];
    }
    if (begin[s] < 0) {
      if (ts.next_op[s] >= 0 || ts.rejoin_step[s] < 0) continue;  // no end: nothing to index
      const PartialState& kernel = ts.kernels[ts.rejoin_step[s]];
      begin[s] = static_cast<long long>(flat.size());
      size[s] = static_cast<int>(kernel.size());
      flat.insert(flat.end(), kernel.begin(), kernel.end());
    }
    for (std::size_t k = chain.size(); k-- > 0;) {
      const int t = chain[k];
      const int next = ts.next_state[t];
      ts.state(t, before);
      regress(task, ts.next_op[t], before,
              std::span<const sas::Fact>(flat).subspan(static_cast<std::size_t>(begin[next]),
                                                       static_cast<std::size_t>(size[next])),
              value, touched, regressed);
      begin[t] = static_cast<long long>(flat.size());
      size[t] = static_cast<int>(regressed.size());
      flat.insert(flat.end(), regressed.begin(), regressed.end());
    }
    if (facts + static_cast<std::size_t>(size[id]) > kRecoveryIndexFacts) break;
    facts += static_cast<std::size_t>(size[id]);
    indexed.push_back(id);
  }

  // The tree the successor generator builds for operators, over the R(t) as preconditions.
  sas::Task kernels;
  kernels.variables.resize(static_cast<std::size_t>(ts.num_variables()));
  for (int var = 0; var < ts.num_variables(); ++var)
    kernels.variables[var].values.resize(static_cast<std::size_t>(task.domain_size(var)));
  kernels.operators.resize(indexed.size());
  for (std::size_t k = 0; k < indexed.size(); ++k) {
    const int id = indexed[k];
    const auto first = flat.begin() + begin[id];
    kernels.operators[k].preconditions.assign(first, first + size[id]);
  }
  planner::SuccessorGenerator::Arrays arrays = planner::SuccessorGenerator(kernels).arrays();
  for (int& item : arrays.operators) item = indexed[static_cast<std::size_t>(item)];
  return std::make_shared<MatchTree>(std::move(arrays));
}

std::vector<int> recovery_candidates(const TransitionSystem& ts, const MatchTree& index,
                                     std::span<const int> state) {
  std::vector<int> out;
  index.collect(state, out);
  std::sort(out.begin(), out.end(), [&](int a, int b) {
    return ts.cost_to_go[a] != ts.cost_to_go[b] ? ts.cost_to_go[a] < ts.cost_to_go[b] : a < b;
  });
  return out;
}

}  // namespace mars::reactive
